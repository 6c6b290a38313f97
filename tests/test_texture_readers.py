"""Texture readers: spectral OpenEXR and ENVI variants read back the cube that was written."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sharprgb.errors import InputError
from sharprgb.texture import colorchecker_mosaic, open_texture, paint_gradient
from sharprgb.texture.cube import rows_per_chunk
from sharprgb.texture.envi import parse_envi_header
from sharprgb.texture.openexr import parse_channel
from sharprgb.texture.samples import exr_channel_name, write_envi, write_spectral_exr

GRIDS = {
    "5nm-380-730": np.arange(380.0, 731.0, 5.0),
    "10nm-400-700": np.arange(400.0, 701.0, 10.0),
}


@pytest.mark.parametrize("grid", GRIDS)
@pytest.mark.parametrize("pixel_type", ["half", "float"])
def test_spectral_exr_round_trip(tmp_path, grid, pixel_type):
    wl = GRIDS[grid]
    cube = colorchecker_mosaic(wl, patch=3)
    path = write_spectral_exr(tmp_path / "cc.exr", cube, wl, pixel_type=pixel_type)
    source = open_texture(path)
    assert source.kind == "reflective" and source.format == "openexr"
    np.testing.assert_allclose(source.wavelengths, wl, atol=1e-9)
    assert source.shape == cube.shape
    # half keeps 11 significant bits: relative error below 2^-11
    tolerance = 5e-4 if pixel_type == "half" else 1e-7
    got = np.concatenate([block for _, _, block in source.chunks(rows=5)])
    np.testing.assert_allclose(got, cube, rtol=tolerance, atol=tolerance * 1e-2)


def test_exr_emissive_layer_and_units(tmp_path):
    wl = GRIDS["10nm-400-700"]
    cube = paint_gradient(wl, 8, 2)
    path = write_spectral_exr(tmp_path / "glow.exr", cube * 3.0, wl, layer="S0")
    source = open_texture(path)
    assert source.kind == "emissive"
    assert source.units == "W.m^-2.sr^-1"
    np.testing.assert_allclose(source.read_rows(0, 2), cube * 3.0, rtol=1e-6)


def test_exr_both_layers_choose(tmp_path):
    wl = GRIDS["10nm-400-700"]
    reflective = colorchecker_mosaic(wl, patch=1)
    names = [f"T.{w:g},00nm" for w in wl] + [f"S0.{w:g},00nm" for w in wl]
    both = np.concatenate([reflective, 2 * reflective], axis=-1)
    path = write_spectral_exr(tmp_path / "both.exr", both, wl, channel_names=names)
    auto = open_texture(path)
    assert auto.kind == "reflective" and any("S0" in n for n in auto.notes)
    np.testing.assert_allclose(auto.read_rows(0, 4), reflective, rtol=1e-6)
    emissive = open_texture(path, layer="emissive")
    np.testing.assert_allclose(emissive.read_rows(0, 4), 2 * reflective, rtol=1e-6)


def test_channel_names_units():
    assert parse_channel("T.560,00nm") == ("T", 560.0)
    assert parse_channel("S0.0,56um") == ("S0", 560.0)
    assert parse_channel("S0.5,6e-7m") == ("S0", 560.0)
    layer, nm = parse_channel("S0.535,344THz")
    assert layer == "S0" and nm == pytest.approx(299_792_458 / 535.344e12 * 1e9)
    assert parse_channel("diffuse.T.400nm") == ("diffuse.T", 400.0)
    for other in ("R", "T.nm", "T.560,00", "S4.560nm", "T.560,00nm.x"):
        assert parse_channel(other) is None


@pytest.mark.parametrize("interleave", ["bsq", "bil", "bip"])
@pytest.mark.parametrize(
    "dtype, byte_order, scale",
    [("float32", 0, None), ("float64", 1, None), ("uint16", 1, 10000.0), ("int16", 0, 1000.0)],
)
def test_envi_round_trip(tmp_path, interleave, dtype, byte_order, scale):
    wl = GRIDS["10nm-400-700"]
    cube = colorchecker_mosaic(wl, patch=2)[:, :9]  # 8 × 9: rows ≠ columns ≠ bands
    header = write_envi(tmp_path / "cc.hdr", cube, wl, interleave, dtype, byte_order, scale)
    source = open_texture(header)
    assert source.format == "envi" and source.shape == cube.shape
    np.testing.assert_allclose(source.wavelengths, wl)
    step = 1.0 / scale if scale else 1e-6
    got = np.concatenate([b for _, _, b in source.chunks(rows=3)])
    np.testing.assert_allclose(got, cube, atol=step)


def test_envi_micrometers_bad_bands_and_sorting(tmp_path):
    wl = GRIDS["10nm-400-700"]
    cube = colorchecker_mosaic(wl, patch=1)
    # bands stored in reverse, in micrometers, with one extra band flagged bad
    stored = np.concatenate([cube[..., ::-1], np.zeros(cube.shape[:2] + (1,))], axis=-1)
    stored_wl = np.r_[wl[::-1], 2500.0] / 1000.0
    header = write_envi(
        tmp_path / "um.hdr",
        stored,
        stored_wl,
        units="Micrometers",
        extra_header="bbl = {" + ", ".join(["1"] * wl.size + ["0"]) + "}\n",
    )
    source = open_texture(header)
    np.testing.assert_allclose(source.wavelengths, wl)
    np.testing.assert_allclose(source.read_rows(0, 4), cube, atol=1e-6)
    assert any("bbl" in n for n in source.notes)


def test_envi_header_parsing(tmp_path):
    hdr = tmp_path / "h.hdr"
    hdr.write_text(
        "ENVI\nsamples = 3\nWavelength Units = Nanometers\nwavelength = {\n 400,\n500}\n"
    )
    fields = parse_envi_header(hdr)
    assert fields["samples"] == "3" and fields["wavelength units"] == "Nanometers"
    assert fields["wavelength"] == "400, 500"
    hdr.write_text("not envi\n")
    with pytest.raises(InputError, match="not an ENVI header"):
        parse_envi_header(hdr)


def test_dask_view_is_lazy_and_equal(tmp_path):
    wl = GRIDS["10nm-400-700"]
    cube = colorchecker_mosaic(wl, patch=2)
    source = open_texture(write_envi(tmp_path / "c.hdr", cube, wl, "bip"))
    lazy = source.to_dask(rows=3)
    assert lazy.chunks[0] == (3, 3, 2)
    np.testing.assert_allclose(lazy[2:7, 1:4].compute(), cube[2:7, 1:4], atol=1e-6)


def test_rows_per_chunk_bounds():
    assert rows_per_chunk(4096, 81, target=32 * 2**20) * 4096 * 81 * 4 <= 32 * 2**20
    assert rows_per_chunk(10**9, 81) == 1


@pytest.mark.parametrize("interleave", ["bsq", "bil", "bip"])
@pytest.mark.parametrize(
    "dtype, byte_order, scale", [("float32", 1, None), ("uint16", 0, 10000.0), ("int32", 1, 1e4)]
)
def test_envi_matches_spectral_python(tmp_path, interleave, dtype, byte_order, scale):
    """Spectral Python (SPy), an independent ENVI reader, sees the same cube, offset included."""
    spectral = pytest.importorskip("spectral")
    wl = GRIDS["5nm-380-730"]
    cube = colorchecker_mosaic(wl, patch=2)[:7]  # 7 lines × 12 samples × 71 bands
    header = write_envi(tmp_path / "c.hdr", cube, wl, interleave, dtype, byte_order, scale)
    raw = header.with_suffix(".raw")
    raw.write_bytes(b"\0" * 96 + raw.read_bytes())
    header.write_text(header.read_text().replace("header offset = 0", "header offset = 96"))
    reference = np.asarray(spectral.io.envi.open(str(header), str(raw)).load(), np.float64)
    source = open_texture(header)
    np.testing.assert_allclose(source.read_rows(0, 7), reference, rtol=1e-6, atol=1e-7)
    np.testing.assert_allclose(source.read_rows(2, 5), reference[2:5], rtol=1e-6, atol=1e-7)


@given(
    st.sampled_from(["T", "S0", "S1", "diffuse.T"]),
    st.integers(min_value=30_000, max_value=250_000),
)
def test_channel_name_round_trip(layer, centi_nm):
    """Any wavelength written the layout's way (2 decimals, decimal comma) reads back."""
    nm = centi_nm / 100
    assert parse_channel(exr_channel_name(layer, nm)) == (layer, pytest.approx(nm, abs=1e-9))


def test_envi_emissive_when_asked(tmp_path):
    wl = GRIDS["10nm-400-700"]
    header = write_envi(tmp_path / "glow.hdr", paint_gradient(wl, 6, 2) * 4.0, wl, "bip")
    assert open_texture(header).kind == "reflective"
    emissive = open_texture(header, layer="emissive")
    assert emissive.kind == "emissive"
    np.testing.assert_allclose(emissive.read_rows(0, 2), paint_gradient(wl, 6, 2) * 4.0, rtol=1e-6)


@given(
    st.sampled_from([5.0, 10.0, 20.0]),
    st.integers(min_value=1, max_value=20),
    st.integers(min_value=1, max_value=3),
)
def test_a_hole_in_a_uniform_grid_is_named(step, at, width):
    """Any run of missing bands inside a uniform 380-780 nm grid is reported with its values."""
    from sharprgb.texture.cube import check_wavelengths

    grid = np.arange(380.0, 781.0, step)
    at = min(at, grid.size - width - 2)
    kept = np.delete(grid, np.arange(at, at + width))
    with pytest.raises(InputError, match="missing at") as caught:
        check_wavelengths("t.exr", kept)
    assert f"{grid[at]:g}" in str(caught.value) and f"{step:g} nm apart" in str(caught.value)
