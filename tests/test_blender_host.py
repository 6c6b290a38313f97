"""The Blender build of the config in real Blender (the PyPI bpy wheels, headless).

Each test starts a fresh Blender (``tests/bpy_venvs.py``): Blender reads ``$OCIO`` once.
Blender's own config inside the wheel is the reference for what Blender does with its own
names; ours must do the same for the same colors, with Linear Sharp RGB as scene_linear.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import OpenImageIO as oiio
import PyOpenColorIO as ocio
import pytest

from bpy_venvs import VERSIONS, blender_config, run_blender
from sharprgb.spaces import COLOR_SPACES

REPO = Path(__file__).resolve().parents[1]
SCRIPTS = Path(__file__).with_name("blender")
BLENDER_BUILD = REPO / "ocio" / "blender" / "config.ocio"
BLENDER_BUILD_24 = REPO / "ocio" / "blender" / "config-v2.4.ocio"
GENERIC = REPO / "ocio" / "config.ocio"
FALLBACK_SIGNS = ("Could not find role", "Failed to load", "using raw instead",
                  "not found, setting", "fallback")

#: Linear Sharp RGB -> Linear Rec.709, from sharprgb's own matrices (colour-science's
#: primaries): what our EXRs must equal once converted.
SHARP_TO_REC709 = COLOR_SPACES["srgb"].matrix_from_XYZ_D65 @ COLOR_SPACES["sharp"].matrix_to_XYZ_D65


def _loaded(version: str, config: Path | None) -> dict:
    return run_blender(version, SCRIPTS / "host_load.py", config=config, timeout=300)


@pytest.fixture(scope="module", params=VERSIONS)
def version(request) -> str:
    return request.param


def _blender_names(version: str) -> set[str]:
    """Every color space name (not alias) in Blender's own config of ``version``."""
    config = ocio.Config.CreateFromFile(str(blender_config(version)))
    return {space.getName() for space in config.getColorSpaces()}


#: Blender names the build does not carry yet, and why (reimplementation pending):
#: Filmic's curves exist only as Blender's LUT files (no published formula); AgX and Khronos
#: PBR Neutral come with the views of tests/test_blender_views.py.
NOT_CARRIED = {"Filmic Log", "Filmic sRGB", "AgX Log", "AgX Base sRGB",
               "Khronos PBR Neutral sRGB", "Luminance Compensation Rec.2020",
               "AgX Base Rec.1886", "AgX Base Display P3", "AgX Base Rec.2020"}


def test_blender_build_loads_with_no_fallback(version: str) -> None:
    report = _loaded(version, BLENDER_BUILD)
    log = report["_log"]
    assert "Using" in log and str(BLENDER_BUILD) in log, log[-2000:]
    problems = [line for line in log.splitlines()
                if any(sign in line for sign in FALLBACK_SIGNS) and "scene view" not in line]
    assert not problems, problems
    assert report["missing_config"] in (None, False)
    ours = ocio.Config.CreateFromFile(str(BLENDER_BUILD))
    assert report["displays"] == list(ours.getActiveDisplays())
    for display, views in report["views"].items():
        assert views == list(ours.getViews(display)), display
    assert "Standard" in report["views"]["sRGB"] and "Raw" in report["views"]["sRGB"]
    if version.startswith("5."):
        assert report["working_space"] in (None, "Linear Sharp RGB",
                                           "sharprgb:lin_sharp_scene", "lin_sharp_scene")


def test_aces_2_views_and_hdr_displays_with_the_profile_2_4_build_on_blender_5() -> None:
    report = _loaded("5.0.1", BLENDER_BUILD_24)
    assert "ACES 2.0" in report["views"]["sRGB"]
    assert "ACES 2.0 - HDR 1000 nits" in report["views"]["Rec.2100-PQ"]
    # Blender 5 shows HDR (is_hdr) on the PQ and HLG displays, not on the SDR ones
    assert report["is_hdr"] == {display: display.startswith("Rec.2100")
                                for display in report["displays"]}
    generic = _loaded("5.0.1", REPO / "ocio" / "config-v2.4.ocio")
    assert generic["is_hdr"] == {display: display.startswith(("Rec.2100", "ST2084"))
                                 for display in generic["displays"]}


#: The build each Blender should start with (docs/hosts.md): 4.2 links OCIO 2.3, 5.0 2.4.
RECOMMENDED = {"4.2.23": BLENDER_BUILD, "5.0.1": BLENDER_BUILD_24}


def test_blender_names_are_real_color_space_names(version: str) -> None:
    """Every name Blender's own config has is a *name* in ours (the API refuses aliases)."""
    report = _loaded(version, RECOMMENDED[version])
    missing = _blender_names(version) - set(report["colorspaces"]) - NOT_CARRIED
    assert not missing, sorted(missing)
    for name in ("sRGB", "Non-Color", "Linear Rec.709", "Linear Rec.2020", "ACEScg",
                 "ACES2065-1", "Linear CIE-XYZ D65", "Linear CIE-XYZ E", "Display P3",
                 "Rec.2100-PQ", "Rec.2100-HLG"):
        assert name in report["colorspaces"], name


def test_the_generic_build_reproduces_the_breakage_blender_users_hit(version: str) -> None:
    """The issue's starting point: in the generic build "Non-Color" is only an alias."""
    report = _loaded(version, GENERIC)
    assert "Non-Color" not in report["colorspaces"] and "sRGB" not in report["colorspaces"]


#: Samples inside Rec.709 and a wide-gamut set, as Linear Rec.709 (negatives allowed).
def _samples() -> np.ndarray:
    rng = np.random.default_rng(7)
    inside = rng.uniform(0.0, 1.0, (200, 3))
    wide = rng.uniform(-0.2, 1.5, (100, 3))
    return np.vstack([inside, wide, [[0.18, 0.18, 0.18], [1.0, 1.0, 1.0]]]).astype(np.float32)


def _apply(config: ocio.Config, source: str, target: str, rgb: np.ndarray) -> np.ndarray:
    cpu = config.getProcessor(source, target).getDefaultCPUProcessor()
    out = np.ascontiguousarray(rgb.copy())
    cpu.applyRGB(out)
    return out


@pytest.mark.parametrize("blender_version", VERSIONS)
def test_each_shared_name_converts_as_in_blenders_config(blender_version: str) -> None:
    """For the same color (Linear Rec.709), every shared scene name encodes the same values."""
    theirs = ocio.Config.CreateFromFile(str(blender_config(blender_version)))
    ours = ocio.Config.CreateFromFile(str(RECOMMENDED[blender_version]))
    shared = sorted((_blender_names(blender_version) - NOT_CARRIED)
                    & {s.getName() for s in ours.getColorSpaces()})
    rgb = _samples()
    checked = []
    for name in shared:
        if theirs.getColorSpace(name).isData():
            assert ours.getColorSpace(name).isData(), name
            continue
        expected = _apply(theirs, "Linear Rec.709", name, rgb)
        got = _apply(ours, "Linear Rec.709", name, rgb)
        if ours.getColorSpace(name).getEncoding() in ("sdr-video", "hdr-video"):
            # Code values a display shows: below 0 nothing.  Blender extends its display
            # curves linearly (or clamps) below 0, ours mirror them (invertible out of gamut).
            expected, got = np.clip(expected, 0, 1), np.clip(got, 0, 1)
        finite = np.isfinite(expected).all(axis=1)
        # Blender's matrices are written to 7 digits and its E -> D65 matrix rounds the D65
        # chromaticity (5e-5); ours come from colour-science in float64.  Measured: 2.7e-4
        # at most (Display P3 in 4.2, a wide-gamut sample near the curve's toe), 0.07 of an
        # 8-bit code value; 5e-4 is 0.13 of one.
        assert np.allclose(got[finite], expected[finite], atol=5e-4, rtol=2e-4), name
        checked.append(name)
    assert {"sRGB", "Linear Rec.2020", "ACEScg", "Rec.1886", "Linear CIE-XYZ E"} <= set(checked)


def test_textures_in_a_file_saved_under_blenders_config_render_decoded(
        version: str, tmp_path: Path) -> None:
    """sRGB / Non-Color / Linear Rec.709 textures saved by Blender render as under its config."""
    run_blender(version, SCRIPTS / "host_textures.py", "make", str(tmp_path), timeout=300)
    theirs = run_blender(version, SCRIPTS / "host_textures.py", "render", str(tmp_path),
                         "blender", timeout=300)
    ours = run_blender(version, SCRIPTS / "host_textures.py", "render", str(tmp_path), "ours",
                       config=BLENDER_BUILD, timeout=300)
    assert ours["colorspaces"] == {"srgb": "sRGB", "data": "Non-Color",
                                   "linear": "Linear Rec.709"}
    assert "using raw instead" not in ours["_log"]
    # Blender 5.x keeps the working space a file was saved with (Linear Rec.709 here), so
    # its renders stay Rec.709 until the file is switched (the add-on's job); 4.x renders
    # in the config's scene_linear, Linear Sharp RGB.
    in_rec709 = ours["working_space"] not in (None, "Linear Sharp RGB")
    assert in_rec709 == version.startswith("5."), ours["working_space"]
    for key in ("srgb", "data", "linear"):
        reference = _pixels(tmp_path / f"blender-{key}.exr")
        rendered = _pixels(tmp_path / f"ours-{key}.exr")
        # data textures are never converted.
        as_rec709 = rendered if key == "data" or in_rec709 else rendered @ SHARP_TO_REC709.T
        # rtol 1e-3: with a scene_linear other than Rec.709, Cycles converts byte textures
        # once into half-float textures (11-bit mantissa: 4.9e-4); measured 3.9e-4 at most.
        assert np.allclose(as_rec709, reference, atol=1e-5, rtol=1e-3), (
            key, as_rec709[0], reference[0])
    srgb = _pixels(tmp_path / "blender-srgb.exr")[0]
    # the independent decode: the IEC 61966-2-1 curve of code 200/255, 63/255, 30/255
    codes = np.array([200, 63, 30]) / 255
    decoded = np.where(codes <= 0.04045, codes / 12.92, ((codes + 0.055) / 1.055) ** 2.4)
    assert np.allclose(srgb, decoded, atol=1e-5)
    if not in_rec709:
        assert not np.allclose(_pixels(tmp_path / "ours-srgb.exr")[0], srgb, atol=1e-3)
    assert theirs["colorspaces"]["srgb"] == "sRGB"


def test_a_texture_tagged_srgb_falls_back_to_raw_in_the_generic_build(tmp_path: Path) -> None:
    """The breakage the Blender build fixes: the same file under the generic config."""
    run_blender("5.0.1", SCRIPTS / "host_textures.py", "make", str(tmp_path), timeout=300)
    generic = run_blender("5.0.1", SCRIPTS / "host_textures.py", "render", str(tmp_path),
                          "generic", config=GENERIC, timeout=300)
    assert "using raw instead" in generic["_log"]


def _pixels(path: Path) -> np.ndarray:
    image = oiio.ImageBuf(str(path))
    assert not image.has_error, image.geterror()
    return image.get_pixels(oiio.FLOAT)[..., :3].reshape(-1, 3)


def _png(path: Path) -> np.ndarray:
    image = oiio.ImageBuf(str(path))
    assert not image.has_error, image.geterror()
    return image.get_pixels(oiio.UINT8)[..., :3].astype(int)


@pytest.fixture(scope="module")
def views_rendered(tmp_path_factory) -> dict[str, tuple[Path, Path, dict]]:
    """Per Blender version: the test chart through every view, with ours and with Blender's."""
    rendered = {}
    for version in VERSIONS:
        ours, theirs = (tmp_path_factory.mktemp(f"{tag}-{version}") for tag in ("ours", "theirs"))
        report = run_blender(version, SCRIPTS / "host_views.py", str(ours),
                             config=RECOMMENDED[version], timeout=600)
        run_blender(version, SCRIPTS / "host_views.py", str(theirs), timeout=600)
        rendered[version] = (ours, theirs, report)
    return rendered


def test_every_view_and_look_can_be_set_and_renders(views_rendered, version: str) -> None:
    ours, _, report = views_rendered[version]
    assert not report["failed"], report["failed"]
    config = ocio.Config.CreateFromFile(str(RECOMMENDED[version]))
    expected = {f"{display}__{view}__None.png" for display in config.getActiveDisplays()
                for view in config.getViews(display)}
    assert expected <= set(report["written"])
    looks = [name for name in report["written"] if "__AgX__AgX - " in name]
    with_agx = [d for d in config.getActiveDisplays() if "AgX" in config.getViews(d)]
    assert len(with_agx) == 4 and len(looks) == 9 * len(with_agx), looks


def test_our_views_show_what_blenders_own_views_show(views_rendered, version: str) -> None:
    """The same colors through our view on Sharp and Blender's on Rec.709: 8-bit PNGs.

    Blender's config is the reference; the chart is an sRGB texture at emission strength 4.
    """
    ours, theirs, _ = views_rendered[version]
    shared = sorted({p.name for p in ours.glob("*.png")} & {p.name for p in theirs.glob("*.png")}
                    - {"chart.png"})
    assert len(shared) >= 60, shared
    for name in shared:
        display, view, look = name[:-4].split("__")
        if view == "Raw":  # raw scene-linear values: Sharp here, Rec.709 there
            continue
        reference, got = _png(theirs / name), _png(ours / name)
        error = np.abs(got - reference).max(axis=-1).ravel()
        if view == "False Color":
            # a step function of luminance: a color a hair from a band edge may change band
            # (measured up to 1.1 % of the chart's pixels with the contrast looks)
            assert np.percentile(error, 99) <= 1 and (error > 1).mean() <= 0.012, name
            continue
        # Away from black every view agrees within 1 code value.  Near black, Standard's
        # steep display curve shows Cycles' half-float texture cache: with a scene_linear
        # other than Rec.709, Cycles stores the decoded texture as half floats in Linear
        # Sharp RGB, whose rounding (~1e-4) a pure Rec.709 primary keeps as crosstalk in the
        # other two channels: up to 6 codes on sRGB, 16 on Rec.1886 (its 1/2.4 power at 0),
        # and still 2 on Rec.1886 for channels at 16-20.
        lit = (reference >= 16).all(axis=-1).ravel()
        assert error[lit].max() <= (2 if view == "Standard" else 1), (name, error[lit].max())
        if view != "Standard":
            assert np.percentile(error, 99) <= 1, (name, np.percentile(error, 99))
        else:
            assert error.max() <= 16, (name, error.max())


def test_fbx_import_with_data_textures(version: str, tmp_path: Path) -> None:
    """Blender's FBX importer tags roughness / metallic "Non-Color" by name: the Blender build
    imports; the generic build, where "Non-Color" is only an alias, fails as users saw."""
    run_blender(version, SCRIPTS / "host_fbx.py", "export", str(tmp_path), timeout=300)
    ours = run_blender(version, SCRIPTS / "host_fbx.py", "import", str(tmp_path),
                       config=RECOMMENDED[version], timeout=300)
    assert ours["ok"], ours.get("error")
    assert ours["colorspaces"] == {"albedo.png": "sRGB", "metallic.png": "Non-Color",
                                   "roughness.png": "Non-Color"}
    assert ours["objects"] == ["Cube"]
    generic = run_blender(version, SCRIPTS / "host_fbx.py", "import", str(tmp_path),
                          config=GENERIC, timeout=300)
    assert not generic["ok"] and 'enum "Non-Color" not found' in generic["error"]
