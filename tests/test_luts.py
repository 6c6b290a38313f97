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
    on_disk = {p.name for p in LUTS.iterdir()} - {"README.md", "manifest.json"}
    assert on_disk <= set(written), f"not in the manifest: {sorted(on_disk - set(written))}"
    # The 3D LUTs (about 30 MB) may be left out of a checkout; every other file must be there.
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
        for view in display.views:
            outputs = [f for f in manifest["files"] if f["output"] == f"{display.name} / {view}"]
            kinds = sorted(f["kind"] for f in outputs)
            expected = ["3D LUT", "3D LUT + shaper", "exact"]
            if view == "Un-tone-mapped":  # a matrix and a per-channel curve: a 1D route
                expected.append("matrix + 1D")
                assert lut_stem(display.name, view) + ".spimtx" in names
            assert kinds == expected, (display.name, view)
    for illuminant in d.ADAPTATION_ILLUMINANTS:
        stem = illuminant.lower().replace("-", "_") + "_to_d65"
        assert {f"{stem}.spimtx", f"{stem}.clf"} <= names
    assert {"sharp_log.spi1d", "sharp_log.clf", "srgb_display_un_tone_mapped.clf",
            "srgb_display_aces_1_0_sdr_video.ctf", DISPLAY_SHAPER} <= names
    # The ACES tone scale mixes channels: no matrix + 1D chain can hold it.
    assert not any("aces" in name and name.endswith(".spimtx") for name in names)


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
