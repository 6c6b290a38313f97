"""Jakob & Hanika 2019 texture prefiltering baked as CLF v3 3D LUTs, measured against direct.

Jakob 2019 upsampling is non-linear in RGB, so unlike Mallett 2019 (one 3×3 matrix,
:func:`sharprgb.rgb_prefilter.rgb_prefilter_matrix`) prefiltering an RGB texture under an
illuminant needs a table: per illuminant × input encoding one CLF file takes a texel (sRGB-
encoded Rec.709; Linear Rec.709 or ACEScg through an exact sRGB-curve shaper) through a LUT3D
to Linear Sharp RGB white-balanced to D65.  The two Rec.709 encodings share one table on the
sRGB-encoded cube (nodes spaced evenly in perceptual steps); ACEScg has its own, on the
sRGB-curve-encoded AP1 cube.  Much of that cube lies outside the colors a reflectance can have
(AP1's primaries are at or beyond the spectral locus): those nodes get the solver's best fit,
and the manifest states how far it is.  Every file is read back by OCIO and measured against
:func:`sharprgb.texture.jakob2019.jakob2019_prefilter` on texels off the nodes.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

import colour
import numpy as np
import PyOpenColorIO as ocio

from sharprgb.errors import SharpRGBError
from sharprgb.illuminants import Illuminant, get_illuminant
from sharprgb.io_utils import atomic_write, ensure_writable_dir
from sharprgb.palette.rgb_inputs import srgb_decode
from sharprgb.rgb_prefilter import rgb_prefilter_matrix
from sharprgb.spaces import get_space
from sharprgb.texture.jakob2019 import jakob2019_coefficients, jakob2019_prefilter_coefficients

__all__ = [
    "LUT_INPUTS",
    "DEFAULT_ILLUMINANTS",
    "CUBE_SIZE",
    "LutInput",
    "node_coefficients",
    "bake_table",
    "clf_text",
    "measurement_texels",
    "build_texture_luts",
]

#: The shipped illuminants (a subset of the config's adaptations, the ones textures meet most).
DEFAULT_ILLUMINANTS = ("A", "D50", "FL2", "FL11", "LED-B3")
#: LUT3D size, chosen by measurement (docs/textures.md): 33³ keeps p99 ΔE2000 below 0.1.
CUBE_SIZE = 33
CLF = "Academy/ASC Common LUT Format"
#: Seeds and counts of the measurement texels (stated in the README).
MEASURE_GRID = 17
MEASURE_RANDOM = 2000
MEASURE_SEED = 2019
#: ΔE76 (the solver's objective) above which a texel counts as out of the reflectance gamut.
REACHED_DELTA_E76 = 0.01
#: How far OCIO's reading of a written file's LUT3D may be from the in-memory table at its
#: nodes (float32 values).  The shaper is left out of this check: at a node, its float32
#: rounding moves the input a hair off the node, which matters where the table is steep
#: (ACEScg's gamut edge: up to 1.7e-4 there), not the file.
FILE_TOLERANCE = 1e-4


@dataclass(frozen=True)
class LutInput:
    """A texture encoding a LUT takes: file-name key, OCIO-style name, encoded, linear space.

    ``encoded`` texels are sRGB-curve encoded; the others are linear in ``rgb_space`` (a
    :func:`sharprgb.spaces.get_space` key) and go through the sRGB-curve shaper.
    """

    key: str
    name: str
    encoded: bool
    rgb_space: str = "srgb"


LUT_INPUTS: dict[str, LutInput] = {
    "srgb_texture": LutInput("srgb_texture", "sRGB - Texture", True),
    "lin_rec709": LutInput("lin_rec709", "Linear Rec.709 (sRGB)", False),
    "acescg": LutInput("acescg", "ACEScg", False, "acescg"),
}


def _cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "sharprgb" / "jakob2019"


def _nodes(size: int) -> np.ndarray:
    axis = np.linspace(0.0, 1.0, size)
    return np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), -1).reshape(-1, 3)


def node_coefficients(size: int, cache: bool = True,
                      rgb_space: str = "srgb") -> tuple[np.ndarray, np.ndarray]:
    """Jakob 2019 coefficients of the sRGB-encoded cube's nodes (red slowest), and their ΔE76.

    The nodes are linear ``rgb_space`` values (``srgb`` or ``acescg``) through the sRGB
    curve.  They depend on nothing but ``size`` and the space (D65 and CIE 1931 are the
    method's), so they are cached under ``$XDG_CACHE_HOME/sharprgb/jakob2019`` (outside the
    repository) after the first solve: about 10 s for 17³, 55-90 s for 33³ on one core
    (ACEScg: about twice that, its out-of-gamut nodes taking every iteration).
    """
    stem = f"nodes_{size}" if rgb_space == "srgb" else f"nodes_{rgb_space}_{size}"
    path = _cache_dir() / f"{stem}.npz"
    if cache and path.is_file():
        with np.load(path) as data:
            return data["coefficients"], data["delta_E"]
    coefficients, delta_E = jakob2019_coefficients(srgb_decode(_nodes(size)), rgb_space)
    if cache:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            with atomic_write(path, "wb") as handle:
                np.savez(handle, coefficients=coefficients, delta_E=delta_E)
        except (OSError, SharpRGBError):
            pass  # an unwritable cache costs time, never the result
    return coefficients, delta_E


def bake_table(illuminant: str | Illuminant, size: int = CUBE_SIZE,
               cache: bool = True, rgb_space: str = "srgb") -> np.ndarray:
    """The LUT3D values (size³ × 3, blue fastest): node → Jakob 2019 → prefiltered Sharp."""
    coefficients, _ = node_coefficients(size, cache, rgb_space)
    return jakob2019_prefilter_coefficients(coefficients, illuminant, "sharp")


def _descriptions(illuminant: Illuminant, lut_input: LutInput, size: int) -> tuple[str, ...]:
    return (
        f"{lut_input.name} texels prefiltered for {illuminant.name}: Jakob & Hanika 2019 "
        f"upsampling, integrated under {illuminant.name} (CIE 1931 2 deg), von Kries in Sharp "
        f"to D65; {size}^3 LUT3D (sharprgb texture luts)",
        f"{lut_input.name}, 0-1 (reflectance colors; values outside are clamped)",
        "Linear Sharp RGB (sharprgb scene_linear), white-balanced to D65",
    )


def clf_text(table: np.ndarray, size: int, illuminant: Illuminant, lut_input: LutInput) -> str:
    """One CLF v3 file: an exact sRGB-curve shaper for linear input, then the LUT3D.

    Examples
    --------
    >>> text = clf_text(np.zeros((8, 3)), 2, get_illuminant("A"), LUT_INPUTS["lin_rec709"])
    >>> 'compCLFversion="3"' in text, 'style="monCurveRev"' in text
    (True, True)
    """
    lut = ocio.Lut3DTransform(size)
    lut.setData(np.ascontiguousarray(table.reshape(-1), dtype=np.float32))
    lut.setInterpolation(ocio.INTERP_TETRAHEDRAL)
    steps: list = [lut]
    if not lut_input.encoded:  # IEC 61966-2-1 encoding as CLF's moncurve (gamma 2.4, 0.055)
        shaper = ocio.ExponentWithLinearTransform(
            gamma=[2.4, 2.4, 2.4, 1.0], offset=[0.055, 0.055, 0.055, 0.0],
            direction=ocio.TRANSFORM_DIR_INVERSE)
        steps.insert(0, shaper)
    group = ocio.GroupTransform(steps)
    description, inputs, outputs = _descriptions(illuminant, lut_input, size)
    metadata = group.getFormatMetadata()
    metadata.setID(f"sharprgb_jakob2019_{_stem(illuminant, lut_input)}")
    metadata.setName(f"{lut_input.name} - Jakob 2019 prefiltered for {illuminant.name}")
    metadata.addChildElement("Description", description)
    metadata.addChildElement("InputDescriptor", inputs)
    metadata.addChildElement("OutputDescriptor", outputs)
    return group.write(formatName=CLF, config=ocio.Config.CreateRaw())


def _stem(illuminant: Illuminant, lut_input: LutInput) -> str:
    light = re.sub(r"[^a-z0-9]+", "_", illuminant.name.lower()).strip("_")
    return f"{lut_input.key}_jakob2019_{light}"


def measurement_texels(lut_input: LutInput, count: int = MEASURE_RANDOM,
                       seed: int = MEASURE_SEED) -> np.ndarray:
    """Texels (in the input's encoding, 0-1) the files are measured on, never on a node.

    A 17³ grid of cell centres ((i + ½) / 17, off every 2ⁿ + 1 node grid), the ColorChecker
    24's values in the input's space (colour-science, D50 → the space's white by Bradford,
    clipped to 0-1), and ``count`` uniform random texels; grid and random texels are uniform
    in the input's own encoding (sRGB-encoded, or linear).

    Examples
    --------
    >>> measurement_texels(LUT_INPUTS["srgb_texture"]).shape
    (6937, 3)
    """
    axis = (np.arange(MEASURE_GRID) + 0.5) / MEASURE_GRID
    grid = np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), -1).reshape(-1, 3)
    checker = colour.CCS_COLOURCHECKERS["ColorChecker24 - After November 2014"]
    XYZ = colour.xyY_to_XYZ(np.array(list(checker.data.values())))
    colourspace = {"srgb": "sRGB", "acescg": "ACEScg"}[lut_input.rgb_space]
    linear = np.clip(colour.XYZ_to_RGB(XYZ, colourspace, illuminant=checker.illuminant,
                                       chromatic_adaptation_transform="Bradford"), 0.0, 1.0)
    encoded = colour.cctf_encoding(linear, "sRGB")
    random = np.random.default_rng(seed).random((count, 3))
    return np.concatenate([grid, encoded if lut_input.encoded else linear, random])


def _linear(texels: np.ndarray, lut_input: LutInput) -> np.ndarray:
    return srgb_decode(texels) if lut_input.encoded else texels


def _delta_E(sharp_a: np.ndarray, sharp_b: np.ndarray) -> np.ndarray:
    sharp = get_space("sharp")
    white = colour.CCS_ILLUMINANTS["CIE 1931 2 Degree Standard Observer"]["D65"]
    lab_a = colour.XYZ_to_Lab(sharp.to_XYZ(sharp_a), white)
    lab_b = colour.XYZ_to_Lab(sharp.to_XYZ(sharp_b), white)
    return colour.delta_E(lab_a, lab_b, method="CIE 2000")


def _stats(values: np.ndarray) -> dict[str, float]:
    median, p99, top = np.percentile(values, [50, 99, 100])
    return {"median": float(f"{median:.3g}"), "p99": float(f"{p99:.3g}"),
            "max": float(f"{top:.3g}")}


def _evaluate(path: Path, texels: np.ndarray, lut_only: bool = False) -> np.ndarray:
    """``texels`` through the file as OCIO reads it (``lut_only``: its LUT3D alone)."""
    config = ocio.Config.CreateRaw()
    processor = config.getProcessor(ocio.FileTransform(str(path),
                                                       interpolation=ocio.INTERP_BEST))
    if lut_only:
        lut = [t for t in processor.createGroupTransform() if isinstance(t, ocio.Lut3DTransform)]
        processor = config.getProcessor(lut[0])
    values = np.ascontiguousarray(texels, dtype=np.float32)
    processor.getDefaultCPUProcessor().applyRGB(values)
    return values.astype(np.float64)


def measure_file(path: Path, illuminant: Illuminant, lut_input: LutInput,
                 reference_coefficients: np.ndarray, texels: np.ndarray,
                 reached: np.ndarray | None = None) -> dict:
    """Errors of one written file against the direct path, and Jakob against Mallett 2019.

    ``reached`` (a mask of ``texels``) adds ``lut_vs_direct_reached``: the same errors on the
    texels inside the reflectance gamut only, where some are not.
    """
    direct = jakob2019_prefilter_coefficients(reference_coefficients, illuminant, "sharp")
    baked = _evaluate(path, texels)
    to_mallett = rgb_prefilter_matrix(lut_input.rgb_space, illuminant, "sharp")
    mallett = _linear(texels, lut_input) @ to_mallett
    row = {
        "lut_vs_direct": {"delta_E2000": _stats(_delta_E(baked, direct)),
                          "max_abs_sharp": _stats(np.abs(baked - direct).max(axis=-1))},
        "jakob_vs_mallett2019": {"delta_E2000": _stats(_delta_E(direct, mallett)),
                                 "max_abs_sharp": _stats(np.abs(direct - mallett).max(axis=-1))},
    }
    if reached is not None and not reached.all():
        row["lut_vs_direct_reached"] = {
            "delta_E2000": _stats(_delta_E(baked[reached], direct[reached])),
            "max_abs_sharp": _stats(np.abs(baked[reached] - direct[reached]).max(axis=-1))}
    return row


def build_texture_luts(
    output: str | Path = "luts/textures",
    illuminants: list[str | Illuminant] | None = None,
    size: int = CUBE_SIZE,
    cache: bool = True,
    measure: bool = True,
) -> list[Path]:
    """Write a CLF per illuminant × input, ``manifest.json`` and ``README.md`` into ``output``.

    Every name is resolved before the first file is written; every CLF is written and checked
    in a staging folder inside ``output``, and only when all pass are they moved in, then the
    manifest and README written (atomically).  Returns the paths written.
    """
    lights = [get_illuminant(i) for i in (illuminants or DEFAULT_ILLUMINANTS)]
    if size < 2 or size > 129:
        raise SharpRGBError(f"--size must be 2-129, not {size}")
    output = Path(output)
    ensure_writable_dir(output)
    node_spaces = sorted({i.rgb_space for i in LUT_INPUTS.values()})
    for rgb_space in node_spaces:
        node_coefficients(size, cache, rgb_space)
    references, fits = {}, []
    if measure:
        for lut_input in LUT_INPUTS.values():
            texels = measurement_texels(lut_input)
            coefficients, delta_E = jakob2019_coefficients(
                _linear(texels, lut_input), lut_input.rgb_space)
            reached = delta_E <= REACHED_DELTA_E76
            references[lut_input.key] = (texels, coefficients, reached)
            fits.append({"input": lut_input.name, "texels": int(delta_E.size),
                         "out_of_gamut_share": float(f"{1 - reached.mean():.3g}"),
                         "fit_delta_E76": _stats(delta_E),
                         "fit_delta_E76_out_of_gamut": (_stats(delta_E[~reached])
                                                        if not reached.all() else None)})
    # every file is written and checked in a staging folder first, then all moved in: a
    # file that fails its check leaves the committed set (and its manifest) as it was
    staging = Path(tempfile.mkdtemp(prefix=".staging-", dir=output))
    try:
        rows = []
        for light in lights:
            tables = {s: bake_table(light, size, cache, s) for s in node_spaces}
            for lut_input in LUT_INPUTS.values():
                rows.append(_write_and_check(staging, output, light, lut_input, size,
                                             tables[lut_input.rgb_space],
                                             references.get(lut_input.key)))
        written = []
        for row in rows:
            os.replace(staging / row["file"], output / row["file"])
            written.append(output / row["file"])
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    manifest = {
        "generator": "sharprgb texture luts",
        "method": "Jakob & Hanika 2019 (colour-science model and objective), prefiltered with "
                  "CIE 1931 2 deg on the illuminant's grid, von Kries in Sharp to D65",
        "output": "Linear Sharp RGB",
        "size": size,
        "measurement": {"grid": MEASURE_GRID, "random": MEASURE_RANDOM, "seed": MEASURE_SEED,
                        "colorchecker": 24, "reached_delta_E76": REACHED_DELTA_E76},
        "fit": fits,
        "files": rows,
    }
    with atomic_write(output / "manifest.json") as handle:
        handle.write(json.dumps(manifest, indent=2) + "\n")
    with atomic_write(output / "README.md") as handle:
        handle.write(_readme(manifest))
    return [*written, output / "manifest.json", output / "README.md"]


def _write_and_check(staging: Path, output: Path, light: Illuminant, lut_input: LutInput,
                     size: int, table: np.ndarray, reference: tuple | None) -> dict:
    """Write one CLF into ``staging``, check OCIO reads back the bake, measure it: its row."""
    name = f"{_stem(light, lut_input)}.clf"
    path = staging / name
    path.write_text(clf_text(table, size, light, lut_input), encoding="utf-8", newline="")
    row = {"file": name, "illuminant": light.name, "input": lut_input.name, "size": size,
           "sha256": hashlib.sha256(path.read_bytes()).hexdigest()}
    from_file = np.abs(_evaluate(path, _nodes(size), lut_only=True) - table).max()
    if from_file > FILE_TOLERANCE:  # the file, as OCIO reads it, is the in-memory bake
        raise SharpRGBError(f"{output / name}: OCIO reads it {from_file:.2g} away from "
                            "the bake; not a usable LUT (nothing was replaced)")
    row["file_vs_bake_max_abs"] = float(f"{from_file:.2g}")
    if reference is not None:
        texels, coefficients, reached = reference
        row.update(measure_file(path, light, lut_input, coefficients, texels, reached))
    return row


def _readme(manifest: dict) -> str:
    size = manifest["size"]
    lines = [
        "# Jakob & Hanika 2019 texture prefiltering LUTs",
        "",
        "Generated by `sharprgb texture luts` (or `sharprgb artifacts --only texture-luts`):",
        "do not edit.  Each CLF v3 file takes an RGB texture's texels to Linear Sharp RGB",
        "(sharprgb's scene_linear) prefiltered for one illuminant: each texel upsampled to its",
        "Jakob & Hanika 2019 sigmoid spectrum (the color under D65), integrated under the",
        "illuminant with the CIE 1931 2° observer on the illuminant's own grid, then von Kries",
        f"in Sharp to D65.  One {size}³ LUT3D (tetrahedral) on the sRGB-encoded cube; the",
        "Linear Rec.709 and ACEScg files put the exact sRGB curve (CLF `Exponent` moncurveRev",
        "2.4 / 0.055) before it (ACEScg: its own table, on the encoded AP1 cube).  Inputs are",
        "reflectance colors, 0-1; values outside are clamped.  ACEScg colors outside the",
        "reflectance gamut (no spectrum between 0 and 1 has them) get the solver's best fit: the",
        "spectrum whose CIELAB under D65 is closest (ΔE76, the method's objective).",
        "",
        "Apply one as an OCIO `FileTransform` from the texture's input color space (or in any",
        "CLF reader) in place of the `... - prefiltered for ...` Mallett 2019 matrix spaces.",
        "",
        "## Measured error",
        "",
        "On texels never on a node: a 17³ grid of cell centres ((i + ½)/17), the ColorChecker",
        "24 (colour-science's values in the input's space), and 2000 uniform random texels",
        "(seed 2019), in each file's input encoding.  *LUT*: the file read by OCIO (float32)",
        "against the direct path (each texel solved, to ΔE76 < 1e-6 where the color is in",
        "the reflectance gamut, and integrated in float64).  *Jakob vs",
        "Mallett*: the direct Jakob path against the Mallett & Yuksel 2019 3×3 matrix for the",
        "same texels — what the non-linear method changes.  ΔE2000 against D65; Sharp: max",
        "abs channel difference in Linear Sharp RGB.  Median / p99 / max.",
        "",
        "| file | LUT ΔE2000 | LUT Sharp | Jakob vs Mallett ΔE2000 | Jakob vs Mallett Sharp |",
        "|---|---|---|---|---|",
    ]

    def cell(stats: dict) -> str:
        return " / ".join(f"{stats[k]:.2g}" for k in ("median", "p99", "max"))

    for row in manifest["files"]:
        if "lut_vs_direct" not in row:
            continue
        lines.append(
            f"| `{row['file']}` | {cell(row['lut_vs_direct']['delta_E2000'])} | "
            f"{cell(row['lut_vs_direct']['max_abs_sharp'])} | "
            f"{cell(row['jakob_vs_mallett2019']['delta_E2000'])} | "
            f"{cell(row['jakob_vs_mallett2019']['max_abs_sharp'])} |")
    reached = [row for row in manifest["files"] if "lut_vs_direct_reached" in row]
    if manifest.get("fit"):
        threshold = manifest["measurement"]["reached_delta_E76"]
        lines += [
            "",
            "## Out of the reflectance gamut",
            "",
            "The solver's fit on the same texels: the share whose best spectrum misses the",
            f"color by more than ΔE76 {threshold} (out of the reflectance gamut), and ΔE76 of",
            "those misses, median / p99 / max.",
            "",
            "| input | out of gamut | fit ΔE76 out of gamut |",
            "|---|---|---|",
        ]
        for fit in manifest["fit"]:
            outside = fit["fit_delta_E76_out_of_gamut"]
            lines.append(f"| {fit['input']} | {fit['out_of_gamut_share']:.1%} | "
                         f"{cell(outside) if outside else '-'} |")
    if reached:
        lines += [
            "",
            "The LUT against the direct path on the in-gamut texels only (ΔE2000, Sharp):",
            "",
            "| file | LUT ΔE2000, in gamut | LUT Sharp, in gamut |",
            "|---|---|---|",
        ]
        for row in reached:
            lines.append(f"| `{row['file']}` | "
                         f"{cell(row['lut_vs_direct_reached']['delta_E2000'])} | "
                         f"{cell(row['lut_vs_direct_reached']['max_abs_sharp'])} |")
    return "\n".join(lines) + "\n"
