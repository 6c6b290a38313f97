"""Our Blender views (reimplemented from their published definitions) against Blender's own.

Blender's config (GPL) is read at test time from the bpy wheels' datafiles, as a numerical
reference only: PyOpenColorIO builds Linear Rec.709 -> display/view processors from it, and
the same colors go through our chain (Linear Rec.709 -> XYZ-D65 -> our view, with our LUTs
baked in memory) and the display's encoding.  Differences are in 8-bit code values.

``python tests/test_blender_views.py`` prints the table docs/blender-views.md quotes.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

import colour
import numpy as np
import PyOpenColorIO as ocio
import pytest

from bpy_venvs import VENVS, VERSIONS, blender_config
from sharprgb.ocio.blender_views import agx, bake, looks, ocio_chain, views
from sharprgb.ocio.blender_views.agx_gamut import inset_matrix
from sharprgb.ocio.blender_views.pbr_neutral import (
    DESATURATION,
    PBR_NEUTRAL_ALLOCATION,
    START_COMPRESSION,
    pbr_neutral,
)
from sharprgb.spaces import get_space

#: Our version names -> the bpy wheel versions tests/bpy_venvs.py installs.
WHEELS = {"4.2": VERSIONS[0], "5.0": VERSIONS[1]}

#: (display, view, look or None, max allowed, p99 allowed) in 8-bit code values (the worst
#: channel per color) for the same *color*: our XYZ-D65 into Blender as XYZ-E through
#: Blender's own E -> D65 matrix.  Measured (docs/blender-views.md): AgX and its looks at
#: most 0.05 / 0.047 in both versions; PBR Neutral 0.00 (4.2: 0.04 / 0.034, as its LUT
#: reads 4.2's own Linear Rec.709, whose matrix is 5e-4 off colour's).  False Color is a step
#: function read through a linearly interpolated table, so a color near a band edge moves a
#: lot for a tiny input change: its max is left free, p99 (measured 0.47) and the share of
#: colors that differ by more than a code (measured 1.5 %: one grey of 65) are held.
AGX = (0.2, 0.1)
CASES = [
    ("sRGB", "AgX", None, *AGX),
    ("Display P3", "AgX", None, *AGX),
    ("Rec.2020", "AgX", None, *AGX),
    ("sRGB", "AgX", "Punchy", *AGX),
    ("Display P3", "AgX", "Punchy", *AGX),
    *[("sRGB", "AgX", look.name, *AGX) for look in looks.AGX_LOOKS[1:]],
    ("sRGB", "Khronos PBR Neutral", None, 0.1, 0.06),
    ("sRGB", "False Color", None, 255.0, 1.0),
    ("Display P3", "False Color", "Punchy", 255.0, 1.0),
]
#: Blender 5.0's HDR displays (codes: the PQ or HLG signal times 255).
HDR_CASES = [
    ("Rec.2100-HLG", "AgX - HDR 1000 nits", None, *AGX),
    ("Rec.2100-PQ", "AgX - HDR 1000 nits", "Punchy", *AGX),
    ("Rec.2100-PQ", "AgX - SDR", None, *AGX),
]
RUNS = [(version, case) for version in WHEELS for case in CASES] + [
    ("5.0", case) for case in HDR_CASES]
#: The same with the same *numbers* typed as Blender's Linear Rec.709: Blender 4.2's Rec.709
#: matrix is 5e-4 off colour's (5.0's agrees to 1e-7), which moves 4.2's wide-gamut and
#: Sharp colors by up to 0.76 codes (p99 0.31); 5.0 stays at 0.05 / 0.047.
REC709_CASES = [
    ("sRGB", "AgX", None, 1.2, 0.45),
    ("Display P3", "AgX", "Punchy", 1.2, 0.45),
    ("sRGB", "Khronos PBR Neutral", None, 0.05, 0.02),
]
#: Share of colors whose False Color differs from Blender's by more than one code value.
FALSE_COLOR_FLIPS = 0.02


@cache
def _config_path(version: str) -> Path | None:
    if not (VENVS / WHEELS[version] / "bin" / "python").exists():
        return None
    return blender_config(WHEELS[version])


@cache
def _read_config(path: Path) -> ocio.Config:
    return ocio.Config.CreateFromFile(str(path))


def _blender(version: str) -> ocio.Config:
    """Blender's own config (skips when its bpy venv is absent)."""
    path = _config_path(version)
    if path is None:
        pytest.skip(f"bpy {WHEELS[version]} venv absent (make it: python tests/bpy_venvs.py)")
    return _read_config(path)


def _blender_luts(version: str) -> Path:
    _blender(version)
    return _config_path(version).parent / "luts"


@cache
def color_sets() -> dict[str, np.ndarray]:
    """Linear Rec.709 test colors: a grid, greys, the ColorChecker (D65, 4 exposures), Rec.2020
    colors outside Rec.709, and a grid of Linear Sharp RGB colors (as Linear Rec.709)."""
    levels = np.r_[0.0, 2.0 ** np.arange(-8, 5, 2)]
    grid = np.stack(np.meshgrid(levels, levels, levels, indexing="ij"), -1).reshape(-1, 3)
    greys = np.repeat(2.0 ** np.linspace(-10, 6, 65)[:, None], 3, axis=1)
    checker = colour.CCS_COLOURCHECKERS["ColorChecker24 - After November 2014"]
    xyz = colour.xyY_to_XYZ(np.array(list(checker.data.values())))
    xyz = colour.chromatic_adaptation(xyz, colour.xy_to_XYZ(checker.illuminant),
                                      colour.xy_to_XYZ([0.3127, 0.3290]), "Von Kries",
                                      transform="Bradford")
    to_709 = get_space("srgb").matrix_from_XYZ_D65
    checker_709 = np.concatenate([xyz * scale for scale in (0.25, 1.0, 4.0, 16.0)]) @ to_709.T
    wide_levels = np.r_[0.0, 2.0 ** np.arange(-6, 5, 2)]
    rec2020 = np.stack(np.meshgrid(*[wide_levels] * 3, indexing="ij"), -1).reshape(-1, 3)
    wide = rec2020 @ (to_709 @ get_space("rec2020").matrix_to_XYZ_D65).T
    wide = wide[np.any(wide < -1e-4, axis=1)]  # outside Rec.709 only
    sharp_levels = np.r_[0.0, 2.0 ** np.arange(-7, 5, 3)]
    sharp = np.stack(np.meshgrid(*[sharp_levels] * 3, indexing="ij"), -1).reshape(-1, 3)
    sharp_709 = sharp @ (to_709 @ get_space("sharp").matrix_to_XYZ_D65).T
    return {"grid": grid, "greys": greys, "checker": checker_709, "wide": wide,
            "sharp": sharp_709}


def _apply(processor: ocio.Processor, rgb: np.ndarray) -> np.ndarray:
    values = np.ascontiguousarray(rgb, dtype=np.float32).reshape(-1).copy()
    processor.getDefaultCPUProcessor().applyRGB(values)
    return values.reshape(-1, 3).astype(np.float64)


def _display_encoding(display: str) -> list[ocio.Transform]:
    space, curve = views.BLENDER_DISPLAYS[display]
    if curve == "rec2100-pq":
        return [ocio.BuiltinTransform("DISPLAY - CIE-XYZ-D65_to_REC.2100-PQ")]
    if curve == "rec2100-hlg":
        return [ocio.BuiltinTransform(ocio_chain.HLG_1000_NITS)]
    inverse = ocio.TRANSFORM_DIR_INVERSE
    encode = (ocio.ExponentWithLinearTransform([2.4] * 3 + [1.0], [0.055] * 3 + [0.0],
                                               direction=inverse) if curve == "srgb"
              else ocio.ExponentTransform([2.4] * 3 + [1.0], direction=inverse))
    return [ocio_chain.matrix_transform(get_space(space).matrix_from_XYZ_D65), encode]


def _blender_matrix(config: ocio.Config, source: str, target: str) -> np.ndarray:
    return _apply(config.getProcessor(source, target), np.eye(3)).T


def processors(config: ocio.Config, version: str, display: str, name: str, look: str | None,
               luts: dict, route: str = "xyz") -> tuple[ocio.Processor, ocio.Processor]:
    """Blender's and our Linear Rec.709 -> display processors for one view (and look).

    ``route="xyz"`` hands Blender the same color (our Rec.709 -> XYZ-D65, then Blender's
    D65 -> E); ``"rec709"`` the same numbers as Blender's own Linear Rec.709.
    """
    view = views.blender_view(display, name, version)
    to_xyz = get_space("srgb").matrix_to_XYZ_D65
    source, into = "Linear Rec.709", []
    if route == "xyz":
        e_to_d65 = _blender_matrix(config, "Linear CIE-XYZ E", "Linear CIE-XYZ D65")
        source, into = "Linear CIE-XYZ E", [
            ocio_chain.matrix_transform(np.linalg.inv(e_to_d65) @ to_xyz)]
    reference = ocio.DisplayViewTransform(source, display, name)
    ours: list[ocio.Transform] = [ocio_chain.matrix_transform(to_xyz)]
    if look is not None:
        data = next(item for item in looks.AGX_LOOKS if item.name == look)
        reference = ocio.GroupTransform([ocio.LookTransform(
            source, source, f"{view.looks} - {look}"), reference])
        ours += [ocio_chain.agx_log_from_xyz_d65(luts), looks.look_transform(data, version),
                 ocio_chain.agx_log_to_xyz_d65()]
    ours += [ocio_chain.view_transform(view, luts), *_display_encoding(display)]
    raw = ocio.Config.CreateRaw()
    return (config.getProcessor(ocio.GroupTransform([*into, reference])),
            raw.getProcessor(ocio.GroupTransform(ours)))


def measure(config: ocio.Config, version: str, display: str, name: str, look: str | None,
            luts: dict, route: str = "xyz") -> dict[str, tuple[float, float, float]]:
    """Per color set: (max, p99, share > 1 code) of |ours - Blender's| in 8-bit codes."""
    reference, ours = processors(config, version, display, name, look, luts, route)
    result = {}
    for label, colors in color_sets().items():
        error = np.abs(_apply(ours, colors) - _apply(reference, colors)).max(axis=1) * 255.0
        result[label] = (float(error.max()), float(np.percentile(error, 99)),
                         float(np.mean(error > 1.0)))
    return result


@cache
def _table(name: str) -> np.ndarray:
    """Our baked table of ``name`` at its spec's size (once per session)."""
    spec = bake.LUTS[name]
    bake_at = bake.bake_3d if spec.dimensions == 3 else bake.bake_1d
    return bake_at(spec.function, spec.size)


@pytest.fixture(scope="module")
def luts() -> dict:
    return ocio_chain.in_memory_luts(tables={name: _table(name) for name in bake.LUTS})


@pytest.mark.parametrize(("version", "case"), RUNS, ids=[
    f"{version}-{case[0]}-{case[1]}-{case[2] or 'no look'}" for version, case in RUNS])
def test_view_matches_blender(luts, version, case):
    display, name, look, max_codes, p99_codes = case
    config = _blender(version)
    for label, (worst, p99, flips) in measure(config, version, display, name, look,
                                              luts).items():
        where = f"Blender {version} {display}/{name}/{look} {label}"
        assert p99 <= p99_codes, f"{where}: p99 {p99:.3f} codes"
        assert worst <= max_codes, f"{where}: max {worst:.3f} codes"
        if name == "False Color":
            assert flips <= FALSE_COLOR_FLIPS, f"{where}: {flips:.1%} of colors change band"


@pytest.mark.parametrize("version", list(WHEELS))
@pytest.mark.parametrize(("display", "name", "look", "max_codes", "p99_codes"), REC709_CASES)
def test_view_matches_blender_on_its_rec709(luts, version, display, name, look, max_codes,
                                            p99_codes):
    config = _blender(version)
    for label, (worst, p99, _) in measure(config, version, display, name, look, luts,
                                          "rec709").items():
        where = f"Blender {version} Linear Rec.709 {display}/{name}/{look} {label}"
        assert p99 <= p99_codes and worst <= max_codes, f"{where}: {worst:.3f} / {p99:.3f}"


def _node_values(blender_file: str, size: int) -> np.ndarray:
    """Blender's (5.0) LUT file evaluated by OCIO at its own nodes."""
    transform = ocio.FileTransform(str(_blender_luts("5.0") / blender_file),
                                   interpolation=ocio.INTERP_TETRAHEDRAL)
    processor = ocio.Config.CreateRaw().getProcessor(transform)
    return _apply(processor, bake.lattice(size).reshape(-1, 3))


#: LUT -> (max, p99) allowed between our table and Blender's at Blender's nodes (LUT units).
#: Measured: AgX Rec.709 0.0131 / 4.5e-5 (the max is one node's near-zero red, 3e-5 linear),
#: P3 0.0042 / 4.3e-5, Rec.2020 5.7e-4 / 3.7e-5, HDR HLG 3.6e-4 / 5.1e-5, guard rail
#: 7.8e-6 / 7.2e-6, PBR 5e-8.
NODE_TOLERANCES = {
    "agx_base_rec709.cube": (0.02, 1e-4),
    "agx_base_p3.cube": (0.01, 1e-4),
    "agx_base_rec2020.cube": (0.002, 1e-4),
    "agx_hdr_hlg_p3.cube": (0.001, 1e-4),
    "agx_luminance_compensation_rec2020.cube": (2e-5, 2e-5),
    "pbr_neutral.cube": (1e-6, 1e-6),
}


@pytest.mark.parametrize("name", list(NODE_TOLERANCES))
def test_lut_nodes_match_blender(name):
    spec = bake.LUTS[name]
    theirs = _node_values(spec.blender_file, spec.size)
    ours = _table(name).reshape(-1, 3)
    error = np.abs(ours - theirs).max(axis=1)
    worst, p99 = NODE_TOLERANCES[name]
    assert np.percentile(error, 99) <= p99 and error.max() <= worst, (
        f"{name}: max {error.max():.3g}, p99 {np.percentile(error, 99):.3g}")


def test_false_color_table_is_blenders():
    text = (_blender_luts("5.0") / "AgX_False_Color.spi1d").read_text()
    theirs = np.array([row.split() for row in text.split("{")[1].split("}")[0].split("\n")
                       if row.strip()], dtype=np.float64)
    ours = bake.bake_1d(bake.LUTS["agx_false_color.spi1d"].function, len(theirs))
    np.testing.assert_array_equal(ours, theirs)


def _pbr_neutral_spec(rgb: tuple[float, float, float]) -> tuple[float, float, float]:
    """The Khronos GLSL reference, transliterated line by line for one color."""
    red, green, blue = rgb
    x = min(red, green, blue)
    offset = x - 6.25 * x * x if x < 0.08 else 0.04
    red, green, blue = red - offset, green - offset, blue - offset
    peak = max(red, green, blue)
    if peak < START_COMPRESSION:
        return red, green, blue
    d = 1.0 - START_COMPRESSION
    new_peak = 1.0 - d * d / (peak + d - START_COMPRESSION)
    red, green, blue = (c * new_peak / peak for c in (red, green, blue))
    g = 1.0 - 1.0 / (DESATURATION * (peak - new_peak) + 1.0)
    return tuple((1.0 - g) * c + g * new_peak for c in (red, green, blue))


def test_pbr_neutral_is_the_closed_form_at_the_lut_grid():
    nodes = bake.lattice(17).reshape(-1, 3)
    linear = agx.allocation_decode(nodes, PBR_NEUTRAL_ALLOCATION)
    expected = np.clip([_pbr_neutral_spec(tuple(color)) for color in linear.tolist()], 0, 1)
    baked = bake.bake_3d(bake.LUTS["pbr_neutral.cube"].function, 17).reshape(-1, 3)
    np.testing.assert_allclose(baked, expected, atol=1e-12)
    assert np.ptp(expected) > 0.9  # the grid spans the curve


def test_functions_take_any_shape_and_nan():
    domain = np.random.default_rng(1).random((2, 5, 3))
    flat = agx.agx_base(domain.reshape(-1, 3))
    np.testing.assert_array_equal(agx.agx_base(domain), flat.reshape(2, 5, 3))
    np.testing.assert_array_equal(agx.agx_base(np.array([np.nan, 0.4, 0.4])), [0.0, 0.0, 0.0])
    assert pbr_neutral(np.zeros((4, 4, 3))).shape == (4, 4, 3)


def test_blender_e_gamut_step_is_colours_d65_matrix():
    """Blender's XYZ-E -> E-Gamut after its E -> D65 step is colour's E-Gamut matrix."""
    for version in WHEELS:
        config = _blender(version)

        blender = _blender_matrix(config, "Linear CIE-XYZ E", "Linear FilmLight E-Gamut") @ (
            np.linalg.inv(_blender_matrix(config, "Linear CIE-XYZ E", "Linear CIE-XYZ D65")))
        ours = colour.RGB_COLOURSPACES["FilmLight E-Gamut"].matrix_XYZ_to_RGB
        np.testing.assert_allclose(blender, ours, atol=2e-7)


@pytest.mark.parametrize("version", list(WHEELS))
def test_agx_log_is_blenders(luts, version):
    config = _blender(version)
    reference = config.getProcessor("Linear Rec.709", "AgX Log")
    ours = ocio.Config.CreateRaw().getProcessor(ocio.GroupTransform([
        ocio_chain.matrix_transform(get_space("srgb").matrix_to_XYZ_D65),
        ocio_chain.agx_log_from_xyz_d65(luts)]))
    back = ocio.Config.CreateRaw().getProcessor(ocio.GroupTransform([
        ocio_chain.agx_log_to_xyz_d65(),
        ocio_chain.matrix_transform(get_space("srgb").matrix_from_XYZ_D65)]))
    for label, colors in color_sets().items():
        encoded = _apply(reference, colors)
        # 4.2's own Linear Rec.709 matrix is 5e-4 off colour's: 1.2e-4 in AgX Log there.
        np.testing.assert_allclose(_apply(ours, colors), encoded,
                                   atol=2e-4 if version == "4.2" else 2e-5, err_msg=label)
        theirs = _apply(config.getProcessor("AgX Log", "Linear Rec.709"), encoded)
        error = np.abs(_apply(back, encoded) - theirs).max(axis=1)
        scale = np.abs(theirs).max(axis=1)
        assert np.all(error <= 1e-3 * scale + 1e-6), f"{label}: {np.max(error / scale):.2g}"


def test_inset_matrix_is_blenders_agx_log_matrix():
    config = _blender("5.0")
    agx_log = config.getColorSpace("AgX Log").getTransform(
        ocio.COLORSPACE_DIR_FROM_REFERENCE)
    published = next(np.array(t.getMatrix()).reshape(4, 4)[:3, :3] for t in agx_log
                     if isinstance(t, ocio.MatrixTransform))
    np.testing.assert_allclose(inset_matrix(), published, atol=2e-8)


def test_written_lut_reads_back_through_ocio(tmp_path):
    spec = bake.LUTS["agx_base_rec709.cube"]
    (tmp_path / spec.file).write_text(bake.lut_text(spec, 9))
    transform = ocio.FileTransform(str(tmp_path / spec.file),
                                   interpolation=ocio.INTERP_TETRAHEDRAL)
    nodes = bake.lattice(9).reshape(-1, 3)
    read = _apply(ocio.Config.CreateRaw().getProcessor(transform), nodes)
    np.testing.assert_allclose(read, spec.function(nodes), atol=6e-7)
    cube = tmp_path / "agx.cube"
    cube.write_text(bake.cube_text(bake.bake_3d(spec.function, 9), "AgX"))
    from_cube = _apply(ocio.Config.CreateRaw().getProcessor(ocio.FileTransform(
        str(cube), interpolation=ocio.INTERP_TETRAHEDRAL)), nodes)
    np.testing.assert_allclose(from_cube, read, atol=1e-7)


def test_every_view_names_our_lut_files():
    for version in WHEELS:
        for view in views.blender_views(version):
            files = [step.getSrc() for step in ocio_chain.view_transform(view)
                     if isinstance(step, ocio.FileTransform)]
            assert files and all(name in bake.LUTS for name in files), (view.display, view.name)


def main() -> None:
    """Print, per case and Blender version, the worst max and p99 over the color sets."""
    table = ocio_chain.in_memory_luts(tables={name: _table(name) for name in bake.LUTS})
    print("| Blender | input | display | view | look | max | p99 (worst set) | > 1 code |")
    print("|---|---|---|---|---|---|---|---|")
    runs = [(version, case, "xyz") for version, case in RUNS] + [
        (version, case, "rec709") for version in WHEELS for case in REC709_CASES]
    for version, (display, name, look, _, _), route in sorted(runs, key=lambda run: run[0]):
        config = _read_config(blender_config(WHEELS[version]))
        sets = measure(config, version, display, name, look, table, route)
        worst = max(values[0] for values in sets.values())
        p99, label = max((values[1], label) for label, values in sets.items())
        flips = max(values[2] for values in sets.values())
        print(f"| {version} | {route} | {display} | {name} | {look or '-'} | {worst:.2f} | "
              f"{p99:.3f} ({label}) | {flips:.1%} |")


if __name__ == "__main__":
    main()
