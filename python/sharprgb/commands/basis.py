"""``sharprgb basis``: which 3×3 basis to render a scene in — fit one, or compare the standard."""

from __future__ import annotations

import argparse
import re
import sys
import warnings
from pathlib import Path

from sharprgb.errors import SharpRGBError, SharpRGBWarning

__all__ = ["register", "run_fit", "run_recommend", "run_ocio"]

DESCRIPTION = """\
Interreflection paths — products of 1-4 reflectances of the scene's materials under its lights —
rendered in a 3×3 basis (materials prefiltered for the dominant light, von Kries in the basis
itself) against the exact spectral product, ΔE2000 (mean, p98, max).  `fit` finds the basis
that minimises the mean (scipy SLSQP; white (1, 1, 1), lights non-negative, condition number
≤ 10, regularised toward Sharp) and writes it as FIT.json, usable as --space fit:FIT.json.
`recommend` prints the table of the standard spaces (and a fit) and the space to use.  Both
score every basis on held-out materials (all measured sets sharprgb ships, cross-validated)
and say when a fit is worse there than Sharp or ACEScg.  See docs/spaces.md.
"""

EXAMPLES = """\
examples:
  sharprgb basis fit --scene ward2002 --output ward2002_fit.json
  sharprgb basis fit --materials colorchecker --illuminant A --secondary FL2 --paths 1-4 \\
      --seed 0 --output cc_A_FL2.json
  sharprgb basis recommend --scene ward2002 --fit ward2002_fit.json
  sharprgb basis recommend --materials colorchecker --illuminant HP1
  sharprgb basis ocio --fit ward2002_fit.json --output config_fit.ocio
  sharprgb palette --materials colorchecker --illuminant A --space fit:cc_A_FL2.json
"""


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``basis`` sub-command with ``fit`` and ``recommend``."""
    parser = subparsers.add_parser(
        "basis", help="fit or choose the rendering basis for a scene's materials and lamps",
        description=DESCRIPTION, epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    actions = parser.add_subparsers(dest="basis_command", metavar="ACTION", required=True)
    fit = actions.add_parser("fit", help="fit the scene-optimal basis and write FIT.json",
                             description=DESCRIPTION, epilog=EXAMPLES,
                             formatter_class=argparse.RawDescriptionHelpFormatter)
    _common(fit)
    fit.add_argument("--output", "-o", required=True, metavar="FIT.json",
                     help="where to write the fit")
    fit.add_argument("--name", help="name of the fitted space (default: the output's stem)")
    fit.add_argument("--regularisation", type=float, default=None, metavar="LAMBDA",
                     help="weight of ||B - B_sharp||² in ΔE2000 (default 0.05)")
    fit.set_defaults(func=run_fit)
    recommend = actions.add_parser("recommend", help="table of spaces and the one to use",
                                   description=DESCRIPTION, epilog=EXAMPLES,
                                   formatter_class=argparse.RawDescriptionHelpFormatter)
    _common(recommend)
    recommend.add_argument("--fit", metavar="FIT.json", help="also score this fitted basis")
    recommend.add_argument("--markdown", action="store_true", help="print the table as Markdown")
    recommend.set_defaults(func=run_recommend)
    config = actions.add_parser(
        "ocio", help="write a copy of the OCIO config with the fitted basis added",
        description="Add FIT.json as a scene-linear color space (a matrix from the config's "
                    "XYZ-D65 reference) to a copy of the OCIO config, validate it and write it; "
                    "the project's ocio/ configs are not changed.")
    config.add_argument("--fit", required=True, metavar="FIT.json", help="the fitted basis")
    config.add_argument("--config", metavar="CONFIG",
                        help="config to start from (default: the project's ocio/config.ocio)")
    config.add_argument("--scene-linear", action="store_true",
                        help="also make the basis the scene_linear role")
    config.add_argument("--output", "-o", required=True, metavar="CONFIG.ocio")
    config.set_defaults(func=run_ocio)


def _common(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--materials", "-m", action="append", metavar="SET",
                        help="dataset, measurement file or metal (repeatable)")
    parser.add_argument("--scene", metavar="SCENE",
                        help="take materials and lights from a validation scene (ward2002)")
    parser.add_argument("--illuminant", "-i", metavar="LIGHT",
                        help="dominant light (default with --scene: its first light)")
    parser.add_argument("--secondary", action="append", default=[], metavar="LIGHT",
                        help="a further light of another spectrum (repeatable)")
    parser.add_argument("--path-weights", choices=("scene", "uniform"), default=None,
                        help="with --scene: weight paths by the scene's geometry (lamp flux, "
                             "form factors, what the camera sees; the default) or uniformly")
    parser.add_argument("--paths", default="1-4", metavar="N-M",
                        help="bounces per path, e.g. 1-4 (default) or 2")
    parser.add_argument("--count", type=int, default=2000, help="paths to sample (default 2000)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the path sampler (default 0)")
    parser.add_argument("--folds", type=int, default=5, help="held-out folds (default 5)")
    parser.add_argument("--no-held-out", action="store_true", help="skip the held-out guard")


def _bounces(text: str) -> tuple[int, int]:
    match = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+))?\s*", text)
    if not match:
        raise SharpRGBError(f'--paths wants N or N-M bounces (e.g. 1-4), not "{text}"')
    low = int(match.group(1))
    return low, int(match.group(2) or low)


def _scene_inputs(name: str):
    """Materials (spectra), lights, source and the loaded validation scene."""
    from sharprgb.render.scene import load_scene

    scene = load_scene(name)
    return (*_scene_materials(scene), scene)


def _scene_materials(scene):
    from sharprgb.palette.materials import metal_material

    names, spectra = [], []
    for key, material in scene.materials.items():
        if material.reflectance is not None:
            spectra.append((material.wavelengths, material.reflectance))
        elif material.metal is not None:
            metal = metal_material(material.metal, key)
            spectra.append((metal.wavelengths, metal.reflectance))
        else:
            continue
        names.append(key)
    lights = list({light.illuminant.name: light.illuminant for light in scene.lights}.values())
    return names, spectra, lights, f"scene {scene.name}"


def _inputs(args: argparse.Namespace):
    """Resolve materials and lights once, here at the edge."""
    from sharprgb.basis.paths import materials_on_grid
    from sharprgb.illuminants import get_illuminant

    if args.scene and args.materials:
        raise SharpRGBError("give --scene or --materials, not both")
    if args.path_weights == "scene" and not args.scene:
        raise SharpRGBError("--path-weights scene needs --scene (the geometry to weight by)")
    scene = None
    if args.scene:
        names, spectra, lights, source, scene = _scene_inputs(args.scene)
    else:
        from sharprgb.palette.materials import gather_materials

        gathered = gather_materials(args.materials or ["colorchecker"])
        lacking = [m.name for m in gathered.materials if not m.spectral]
        if lacking:
            raise SharpRGBError(f'material "{lacking[0]}" has no spectrum: the path model '
                                "needs reflectances (use --rgb-method upsampling in palette)")
        names = list(gathered.names)
        spectra = [(m.wavelengths, m.reflectance) for m in gathered.materials]
        lights = []
        source = ", ".join(i.argument for i in gathered.inputs)
    if args.illuminant:
        dominant = get_illuminant(args.illuminant)
        lights = [dominant] + [light for light in lights if light.name != dominant.name]
    elif not lights:
        raise SharpRGBError("say which light dominates the scene: --illuminant A")
    for name in args.secondary:
        light = get_illuminant(name)
        if light.name not in [known.name for known in lights]:
            lights.append(light)
    materials = materials_on_grid(names, spectra, source)
    paths = None
    if scene is not None and args.path_weights != "uniform":
        paths = _scene_paths(scene, materials, tuple(lights), args)
        source += " (paths weighted by its geometry: lamp flux, form factors, camera)"
    return materials, tuple(lights), source, paths


def _scene_paths(scene, materials, lights, args):
    """Paths drawn as ``scene`` weighs them (:mod:`sharprgb.basis.scene_weights`)."""
    from sharprgb.basis.scene_weights import sample_scene_paths, scene_transport

    settings = _settings(args)
    transport = scene_transport(scene, materials.names, seed=settings.seed)
    return sample_scene_paths(materials, lights, transport, settings.max_bounces,
                              settings.count, settings.seed, settings.min_bounces)


def _settings(args: argparse.Namespace):
    from sharprgb.basis.study import StudySettings

    low, high = _bounces(args.paths)
    return StudySettings(max_bounces=high, min_bounces=low, count=args.count, seed=args.seed,
                         folds=args.folds)


def _print(study, markdown: bool = False) -> None:
    from rich.console import Console

    from sharprgb.basis.report import markdown_table, rich_table

    if markdown:
        sys.stdout.write(markdown_table(study))
    else:
        Console().print(rich_table(study))
    for line in study.lamp_warnings:
        warnings.warn(line, SharpRGBWarning, stacklevel=2)
    if study.verdict is not None:
        print(("guard: " if study.verdict.passed else "GUARD: ") + study.verdict.message)
    print(study.recommendation)


def run_fit(args: argparse.Namespace) -> int:
    """Fit, score, print, write."""
    from sharprgb.basis.candidates import standard_bases
    from sharprgb.basis.fit import FitSettings, fit_basis, write_fit_document
    from sharprgb.basis.paths import sample_paths
    from sharprgb.basis.study import basis_study, fit_document
    from sharprgb.io_utils import ensure_writable_dir

    output = Path(args.output)
    ensure_writable_dir(output.parent if str(output.parent) else ".")
    materials, lights, source, paths = _inputs(args)
    settings = _settings(args)
    fit_settings = FitSettings() if args.regularisation is None else FitSettings(
        regularisation=args.regularisation)
    paths = paths or sample_paths(materials, lights, settings.max_bounces, settings.count,
                                  settings.seed, settings.min_bounces)
    result = fit_basis(paths, fit_settings, starts=standard_bases())
    study = basis_study(materials, lights, result.matrix, settings, not args.no_held_out, paths)
    _print(study)
    name = args.name or output.stem
    write_fit_document(fit_document(name, result, study, fit_settings, source), output)
    print(f"wrote {output} (use it as --space fit:{output})")
    return 0


def run_recommend(args: argparse.Namespace) -> int:
    """Score the standard spaces (and a fit) and say which to use."""
    from sharprgb.basis.space import read_fit_matrix
    from sharprgb.basis.study import basis_study

    materials, lights, _, paths = _inputs(args)
    fitted = read_fit_matrix(args.fit)[0] if args.fit else None
    study = basis_study(materials, lights, fitted, _settings(args), not args.no_held_out, paths)
    _print(study, args.markdown)
    return 0


def run_ocio(args: argparse.Namespace) -> int:
    """Write the config copy with the fitted basis."""
    from sharprgb.basis.ocio_config import write_config_with_basis
    from sharprgb.ocio.locate import load_config
    from sharprgb.spaces import get_space

    space = get_space(f"fit:{args.fit}")
    path = write_config_with_basis(load_config(args.config), space, args.output,
                                   args.scene_linear)
    print(f'wrote {path} with "{space.ocio_name}"'
          + (" as scene_linear" if args.scene_linear else ""))
    return 0
