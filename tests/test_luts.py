"""The baked LUTs: fresh, complete, and as close to the config as their manifest says.

The dense measurement happens in ``sharprgb luts build`` (it writes ``luts/manifest.json``);
here the committed files are hashed against a fresh in-memory bake, the written errors are
held to stated bounds, and a few files are re-measured independently on small grids.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import PyOpenColorIO as ocio
import pytest

from sharprgb.cli import main
from sharprgb.ocio import definitions as d
from sharprgb.ocio.config import build_config
from sharprgb.ocio.luts import (
    ACES_SHAPER,
    ACES_SHAPER_BREAK_STOPS,
    ACES_SHAPER_MAX_STOPS,
    CUBE_SIZE,
    CURVE_SIZE,
    DISPLAY_SHAPER,
    bake_display_view,
    lut_stem,
    lut_texts,
    read_manifest,
    shaper_range,
)
from sharprgb.spaces import COLOR_SPACES
from test_ocio_config import same_up_to_rounding

REPO = Path(__file__).resolve().parents[1]
LUTS = REPO / "luts"

#: Bounds for the shipped files (display code values, 0-1): the measured worst (luts/README.md)
#: with a margin.  The 33³ 3D LUTs err most near the display's gamut edge, where a display
#: channel is a small difference of large Sharp values (see sharprgb.ocio.luts).
EXACT_BOUND = 1e-5      # exact CLF/CTF and matrices, evaluated in float32
SHAPER_BOUND = 5e-4     # the 65536-entry spi1d shaper, uniform in linear (measured 1.7e-4)
TYPICAL_BOUND = 0.2     # 33³ 3D LUTs on ColorChecker -8..+2 stops and greys (measured 0.16)
GREY_BOUND = 4e-3       # 33³ 3D LUTs on greys from -9 to +5 stops (measured 3.2e-3)
P99_BOUND = 0.15        # 33³, 99th percentile over every color the display shows (0.13)
MAX_BOUND = 0.4         # 33³, worst color the display shows (measured 0.33)
INTERIOR_P99_BOUND = 0.03  # 33³, p99 over cells the display clips nowhere (measured 0.023)
#: matrix + 1D chains (.spimtx, display_shaper.spi1d, .spi1d) on the build's grid and colors
#: (measured 2.6e-6), and on display-linear ramps down to 1e-10 (measured 5.4e-5, Rec.1886).
CHAIN_BOUND = 2e-5
CHAIN_TOE_BOUND = 1e-4
#: Which space of sharprgb.spaces holds each display's primaries (the independent matrix).
DISPLAY_PRIMARIES = {"sRGB - Display": "srgb", "Display P3 - Display": "p3-d65",
                     "Gamma 2.2 Rec.709 - Display": "srgb",
                     "Rec.1886 Rec.709 - Display": "srgb"}
#: The issue's target for greys, met at 65³ (measured 5e-4 to 1.6e-3).
GREY_TARGET_65 = 2e-3
#: The ACES views' matrix-first 3D LUTs (ACEScg, ACEScg Log, 33³ LUT to display-linear, then
#: the display curve), measured p99 0.014-0.019, max 0.062-0.16, typical 0.012-0.016, greys
#: 3.4e-3 to 5.3e-3 (the toe below 2^-7 is straight, so the darkest greys lose a little).
MATRIX_3D_P99_BOUND = 0.025
MATRIX_3D_MAX_BOUND = 0.2
MATRIX_3D_TYPICAL_BOUND = 0.025
MATRIX_3D_GREY_BOUND = 7e-3
#: Pure CLF v3 elements (what a CLF reader that is not OCIO understands).
CLF_V3_ELEMENTS = {"ProcessList", "Description", "InputDescriptor", "OutputDescriptor", "Info",
                   "Matrix", "Array", "LUT1D", "LUT3D", "Range", "Log", "LogParams", "Exponent",
                   "ExponentParams", "ASC_CDL", "IndexMap"}


@pytest.fixture(scope="module")
def config() -> ocio.Config:
    return build_config()


@pytest.fixture(scope="module")
def manifest() -> dict:
    return read_manifest(LUTS)


def file_cpu(path: Path) -> ocio.CPUProcessor:
    transform = ocio.FileTransform(str(path), interpolation=ocio.INTERP_BEST)
    return ocio.Config.CreateRaw().getProcessor(transform).getDefaultCPUProcessor()


def run(cpu: ocio.CPUProcessor, values: np.ndarray) -> np.ndarray:
    out = np.ascontiguousarray(values, dtype=np.float32).copy()
    cpu.applyRGB(out)
    return out


def test_committed_luts_are_current(config: ocio.Config, manifest: dict) -> None:
    texts = {t.name: t.text for t in lut_texts(config)}
    fresh = {name: hashlib.sha256(text.encode()).hexdigest() for name, text in texts.items()}
    written = {f["name"]: f["sha256"] for f in manifest["files"]}
    assert set(written) == set(fresh), "luts/ is stale: run `sharprgb luts build`"
    assert manifest["cube_size"] == CUBE_SIZE
    # luts/textures/ (the Jakob 2019 texture CLFs) has its own manifest and test
    on_disk = {p.name for p in LUTS.iterdir() if p.is_file()} - {"README.md", "manifest.json"}
    assert on_disk <= set(written), f"not in the manifest: {sorted(on_disk - set(written))}"
    # The 3D LUTs (about 40 MB) may be left out of a checkout; every other file must be there.
    missing = set(written) - on_disk
    assert all(name.endswith((".cube", ".spi3d")) for name in missing), sorted(missing)
    for name in sorted(on_disk):
        digest = hashlib.sha256((LUTS / name).read_bytes()).hexdigest()
        assert digest == written[name], f"{name} differs from its manifest entry"
        if fresh[name] != written[name]:
            # Another CPU may print a last digit differently (OCIO's float32 SIMD paths).
            assert same_up_to_rounding(texts[name], (LUTS / name).read_text(), 2e-6), (
                f"luts/{name} is stale: run `sharprgb luts build`"
            )


def test_every_display_view_is_baked(manifest: dict) -> None:
    names = {f["name"] for f in manifest["files"]}
    for display in d.DISPLAYS:
        for view in d.display_views(display):
            outputs = [f for f in manifest["files"] if f["output"] == f"{display.name} / {view}"]
            kinds = sorted(f["kind"] for f in outputs)
            expected = ["3D LUT", "3D LUT + shaper", "exact"]
            stem = lut_stem(display.name, view)
            if view == "Un-tone-mapped":  # a matrix and a per-channel curve: a 1D route
                expected.append("matrix + 1D")
            else:  # the ACES views: matrix-first 3D LUTs, as one CLF and as a file chain
                expected += ["matrix + 3D LUT", "matrix + 3D LUT"]
                assert {f"{stem}.clf", f"{stem}_acescg_log.spi3d", f"{stem}.ctf"} <= names
            assert f"{stem}.spimtx" in names
            assert kinds == expected, (display.name, view)
    for illuminant in d.ADAPTATION_ILLUMINANTS:
        stem = illuminant.lower().replace("-", "_") + "_to_d65"
        assert {f"{stem}.spimtx", f"{stem}.clf"} <= names
    assert {"sharp_log.spi1d", "sharp_log.clf", "srgb_display_un_tone_mapped.clf",
            "srgb_display_aces_1_0_sdr_video.ctf", DISPLAY_SHAPER, ACES_SHAPER} <= names
    # The ACES tone scale mixes channels: no matrix + 1D chain can hold it.
    assert not any("aces" in name and name.endswith(".spi1d") for name in names - {ACES_SHAPER})


def test_written_errors_are_within_the_stated_bounds(manifest: dict) -> None:
    for entry in manifest["files"]:
        if entry["kind"] in ("exact", "matrix"):
            assert entry["max_error"] <= EXACT_BOUND, entry
        elif entry["kind"] == "shaper":
            assert entry["max_error"] <= SHAPER_BOUND, entry
        elif entry["kind"] == "matrix + 1D":
            stem = entry["name"].removesuffix(".spi1d")
            assert entry["chain"] == [f"{stem}.spimtx", DISPLAY_SHAPER], entry
            for key in ("max_error", "p99_error", "typical_error", "grey_error"):
                assert entry[key] <= CHAIN_BOUND, (key, entry)
        elif entry["kind"] == "matrix + 3D LUT":
            assert entry["p99_error"] <= MATRIX_3D_P99_BOUND, entry
            assert entry["max_error"] <= MATRIX_3D_MAX_BOUND, entry
            assert entry["typical_error"] <= MATRIX_3D_TYPICAL_BOUND, entry
            assert entry["grey_error"] <= MATRIX_3D_GREY_BOUND, entry
        else:
            assert entry["typical_error"] <= TYPICAL_BOUND, entry
            assert entry["grey_error"] <= GREY_BOUND, entry
            assert entry["p99_error"] <= P99_BOUND, entry
            assert entry["max_error"] <= MAX_BOUND, entry
            assert entry["interior_p99"] <= INTERIOR_P99_BOUND, entry
            # Cells free of clipping are the better half: the kinks cause the worst errors.
            assert entry["interior_p99"] < entry["p99_error"], entry


def test_cube_and_spi3d_spot_check(config: ocio.Config) -> None:
    """Re-measure two shipped 3D LUTs on greys and mild colors, away from their nodes."""
    rng = np.random.default_rng(7)
    greys = np.geomspace(2**-8, 8.0, 200)[:, None] * np.ones(3)
    mild = rng.uniform(0.05, 1.0, (2000, 1)) * (1 + rng.uniform(-0.25, 0.25, (2000, 3)))
    linear = np.concatenate([greys, mild])
    to_log = config.getProcessor("Linear Sharp RGB", "Sharp Log").getDefaultCPUProcessor()
    for display, view in (("sRGB - Display", "Un-tone-mapped"),
                          ("sRGB - Display", "ACES 1.0 - SDR Video")):
        transform = ocio.DisplayViewTransform("Linear Sharp RGB", display, view)
        reference = np.clip(run(config.getProcessor(transform).getDefaultCPUProcessor(),
                                linear), 0, 1)
        stem = LUTS / lut_stem(display, view)
        cube = np.clip(run(file_cpu(stem.with_suffix(".cube")), linear), 0, 1)
        spi3d = np.clip(run(file_cpu(stem.with_suffix(".spi3d")), run(to_log, linear)), 0, 1)
        # measured 0.033 and 0.052 at 33³; greys 2.2e-3 and 2.7e-3
        assert np.abs(cube - reference).max() < 0.07, display + view
        assert np.abs(spi3d - reference).max() < 0.07, display + view
        grey_error = np.abs(cube[:200] - reference[:200]).max()
        assert grey_error < 3.5e-3, f"{view}: greys off by {grey_error}"


def test_matrix_first_3d_luts_beat_the_sharp_log_ones(manifest: dict) -> None:
    """Lining the grid up with ACEScg and leaving the display curve out of the LUT is the point.

    Same grid, same colors, same 33³: the matrix-first route must be at least 1.5 times as
    close at the 99th percentile of the colors the display shows and on the ColorChecker
    (measured 2.0-10.9x; Display P3 gains least), and 1.4 times at the worst color (measured
    1.6-4.5x).
    """
    entries = {f["name"]: f for f in manifest["files"]}
    for display in d.DISPLAYS:
        stem = lut_stem(display.name, display.views[1])
        sharp_log = entries[f"{stem}.spi3d"]
        for name in (f"{stem}.clf", f"{stem}_acescg_log.spi3d"):
            for key in ("p99_error", "typical_error"):
                assert entries[name][key] * 1.5 < sharp_log[key], (name, key)
            assert entries[name]["max_error"] * 1.4 < sharp_log["max_error"], name


def test_matrix_first_aces_luts_follow_the_view(config: ocio.Config) -> None:
    """Re-measure the CLF and the five-file chain, independently of the build's grid."""
    rng = np.random.default_rng(17)
    greys = np.geomspace(2**-6, 16.0, 100)[:, None] * np.ones(3)
    mild = rng.uniform(0.05, 2.0, (3000, 1)) * (1 + rng.uniform(-0.3, 0.3, (3000, 3)))
    linear = np.concatenate([greys, mild])
    for display in d.DISPLAYS:
        view = display.views[1]
        stem = lut_stem(display.name, view)
        transform = ocio.DisplayViewTransform("Linear Sharp RGB", display.name, view)
        reference = np.clip(run(config.getProcessor(transform).getDefaultCPUProcessor(),
                                linear), 0, 1)
        clf = np.clip(run(file_cpu(LUTS / f"{stem}.clf"), linear), 0, 1)
        chain = linear
        for name in (f"{stem}.spimtx", ACES_SHAPER, f"{stem}_acescg_log.spi3d",
                     DISPLAY_SHAPER, lut_stem(display.name, "Un-tone-mapped") + ".spi1d"):
            chain = run(file_cpu(LUTS / name), chain)
        assert np.abs(clf - reference).max() < 0.02, display.name  # measured 0.004-0.009
        assert np.abs(chain - clf).max() < 2e-3, display.name  # tables vs exact ops: 3e-4
        assert np.abs(clf[:100] - reference[:100]).max() < 5e-3, display.name  # greys


def test_aces_clf_is_pure_clf_v3_and_starts_in_acescg(config: ocio.Config) -> None:
    """No OCIO-only element: a CLF reader that is not OCIO (Flame, Resolve) can apply it."""
    import xml.etree.ElementTree as ElementTree

    # Independent matrix: colour-science's AP1 primaries in sharprgb.spaces (Bradford to D65).
    to_acescg = (COLOR_SPACES["acescg"].matrix_from_XYZ_D65
                 @ np.linalg.inv(COLOR_SPACES["sharp"].matrix_from_XYZ_D65))
    for display in d.DISPLAYS:
        stem = lut_stem(display.name, display.views[1])
        root = ElementTree.parse(LUTS / f"{stem}.clf").getroot()
        tags = {element.tag for element in root.iter()}
        assert tags <= CLF_V3_ELEMENTS, tags - CLF_V3_ELEMENTS
        assert root.get("compCLFversion") == "3"
        operators = [child.tag for child in root if child.tag not in ("Description", "Info")]
        assert operators[:3] == ["Matrix", "Log", "LUT3D"], operators
        assert root.find("LUT3D/Array").get("dim") == f"{CUBE_SIZE} {CUBE_SIZE} {CUBE_SIZE} 3"
        spimtx = np.loadtxt(LUTS / f"{stem}.spimtx")
        np.testing.assert_allclose(spimtx[:, :3], to_acescg, atol=1e-9)


def test_acescg_log_shaper_closed_form() -> None:
    """log2 above the break, the slope-matched straight line below, 0 at 0, 1 at 2^5."""
    top, low = 2.0**ACES_SHAPER_MAX_STOPS, 2.0**ACES_SHAPER_BREAK_STOPS
    toe = ACES_SHAPER_BREAK_STOPS - 1 / np.log(2)
    x = np.concatenate([np.linspace(0, low, 50), np.geomspace(low, top, 500)])
    expected = np.where(x >= low, (np.log2(np.maximum(x, low)) - toe), x / (low * np.log(2)))
    expected /= ACES_SHAPER_MAX_STOPS - toe
    got = run(file_cpu(LUTS / ACES_SHAPER), x[:, None] * np.ones(3))[:, 0]
    assert np.abs(got - expected).max() < SHAPER_BOUND
    assert abs(got[0]) < 1e-7 and abs(got[-1] - 1) < 1e-6


def test_greys_meet_the_target_at_65(config: ocio.Config, tmp_path: Path) -> None:
    """At 65³ (``--cube-size 65``) the .cube with shaper holds greys within 2e-3."""
    greys = 2.0 ** np.linspace(-9, 5, 113)[:, None] * np.ones(3)
    for display, view in (("Rec.1886 Rec.709 - Display", "Un-tone-mapped"),
                          ("Rec.1886 Rec.709 - Display", "ACES 1.0 - SDR Video")):
        name = lut_stem(display, view) + ".cube"
        path = tmp_path / name
        path.write_text(bake_display_view(config, display, view, 65)[name])
        transform = ocio.DisplayViewTransform("Linear Sharp RGB", display, view)
        reference = run(config.getProcessor(transform).getDefaultCPUProcessor(), greys)
        error = np.abs(np.clip(run(file_cpu(path), greys), 0, 1) - np.clip(reference, 0, 1))
        assert error.max() < GREY_TARGET_65, (view, error.max())


def test_exact_clf_and_ctf_match_the_processor(config: ocio.Config) -> None:
    values = np.random.default_rng(3).uniform(-0.1, 6.0, (5000, 3))
    for name, view in (("srgb_display_un_tone_mapped.clf", "Un-tone-mapped"),
                       ("srgb_display_aces_1_0_sdr_video.ctf", "ACES 1.0 - SDR Video")):
        transform = ocio.DisplayViewTransform("Linear Sharp RGB", "sRGB - Display", view)
        reference = run(config.getProcessor(transform).getDefaultCPUProcessor(), values)
        np.testing.assert_allclose(run(file_cpu(LUTS / name), values), reference, atol=1e-5)
    text = (LUTS / "srgb_display_un_tone_mapped.clf").read_text()
    assert text.count("<Matrix") == 1 and "<Exponent" in text and "<LUT3D" not in text


def test_adaptation_matrices_are_the_looks(config: ocio.Config) -> None:
    white = np.random.default_rng(5).uniform(0, 3, (100, 3))
    for illuminant in d.ADAPTATION_ILLUMINANTS:
        look = ocio.LookTransform("Linear Sharp RGB", "Linear Sharp RGB", f"{illuminant} to D65")
        reference = run(config.getProcessor(look).getDefaultCPUProcessor(), white)
        stem = illuminant.lower().replace("-", "_") + "_to_d65"
        for suffix in (".spimtx", ".clf"):
            np.testing.assert_allclose(run(file_cpu(LUTS / (stem + suffix)), white), reference,
                                       rtol=1e-6, atol=1e-7)


def test_shaper_is_sharp_log(config: ocio.Config) -> None:
    low, high = shaper_range(config)
    assert low < 0 < 0.18 < 16 < high  # black and ACES 1.0 white are inside
    x = np.geomspace(2**-7, high * 0.99, 500)[:, None] * np.ones(3)
    expected = (np.log2(x[:, 0]) + 9) / 15  # the log side, closed form
    for name, bound in (("sharp_log.spi1d", SHAPER_BOUND), ("sharp_log.clf", 1e-5)):
        error = np.abs(run(file_cpu(LUTS / name), x)[:, 0] - expected).max()
        assert error < bound, name


def test_small_bake(config: ocio.Config, tmp_path: Path) -> None:
    texts = bake_display_view(config, "Rec.1886 Rec.709 - Display", "Un-tone-mapped", 9)
    cube = texts["rec_1886_rec_709_display_un_tone_mapped.cube"].splitlines()
    assert cube[0] == "LUT_1D_SIZE 65536" and cube[2] == "LUT_3D_SIZE 9"
    from sharprgb.commands import luts as command

    assert command.CUBE_SIZE == CUBE_SIZE  # the CLI's default is the shipped size
    assert texts["rec_1886_rec_709_display_un_tone_mapped.spi3d"].splitlines()[2] == "9 9 9"


def test_luts_command(tmp_path: Path, capsys) -> None:
    output = tmp_path / "luts"
    assert main(["luts", "build", "--output", str(output), "--cube-size", "5", "--grid", "5",
                 "--quiet"]) == 0
    assert "worst" in capsys.readouterr().out
    written = read_manifest(output)
    assert written["cube_size"] == 5 and (output / "README.md").is_file()
    assert {f["name"] for f in written["files"]} == {
        p.name for p in output.iterdir()} - {"README.md", "manifest.json"}
    assert main(["luts", "build", "--output", str(output), "--grid", "1", "--quiet"]) == 2


def chain_cpus(stem: str) -> list[ocio.CPUProcessor]:
    """The matrix + 1D chain, one processor per file (as a host's nodes apply them)."""
    return [file_cpu(LUTS / name) for name in (f"{stem}.spimtx", DISPLAY_SHAPER, f"{stem}.spi1d")]


def test_matrix_and_1d_chains_follow_the_views(config: ocio.Config) -> None:
    """Each chain against the view, down to display-linear 1e-10 and outside [0, 1]."""
    rng = np.random.default_rng(11)
    toe = np.geomspace(1e-10, 1.0, 4000)
    display_linear = np.concatenate([
        np.stack([toe, rng.permutation(toe), rng.permutation(toe)], -1),
        rng.uniform(-0.5, 2.0, (2000, 3)),  # out of the display's range: clamped, like it
    ])
    for display, key in DISPLAY_PRIMARIES.items():
        stem = lut_stem(display, "Un-tone-mapped")
        # Independently of the config: colour-science's primaries in sharprgb.spaces.
        to_display = (COLOR_SPACES[key].matrix_from_XYZ_D65
                      @ np.linalg.inv(COLOR_SPACES["sharp"].matrix_from_XYZ_D65))
        spimtx = np.loadtxt(LUTS / f"{stem}.spimtx")
        np.testing.assert_allclose(spimtx[:, :3], to_display, atol=1e-9)
        assert not spimtx[:, 3].any()
        sharp = display_linear @ np.linalg.inv(to_display).T
        transform = ocio.DisplayViewTransform("Linear Sharp RGB", display, "Un-tone-mapped")
        reference = run(config.getProcessor(transform).getDefaultCPUProcessor(), sharp)
        values = sharp
        for cpu in chain_cpus(stem):
            values = run(cpu, values)
        assert values.min() >= 0 and values.max() <= 1  # the tables clamp
        error = np.abs(values - np.clip(reference, 0, 1))
        assert error.max() < CHAIN_TOE_BOUND, (display, error.max())
        # The shaper is what makes the toe work: one table over display-linear [0, 1] with
        # as many entries misses the Gamma 2.2 / Rec.1886 powers near 0 by 2e-3 to 3e-3.
        if display.startswith(("Gamma", "Rec.1886")):
            view = config.getProcessor(transform).getDefaultCPUProcessor()
            nodes = np.linspace(0.0, 1.0, CURVE_SIZE)
            table = run(view, np.outer(nodes, np.ones(3)) @ np.linalg.inv(to_display).T)
            exact = run(view, np.outer(toe, np.ones(3)) @ np.linalg.inv(to_display).T)
            assert np.abs(np.interp(toe, nodes, table[:, 0]) - exact[:, 0]).max() > 1e-3
