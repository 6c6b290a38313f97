"""The OCIO config: fresh, structured as the issue asks, numerically right, and interoperable.

Independent references: colour-science's RGB colourspaces, CAT_SHARP, von Kries
(``matrix_chromatic_adaptation_VonKries``) and transfer functions; OCIO's built-in ACES CG
configs for interoperability.
"""

from __future__ import annotations

import re
import stat
import zipfile
from pathlib import Path

import colour
import numpy as np
import PyOpenColorIO as ocio
import pytest

from sharprgb.cli import main
from sharprgb.colorimetry import white_XYZ
from sharprgb.errors import SharpRGBError
from sharprgb.illuminants import get_illuminant
from sharprgb.io_utils import FIXED_ZIP_TIME
from sharprgb.ocio import definitions as d
from sharprgb.ocio.adaptation import adaptation_for
from sharprgb.ocio.config import build_config, serialize
from sharprgb.ocio.config_files import write_configs
from sharprgb.ocio.hosts import BLENDER
from sharprgb.prefilter import adaptation_matrix
from sharprgb.spaces import COLOR_SPACES

REPO = Path(__file__).resolve().parents[1]
COMMITTED = REPO / "ocio"
XYZ_D65 = colour.xy_to_XYZ(colour.CCS_ILLUMINANTS["CIE 1931 2 Degree Standard Observer"]["D65"])
SHARP_D65 = np.diag(1 / (colour.adaptation.CAT_SHARP @ XYZ_D65)) @ colour.adaptation.CAT_SHARP

#: colour-science colourspaces of the config's linear spaces (reached from D65 by Bradford).
COLOUR_SPACES = {
    "Linear Rec.709 (sRGB)": colour.models.RGB_COLOURSPACE_sRGB,
    "ACEScg": colour.models.RGB_COLOURSPACE_ACESCG,
    "ACES2065-1": colour.models.RGB_COLOURSPACE_ACES2065_1,
    "Linear Rec.2020": colour.models.RGB_COLOURSPACE_BT2020,
    "Linear P3-D65": colour.models.RGB_COLOURSPACE_DISPLAY_P3,
}


@pytest.fixture(scope="module")
def config() -> ocio.Config:
    return ocio.Config.CreateFromFile(str(COMMITTED / "config.ocio"))


def apply(config: ocio.Config, source, target, values: np.ndarray) -> np.ndarray:
    """Run ``values`` through one processor of ``config`` (float32, as hosts do)."""
    if isinstance(source, ocio.Transform):
        processor = config.getProcessor(source)
    else:
        processor = config.getProcessor(source, target)
    out = np.ascontiguousarray(values, dtype=np.float32).copy()
    processor.getDefaultCPUProcessor().applyRGB(out)
    return out.astype(np.float64)


def grid(low: float, high: float, n: int = 9) -> np.ndarray:
    axis = np.linspace(low, high, n)
    return np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), -1).reshape(-1, 3)


_NUMBER = re.compile(r"-?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")
#: A CLF ``ProcessList`` id: OCIO's digest of the content, so it changes with any digit.
_CONTENT_ID = re.compile(r'(<ProcessList\b[^>]*\bid=")[0-9a-f]{1,32}(")')


def same_up_to_rounding(fresh: str, committed: str, atol: float) -> bool:
    """True when the texts differ at most in numbers, by at most ``atol``.

    Regenerating on another CPU can flip the last printed digit (OCIO's SIMD paths, BLAS
    kernels); anything else - a changed matrix, name or structure - still counts as stale.
    """
    if fresh == committed:
        return True
    # A CLF's id is a digest of its numbers: it differs exactly when they do.
    fresh, committed = (_CONTENT_ID.sub(r"\1#\2", text) for text in (fresh, committed))
    # Numbers are printed right-aligned in columns: one digit more moves the spaces.
    if (_NUMBER.sub("#", fresh).split() != _NUMBER.sub("#", committed).split()):
        return False
    a = np.array(_NUMBER.findall(fresh), dtype=np.float64)
    b = np.array(_NUMBER.findall(committed), dtype=np.float64)
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= atol))


def matrix_of(transform: ocio.Transform) -> np.ndarray:
    """The 3×3 part of a MatrixTransform (the first one inside a group)."""
    if isinstance(transform, ocio.GroupTransform):
        transform = next(t for t in transform if isinstance(t, ocio.MatrixTransform))
    m = np.array(transform.getMatrix()).reshape(4, 4)[:3, :3]
    return np.linalg.inv(m) if transform.getDirection() == ocio.TRANSFORM_DIR_INVERSE else m


# --- generated, fresh, deterministic -----------------------------------------------------------


def test_committed_config_is_current(tmp_path: Path) -> None:
    fresh = write_configs(tmp_path / "config.ocio")
    assert sorted(fresh) == ["archive", "config", "v2.0", "v2.4", "v2.5"]
    blender = write_configs(tmp_path / "blender" / "config.ocio", host=BLENDER)
    assert sorted(blender) == ["archive", "config", "v2.4"]
    for paths, folder in ((fresh, COMMITTED), (blender, COMMITTED / "blender")):
        for key in (k for k in paths if k != "archive"):
            committed = folder / paths[key].name
            assert same_up_to_rounding(paths[key].read_text(), committed.read_text(), 1e-12), (
                f"{committed} is stale: run `sharprgb artifacts --only ocio`"
            )
    with zipfile.ZipFile(COMMITTED / "config.ocioz") as archive:
        assert archive.namelist() == ["config.ocio"]  # no LUT files: analytic transforms only
        assert archive.read("config.ocio") == (COMMITTED / "config.ocio").read_bytes()
    # the Blender build's LUTs (baked from the reimplemented views) travel in its archive
    luts = sorted(p.name for p in (tmp_path / "blender" / "luts").iterdir())
    assert luts == sorted(p.name for p in (COMMITTED / "blender" / "luts").iterdir())
    for name in luts:
        fresh_lut = (tmp_path / "blender" / "luts" / name).read_text()
        committed_lut = (COMMITTED / "blender" / "luts" / name).read_text()
        assert same_up_to_rounding(fresh_lut, committed_lut, 2e-7), (
            f"ocio/blender/luts/{name} is stale: run `sharprgb artifacts --only ocio`")
    with zipfile.ZipFile(COMMITTED / "blender" / "config.ocioz") as archive:
        assert archive.namelist() == ["config.ocio", *(f"luts/{name}" for name in luts)]
        assert archive.read("config.ocio") == (COMMITTED / "blender" / "config.ocio").read_bytes()


def test_rebuild_is_byte_identical(tmp_path: Path) -> None:
    first = {k: p.read_bytes() for k, p in write_configs(tmp_path / "config.ocio").items()}
    again = {k: p.read_bytes() for k, p in write_configs(tmp_path / "config.ocio").items()}
    assert first == again
    assert {p.stat().st_mode & 0o777 for p in tmp_path.iterdir()} <= {0o644, 0o664, 0o666}


def test_archive_extracts_readable_and_is_reproducible(tmp_path: Path) -> None:
    """The .ocioz member is a 0644 regular file with a fixed time; fresh builds are equal."""
    with zipfile.ZipFile(COMMITTED / "config.ocioz") as archive:
        (info,) = archive.infolist()
        mode = info.external_attr >> 16
        assert info.create_system == 3 and stat.S_ISREG(mode)  # Unix mode bits, honoured
        assert stat.S_IMODE(mode) == 0o644, oct(stat.S_IMODE(mode))
        assert info.date_time == FIXED_ZIP_TIME
        extracted = Path(archive.extract(info, tmp_path / "out"))
    extracted.chmod(stat.S_IMODE(mode))  # as unzip does; Python's zipfile leaves the umask's
    assert stat.S_IMODE(extracted.stat().st_mode) == 0o644
    assert extracted.read_bytes() == (COMMITTED / "config.ocio").read_bytes()
    first = write_configs(tmp_path / "a" / "config.ocio")["archive"].read_bytes()
    second = write_configs(tmp_path / "b" / "config.ocio")["archive"].read_bytes()
    assert first == second  # no write time inside: two fresh builds give the same bytes
    loaded = ocio.Config.CreateFromFile(str(tmp_path / "b" / "config.ocioz"))
    assert loaded.getColorSpace("scene_linear").getName() == "Linear Sharp RGB"


def test_a_config_with_lut_files_is_refused_before_writing(tmp_path: Path, monkeypatch) -> None:
    import sharprgb.ocio.config_files as files

    monkeypatch.setattr(files.generator, "serialize", lambda config: "- !<FileTransform> {}")
    with pytest.raises(SharpRGBError, match="LUT files"):
        write_configs(tmp_path / "config.ocio")
    assert not any(tmp_path.iterdir())


def test_profiles_and_twin(config: ocio.Config) -> None:
    twin = ocio.Config.CreateFromFile(str(COMMITTED / "config-v2.0.ocio"))
    assert (config.getMajorVersion(), config.getMinorVersion()) == (2, 1)
    assert (twin.getMajorVersion(), twin.getMinorVersion()) == (2, 0)
    only_main = set(config.getLookNames()) - set(twin.getLookNames())
    assert only_main == {"ACES 1.3 Reference Gamut Compression"}  # the one 2.1-only builtin
    # OCIO 2.0 may lack the HLG display builtin (added for the 2.1 configs): the twin drops it
    assert [n for n in config.getColorSpaceNames() if n != "Rec.2100-HLG - Display"] == list(
        twin.getColorSpaceNames())
    text = (COMMITTED / "config.ocio").read_text()
    assert "FileTransform" not in text and "search_path: \"\"" in text


def test_validates_without_log_messages(config: ocio.Config) -> None:
    messages: list[str] = []
    ocio.SetLoggingFunction(messages.append)
    try:
        ocio.Config.CreateFromFile(str(COMMITTED / "config.ocio")).validate()
    finally:
        ocio.ResetToDefaultLoggingFunction()
    assert messages == []


# --- content -------------------------------------------------------------------------------


def test_roles(config: ocio.Config) -> None:
    role = {name: config.getColorSpace(name).getName() for name, _ in config.getRoles()}
    assert role["scene_linear"] == role["rendering"] == role["default_float"] == "Linear Sharp RGB"
    assert role["aces_interchange"] == "ACES2065-1"
    assert role["cie_xyz_d65_interchange"] == "CIE XYZ-D65 - Display-referred"
    assert role["compositing_log"] == role["color_timing"] == "ACEScct"
    texture = "sRGB Encoded Rec.709 (sRGB)"
    for name in ("color_picking", "texture_paint", "matte_paint", "default_byte",
                 "default_sequencer"):
        assert role[name] == texture
    assert role["data"] == "Raw" and config.getColorSpace("Non-Color").isData()
    assert config.getColorSpace("sRGB - Texture").getName() == texture
    assert config.getColorSpace("Gamma 2.2 Rec.709").getName() == "Gamma 2.2 Encoded Rec.709"
    assert config.getColorSpace("CIE XYZ-D65").getReferenceSpaceType() == (
        ocio.REFERENCE_SPACE_SCENE
    )
    assert config.getColorSpace("Linear Sharp RGB (E)") is not None


def test_displays_and_views(config: ocio.Config) -> None:
    displays = list(config.getDisplays())
    assert displays == ["sRGB - Display", "Display P3 - Display", "Gamma 2.2 Rec.709 - Display",
                        "Rec.1886 Rec.709 - Display", "Rec.2100-PQ - Display",
                        "Rec.2100-HLG - Display", "ST2084-P3-D65 - Display"]
    assert config.getDefaultDisplay() == "sRGB - Display"
    for display in displays[:4]:
        aces = "ACES 1.1 - SDR Video (P3 lim)" if "P3" in display else "ACES 1.0 - SDR Video"
        assert list(config.getViews(display)) == ["Un-tone-mapped", aces, "Raw"]
        assert config.getDefaultView(display) == "Un-tone-mapped"
    # The viewing rule keeps the tone map off display-referred (texture) spaces.
    textured = list(config.getViews("sRGB - Display", "sRGB Encoded Rec.709 (sRGB)"))
    assert "ACES 1.0 - SDR Video" not in textured and "Un-tone-mapped" in textured


def test_output_color_spaces_bake_their_view(config: ocio.Config) -> None:
    values = grid(0.0, 8.0, 7)
    for display in d.DISPLAYS:
        aces = display.views[1]
        baked = apply(config, "Linear Sharp RGB", f"{display.name} ({aces})", values)
        view = ocio.DisplayViewTransform("Linear Sharp RGB", display.name, aces)
        np.testing.assert_allclose(baked, apply(config, view, None, values), atol=1e-6)


def test_file_rules(config: ocio.Config) -> None:
    def rule(path: str) -> str:
        found = config.getColorSpaceFromFilepath(path)
        return found[0] if isinstance(found, tuple) else found

    assert rule("shot/beauty.0001.exr") == rule("BEAUTY.EXR") == "Linear Sharp RGB"
    for path in ("albedo.png", "photo.JPG", "label.jpeg", "decal.tga"):
        assert rule(path) == "sRGB Encoded Rec.709 (sRGB)"


# --- numbers: matrices from one source, checked against colour-science -----------------------


@pytest.mark.parametrize("definition", [s for s in d.SCENE_SPACES if s.space], ids=str)
def test_config_matrices_are_the_spaces_module(config: ocio.Config, definition) -> None:
    space = config.getColorSpace(definition.ocio_name)
    transform = space.getTransform(ocio.COLORSPACE_DIR_FROM_REFERENCE)
    expected = COLOR_SPACES[definition.space].matrix_from_XYZ_D65
    if transform is None:  # the reference space itself
        np.testing.assert_array_equal(expected, np.eye(3))
    else:
        np.testing.assert_allclose(matrix_of(transform), expected, rtol=0, atol=1e-13)


def test_sharp_matrices_are_cat_sharp(config: ocio.Config) -> None:
    sharp_e = matrix_of(config.getColorSpace("Linear Sharp RGB (E)").getTransform(
        ocio.COLORSPACE_DIR_FROM_REFERENCE))
    np.testing.assert_allclose(sharp_e, colour.adaptation.CAT_SHARP, atol=1e-13)
    sharp = matrix_of(config.getColorSpace("Linear Sharp RGB").getTransform(
        ocio.COLORSPACE_DIR_FROM_REFERENCE))
    np.testing.assert_allclose(sharp, SHARP_D65, atol=1e-12)
    np.testing.assert_allclose(apply(config, "CIE XYZ-D65", "Linear Sharp RGB", XYZ_D65[None]),
                               [[1, 1, 1]], atol=1e-6)


@pytest.mark.parametrize("name", sorted(COLOUR_SPACES))
def test_linear_spaces_match_colour(config: ocio.Config, name: str) -> None:
    XYZ = grid(-0.2, 1.5, 5)
    space = COLOUR_SPACES[name].copy()
    space.use_derived_transformation_matrices(True)  # from the primaries, not rounded tables
    expected = colour.XYZ_to_RGB(
        XYZ, space, illuminant=colour.XYZ_to_xy(XYZ_D65),
        chromatic_adaptation_transform="Bradford",
    )
    np.testing.assert_allclose(apply(config, "CIE XYZ-D65", name, XYZ), expected, atol=2e-6)


def test_curves_match_colour(config: ocio.Config) -> None:
    linear = np.linspace(0.0, 1.0, 101)[:, None] * np.ones(3)
    srgb = apply(config, "Linear Rec.709 (sRGB)", "sRGB Encoded Rec.709 (sRGB)", linear)
    np.testing.assert_allclose(srgb, colour.cctf_encoding(linear, "sRGB"), atol=2.5e-4)
    g22 = apply(config, "Linear Rec.709 (sRGB)", "Gamma 2.2 Encoded Rec.709", linear)
    np.testing.assert_allclose(g22, linear ** (1 / 2.2), atol=2.5e-4)
    hdr = np.geomspace(1e-4, 60.0, 200)[:, None] * np.ones(3)
    acescct = apply(config, "ACEScg", "ACEScct", hdr)
    np.testing.assert_allclose(acescct, colour.models.log_encoding_ACEScct(hdr), atol=1e-5)
    # Sharp Log, closed form: (log2 x + 9) / 15 above 2^-7, its tangent line below.
    x = np.concatenate([np.linspace(-0.002, 0.0078, 50), np.geomspace(0.0079, 60.0, 200)])
    expected = np.where(
        x > 2**-7, (np.log2(np.maximum(x, 1e-12)) + 9) / 15,
        2 / 15 + (x - 2**-7) / (15 * np.log(2) * 2**-7),
    )
    log = apply(config, "Linear Sharp RGB", "Sharp Log", x[:, None] * np.ones(3))
    np.testing.assert_allclose(log[:, 0], expected, atol=1e-5)


_DECODED_RANGE = re.compile(r"Code values 0 to 1 hold linear (\S+) to (\S+)\.")


@pytest.mark.parametrize(("name", "linear", "expected"), [
    # Sharp Log's toe is the tangent of (log2 x + 9) / 15 at 2^-7; code 1 is 2^6.
    ("Sharp Log", "Linear Sharp RGB", (2**-7 * (1 - 2 * np.log(2)), 64.0)),
    ("ACEScct", "ACEScg", tuple(colour.models.log_decoding_ACEScct(np.array([0.0, 1.0])))),
])
def test_log_descriptions_state_the_range_ocio_evaluates(config: ocio.Config, name: str,
                                                          linear: str, expected) -> None:
    found = _DECODED_RANGE.search(config.getColorSpace(name).getDescription())
    assert found, config.getColorSpace(name).getDescription()
    stated = np.array([float(found[1]), float(found[2])])
    codes = np.array([[0.0] * 3, [1.0] * 3])
    evaluated = apply(config, name, linear, codes)[:, 0]  # OCIO's default CPU processor
    np.testing.assert_allclose(stated, evaluated, rtol=1e-4)  # stated to 5 digits
    np.testing.assert_allclose(stated, expected, rtol=1e-4)
    assert "0.0026" not in config.getColorSpace(name).getDescription()


def test_every_space_round_trips(config: ocio.Config) -> None:
    """Space → reference → space with two processors (so OCIO cannot cancel them)."""
    scene_reference, display_reference = "CIE XYZ-D65", "CIE XYZ-D65 - Display-referred"
    for name in config.getColorSpaceNames(ocio.SEARCH_REFERENCE_SPACE_ALL, ocio.COLORSPACE_ALL):
        space = config.getColorSpace(name)
        if space.isData():
            continue
        display = space.getReferenceSpaceType() == ocio.REFERENCE_SPACE_DISPLAY
        reference = display_reference if display else scene_reference
        encoded = space.getEncoding() in ("sdr-video", "hdr-video", "log")
        values = grid(0.02, 0.98, 7) if encoded else grid(-0.25, 2.0, 7)
        tolerance = 2.5e-4 if encoded else 1e-5
        stated = next((x.round_trip for x in d.HDR_DISPLAYS if x.name == name), None)
        if stated is not None:  # OCIO's float32 PQ / HLG, as the description states
            tolerance = stated.lossless
        if space.getFamily() == "Output":
            # ACES 1.x's red modifier and glow invert only approximately, and its tone scale
            # never reaches fully saturated display colors: moderate colors within 1e-2,
            # greys within the curve tolerance.
            values = grid(0.05, 0.8, 7)
            values = values[np.ptp(values, axis=1) <= 0.4]
            back = apply(config, reference, name, apply(config, name, reference, values))
            np.testing.assert_allclose(back, values, atol=1e-2, err_msg=name)
            values = np.linspace(0.02, 0.9, 45)[:, None] * np.ones(3)
        back = apply(config, reference, name, apply(config, name, reference, values))
        np.testing.assert_allclose(back, values, atol=tolerance, err_msg=name)


# --- adaptation: the paper's von Kries, three ways --------------------------------------------


@pytest.mark.parametrize("illuminant", list(d.ADAPTATION_ILLUMINANTS))
def test_adaptation_is_von_kries_in_sharp(config: ocio.Config, illuminant: str) -> None:
    white = white_XYZ(illuminant)
    von_kries = colour.adaptation.matrix_chromatic_adaptation_VonKries(
        white, XYZ_D65, transform="Sharp"
    )
    np.testing.assert_allclose(adaptation_matrix(illuminant, "D65", "sharp"), von_kries,
                               atol=1e-12)  # the prefilter's matrix is colour's
    expected_sharp = SHARP_D65 @ von_kries @ np.linalg.inv(SHARP_D65)
    np.testing.assert_allclose(expected_sharp, np.diag(np.diag(expected_sharp)), atol=1e-12)

    look = config.getLook(f"{illuminant} to D65")
    assert look.getProcessSpace() == "Linear Sharp RGB"
    np.testing.assert_allclose(matrix_of(look.getTransform()), expected_sharp, atol=1e-12)
    named = config.getNamedTransform(f"{illuminant} to D65 - Sharp von Kries")
    np.testing.assert_allclose(matrix_of(named.getTransform(ocio.TRANSFORM_DIR_FORWARD)),
                               expected_sharp, atol=1e-12)
    space = config.getColorSpace(f"Linear Sharp RGB ({illuminant} scene white, adapted to D65)")
    to_xyz = space.getTransform(ocio.COLORSPACE_DIR_TO_REFERENCE)
    parts = [matrix_of(t) for t in to_xyz]
    np.testing.assert_allclose(parts[1] @ parts[0], von_kries @ np.linalg.inv(SHARP_D65),
                               atol=1e-12)

    # Through OCIO's float32 processors the illuminant's white lands on D65.
    white_sharp = (SHARP_D65 @ white)[None]
    lookt = ocio.LookTransform("Linear Sharp RGB", "Linear Sharp RGB", look.getName())
    np.testing.assert_allclose(apply(config, lookt, None, white_sharp), [[1, 1, 1]], atol=1e-6)
    np.testing.assert_allclose(apply(config, space.getName(), "CIE XYZ-D65", white_sharp),
                               XYZ_D65[None], atol=1e-6)
    ntf = named.getTransform(ocio.TRANSFORM_DIR_FORWARD)
    np.testing.assert_allclose(apply(config, ntf, None, white_sharp), [[1, 1, 1]], atol=1e-6)


# --- interoperability with OCIO's built-in ACES configs ---------------------------------------


def _shared_names(ours: ocio.Config, theirs: ocio.Config) -> list[tuple[str, str]]:
    pairs = []
    for name in ours.getColorSpaceNames(ocio.SEARCH_REFERENCE_SPACE_ALL, ocio.COLORSPACE_ALL):
        for candidate in (name, *ours.getColorSpace(name).getAliases()):
            found = theirs.getColorSpace(candidate)
            if found is not None:
                pairs.append((name, found.getName()))
                break
    return pairs


def test_interoperates_with_builtin_cg_config(config: ocio.Config) -> None:
    theirs = ocio.Config.CreateFromFile("ocio://cg-config-latest")
    pairs = _shared_names(config, theirs)
    assert {"ACES2065-1", "ACEScg", "ACEScct", "Linear Rec.709 (sRGB)", "Linear Rec.2020",
            "Linear P3-D65", "sRGB Encoded Rec.709 (sRGB)", "Gamma 2.2 Encoded Rec.709",
            "sRGB - Display", "Display P3 - Display", "Rec.1886 Rec.709 - Display",
            "Gamma 2.2 Rec.709 - Display", "Raw"} <= {ours for ours, _ in pairs}
    values = grid(0.0, 1.0, 11)
    for ours, builtin in pairs:
        processor = ocio.Config.GetProcessorFromConfigs(config, ours, theirs, builtin)
        out = values.astype(np.float32).copy()
        processor.getDefaultCPUProcessor().applyRGB(out)
        np.testing.assert_allclose(out, values, atol=1e-5, err_msg=ours)


def test_interoperates_with_builtin_aces13_config(config: ocio.Config) -> None:
    """The profile-2.1 built-in config (ACES 1.3): same spaces, same ACES 1.0 SDR view.

    Its displays use the older negative handling (sRGB's linear toe, clamped powers) where
    ours mirror negatives as cg-config-latest does, so OCIO cannot cancel the two curves and
    evaluates them with its fast power: 2.5e-4, the curve tolerance.
    """
    theirs = ocio.Config.CreateFromFile("ocio://cg-config-v1.0.0_aces-v1.3_ocio-v2.1")
    values = grid(0.0, 1.0, 11)
    for ours, builtin in _shared_names(config, theirs):
        processor = ocio.Config.GetProcessorFromConfigs(config, ours, theirs, builtin)
        out = values.astype(np.float32).copy()
        processor.getDefaultCPUProcessor().applyRGB(out)
        curved = config.getColorSpace(ours).getEncoding() in ("sdr-video", "log")
        np.testing.assert_allclose(out, values, atol=2.5e-4 if curved else 1e-5, err_msg=ours)
    scene = grid(0.0, 16.0, 9)
    for display in ("sRGB - Display", "Rec.1886 Rec.709 - Display"):
        view = ocio.DisplayViewTransform("ACEScg", display, "ACES 1.0 - SDR Video")
        ours_out = np.clip(apply(config, view, None, scene), 0, 1)
        theirs_out = np.clip(apply(theirs, view, None, scene), 0, 1)
        np.testing.assert_allclose(ours_out, theirs_out, atol=1e-4, err_msg=display)


# --- a measured light, and mistakes ------------------------------------------------------------


def _led_csv(path: Path) -> Path:
    wavelengths = np.arange(380, 781, 5)
    power = np.exp(-0.5 * ((wavelengths - 450) / 12) ** 2) + 0.8 * np.exp(
        -0.5 * ((wavelengths - 590) / 60) ** 2
    )
    rows = "\n".join(f"{w},{p:.6f}" for w, p in zip(wavelengths, power, strict=True))
    path.write_text("wavelength,Studio LED\n" + rows + "\n")
    return path


def test_measured_light_adds_look_named_transform_and_space(tmp_path: Path, capsys) -> None:
    led = _led_csv(tmp_path / "led.csv")
    output = tmp_path / "cfg" / "config.ocio"
    assert main(["ocio", "build", "--output", str(output), "--illuminant", str(led),
                 "--name", "Studio LED"]) == 0
    assert "Studio LED to D65" in capsys.readouterr().out
    config = ocio.Config.CreateFromFile(str(output))
    white_sharp = (SHARP_D65 @ white_XYZ(get_illuminant(led)))[None]
    look = ocio.LookTransform("Linear Sharp RGB", "Linear Sharp RGB", "Studio LED to D65")
    np.testing.assert_allclose(apply(config, look, None, white_sharp), [[1, 1, 1]], atol=1e-6)
    name = "Linear Sharp RGB (Studio LED scene white, adapted to D65)"
    np.testing.assert_allclose(apply(config, name, "CIE XYZ-D65", white_sharp), XYZ_D65[None],
                               atol=1e-6)
    assert config.getNamedTransform("Studio LED to D65 - Sharp von Kries") is not None
    assert sorted(p.name for p in output.parent.iterdir()) == [
        "config-v2.0.ocio", "config-v2.4.ocio", "config-v2.5.ocio", "config.ocio",
        "config.ocioz"]


@pytest.mark.parametrize("arguments, message", [
    (["--illuminant", "{bad}"], "only one column"),
    (["--illuminant", "{missing}"], "not found"),
    (["--illuminant", "A", "--name", "A"], "already exists"),
    (["--illuminant", "A", "--name", "A, B"], "free of"),
    (["--name", "Lamp"], "--name needs an --illuminant"),
    (["--illuminant", "FL22"], "closest: FL2"),
    (["--profile", "2.7"], "not one the generator writes"),
    (["--profile", "two"], "expected MAJOR.MINOR"),
    (["--host", "blender", "--profile", "1.0"], "not one the generator writes"),
])
def test_bad_build_requests_write_nothing(tmp_path: Path, capsys, arguments, message) -> None:
    bad = tmp_path / "bad.csv"
    bad.write_text("garbage\n1;2;x\n")
    arguments = [a.format(bad=bad, missing=tmp_path / "nope.csv") for a in arguments]
    output = tmp_path / "out" / "config.ocio"
    assert main(["ocio", "build", "--output", str(output), *arguments]) == 2
    error = capsys.readouterr().err.strip()
    assert error.startswith("sharprgb: error:") and message in error and "\n" not in error
    assert not output.parent.exists() or not any(output.parent.iterdir())


def test_clashing_label_is_refused_by_the_library() -> None:
    with pytest.raises(SharpRGBError, match="already exists"):
        build_config([adaptation_for("D65", label="FL2")])


def test_serialize_is_the_archived_text() -> None:
    # Equal but for the last printed digit of a matrix entry on another CPU (BLAS kernels).
    assert same_up_to_rounding(serialize(build_config()), (COMMITTED / "config.ocio").read_text(),
                               1e-12)


def test_interop_ids_from_profile_2_5_and_aliases_everywhere() -> None:
    """ColorInterop IDs where profile 2.5 carries them; the same strings resolve as aliases in
    every file, so hosts that hard-code them keep working."""
    newest = ocio.Config.CreateFromFile(str(COMMITTED / "config-v2.5.ocio"))
    assert newest.getColorSpace("Linear Sharp RGB").getInteropID() == "sharprgb:lin_sharp_scene"
    assert newest.getColorSpace("ACEScg").getInteropID() == "lin_ap1_scene"
    assert newest.getColorSpace("Raw").getInteropID() == "data"
    assert newest.getColorSpace("sRGB - Display").getInteropID() == "srgb_rec709_display"
    assert newest.getColorSpace("Rec.2100-PQ - Display").getInteropID() == "pq_rec2020_display"
    assert newest.getColorSpace("ACEScct").getInteropID() == ""  # not in the recommendations
    for name in ("config.ocio", "config-v2.0.ocio", "blender/config.ocio"):
        config = ocio.Config.CreateFromFile(str(COMMITTED / name))
        assert "Rec.709" in config.getColorSpace("lin_rec709_scene").getName(), name
        assert config.getColorSpace("lin_ap1_scene").getName() == "ACEScg", name
    assert "interop_id" not in (COMMITTED / "config.ocio").read_text()


def test_blender_build_keeps_sharp_scene_linear_and_blenders_names() -> None:
    config = ocio.Config.CreateFromFile(str(COMMITTED / "blender" / "config.ocio"))
    assert config.getColorSpace("scene_linear").getName() == "Linear Sharp RGB"
    assert config.getColorSpace("data").getName() == "Non-Color"
    assert config.getColorSpace("Non-Color").isData()
    assert list(config.getActiveDisplays())[:2] == ["sRGB", "Display P3"]
    description = config.getDescription()
    assert "needs OpenColorIO 2.1 or newer" in description and "Blender 3.4" in description
    twin = ocio.Config.CreateFromFile(str(COMMITTED / "blender" / "config-v2.4.ocio"))
    assert "needs OpenColorIO 2.4 or newer" in twin.getDescription()
    # an sRGB-encoded 8-bit value decodes to the same color as Blender's sRGB texture space
    rgb = np.array([[200, 63, 30]], np.float32) / 255
    decoded = apply(config, "sRGB", "Linear Rec.709", rgb)
    codes = rgb.astype(np.float64)
    expected = np.where(codes <= 0.04045, codes / 12.92, ((codes + 0.055) / 1.055) ** 2.4)
    np.testing.assert_allclose(decoded, expected, atol=2e-6)
