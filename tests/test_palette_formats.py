"""Every palette format read back by something that is not our writer.

MaterialX's loader and validate(), usd-core, OpenImageIO, zipfile/ElementTree for Krita, and
byte-level ASE / grammar-level GPL / CSS parsers written here from the published layouts (the
ASE and GPL parsers are first checked on real third-party files).  Display-referred values are
compared with colour-science's sRGB encoding, which knows nothing of the OCIO config.
"""

from __future__ import annotations

import csv
import json
import re
import struct
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import colour
import MaterialX as mx
import numpy as np
import OpenImageIO as oiio
import pytest
from numpy.testing import assert_allclose
from pxr import Usd, UsdShade

from sharprgb.palette.charts import chart_layout
from sharprgb.palette.compute import compute_palette
from sharprgb.palette.display import DisplayEncoder, load_ocio_config
from sharprgb.palette.formats import FORMATS, WriteOptions, write_palette
from sharprgb.palette.materials import gather_materials
from sharprgb.palette.tabular import CSV_COLUMNS, PALETTE_JSON_SCHEMA
from sharprgb.spaces import get_space

DATA = Path(__file__).parent / "data_palettes"


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """A mixed palette (ColorChecker, gold, copper, an RGB swatch) under FL2, every format."""
    folder = tmp_path_factory.mktemp("formats")
    rgb = folder / "picked.json"
    rgb.write_text(json.dumps({"brand red": [200, 30, 40]}))
    materials = gather_materials(
        ["colorchecker", "gold", "copper", str(rgb)], rgb_method="passthrough"
    )
    options = WriteOptions(encoder=DisplayEncoder(load_ocio_config()))
    out = {}
    for space in ("sharp", "srgb"):
        palette = compute_palette(materials, "FL2", space, secondary=["A"])
        for fmt, spec in FORMATS.items():
            path = folder / f"FL2_{space}{spec.ending}"
            write_palette(palette, fmt, path, options)
            out[(space, fmt)] = path
        out[space] = palette
    return out


def _srgb():
    # The matrix derived from the primaries and white (as OCIO's configs use), not the
    # 4-decimal one IEC 61966-2-1 prints, which differs by 1e-4.
    space = colour.RGB_COLOURSPACES["sRGB"].copy()
    space.use_derived_transformation_matrices(True)
    return space


D65_XY = np.array([0.3127, 0.3290])


def _display_expected(palette, method="prefiltered"):
    """Display-encoded sRGB by colour-science, from the palette's display XYZ (no OCIO)."""
    linear = colour.XYZ_to_RGB(
        palette.rendered_XYZ(method),
        _srgb(),
        illuminant=D65_XY,
        chromatic_adaptation_transform=None,
    )
    return colour.cctf_encoding(linear, "sRGB")


def _in_gamut(encoded):
    return np.all((encoded >= -1e-5) & (encoded <= 1 + 1e-5), axis=-1)


# --- tabular ----------------------------------------------------------------------------------


def test_csv_round_trips_exactly(written):
    palette = written["sharp"]
    with open(written[("sharp", "csv")], newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    assert tuple(rows[0].keys()) == CSV_COLUMNS and CSV_COLUMNS[:4] == ("name", "r", "g", "b")
    materials = [r for r in rows if r["kind"] != "light"]
    assert [r["name"] for r in materials] == list(palette.names)
    values = np.array([[float(r[c]) for c in "rgb"] for r in materials])
    assert np.array_equal(values, palette.rgb)  # shortest round-trip repr: bit-exact
    gold = next(r for r in materials if r["name"] == "gold")
    assert gold["kind"] == "metal" and float(gold["f82_tint_b"]) > 0
    red = next(r for r in materials if r["name"] == "brand red")
    assert red["naive_r"] == red["delta_e2000_naive"] == ""
    assert red["method"] == "passthrough"
    lights = [r for r in rows if r["kind"] == "light"]
    assert [r["method"] for r in lights] == ["dominant", "secondary"]
    assert [float(lights[0][c]) for c in "rgb"] == [1.0, 1.0, 1.0]


def _validate(instance, schema, where="$"):
    """The subset of JSON Schema the palette schema uses: type, const, enum, required, items,
    oneOf, additionalProperties."""
    kinds = {
        "object": dict,
        "array": list,
        "string": str,
        "integer": int,
        "number": (int, float),
        "null": type(None),
    }
    if "const" in schema:
        assert instance == schema["const"], where
    if "enum" in schema:
        assert instance in schema["enum"], where
    if "type" in schema:
        types = schema["type"] if isinstance(schema["type"], list) else [schema["type"]]
        assert any(
            isinstance(instance, kinds[t]) and not (t != "null" and instance is True) for t in types
        ), f"{where}: {instance!r} is not {types}"
    if "oneOf" in schema:
        passed = 0
        for option in schema["oneOf"]:
            try:
                _validate(instance, option, where)
            except AssertionError:
                continue
            passed += 1
        assert passed == 1, f"{where}: {instance!r} matches {passed} of oneOf"
    if isinstance(instance, dict):
        for key in schema.get("required", []):
            assert key in instance, f"{where}: missing {key}"
        for key, sub in schema.get("properties", {}).items():
            if key in instance:
                _validate(instance[key], sub, f"{where}.{key}")
        extra = schema.get("additionalProperties")
        if isinstance(extra, dict):
            for key, value in instance.items():
                if key not in schema.get("properties", {}):
                    _validate(value, extra, f"{where}.{key}")
    if isinstance(instance, list) and "items" in schema:
        assert len(instance) >= schema.get("minItems", 0), where
        assert len(instance) <= schema.get("maxItems", 10**9), where
        for i, item in enumerate(instance):
            _validate(item, schema["items"], f"{where}[{i}]")


def test_json_follows_its_schema_and_round_trips_exactly(written):
    palette = written["srgb"]
    document = json.loads(written[("srgb", "json")].read_text(encoding="utf-8"))
    _validate(document, PALETTE_JSON_SCHEMA)
    with pytest.raises(AssertionError):  # the validator can fail
        _validate({**document, "schema_version": 2}, PALETTE_JSON_SCHEMA)
    # With --secondary, each swatch's light-group values (metals with their conductor fit).
    from sharprgb.palette.compute import compute_palette
    from sharprgb.palette.materials import gather_materials
    from sharprgb.palette.tabular import palette_document

    grouped = json.loads(json.dumps(palette_document(compute_palette(
        gather_materials(["colorchecker", "gold"]), "FL2", "acescg", secondary=["A"]))))
    _validate(grouped, PALETTE_JSON_SCHEMA)
    gold = grouped["materials"][-1]
    assert gold["name"] == "gold" and gold["groups"]["A"]["conductor"] is not None
    gold["groups"]["A"]["conductor"] = {"ior": [1, 1, 1]}  # no extinction: not a conductor
    with pytest.raises(AssertionError, match="matches 0 of oneOf"):
        _validate(grouped, PALETTE_JSON_SCHEMA)
    values = np.array([m["rgb"] for m in document["materials"]])
    assert np.array_equal(values, palette.rgb)
    provenance = document["provenance"]
    assert provenance["illuminant"]["name"] == "FL2" and provenance["illuminant"]["line_spectrum"]
    assert provenance["space"]["ocio_name"] == "Linear Rec.709 (sRGB)"
    assert provenance["observer"] == "CIE 1931 2 Degree Standard Observer"
    assert provenance["display_white"]["name"] == "D65" and provenance["cat"] == "sharp"
    assert "integrated on 360-830 nm @1 nm" in provenance["grid"][0]
    assert provenance["generator"]["version"]
    assert {i["kind"] for i in provenance["inputs"]} == {"dataset", "metal", "rgb file"}
    assert "passthrough" in provenance["rgb_methods"]
    assert document["statistics"]["max"] == pytest.approx(np.nanmax(palette.delta_e))


# --- MaterialX and USD -----------------------------------------------------------------------


def _stdlib():
    library = mx.createDocument()
    mx.loadLibraries(mx.getDefaultDataLibraryFolders(), mx.getDefaultDataSearchPath(), library)
    return library


def test_materialx_loads_validates_and_round_trips(written):
    doc = mx.createDocument()
    mx.readFromXmlFile(doc, str(written[("sharp", "mtlx")]))
    doc.setDataLibrary(_stdlib())
    assert doc.validate() == (True, "")
    # Sharp RGB has no MaterialX name: the document holds the same palette in ACEScg.
    assert doc.getColorSpace() == "acescg"
    assert doc.getAttribute("sharprgb_rendering_space") == "Linear Sharp RGB"
    acescg = get_space("acescg")
    sharp = written["sharp"]
    expected = acescg.from_XYZ(get_space("sharp").to_XYZ(sharp.rgb))
    materials = doc.getMaterialNodes()
    assert len(materials) == len(sharp.names)
    for i, material in enumerate(materials):
        shader = mx.getShaderNodes(material)[0]
        assert shader.getCategory() == "open_pbr_surface"
        base = shader.getInput("base_color")
        assert base.getActiveColorSpace() == "acescg"
        assert_allclose(np.array(base.getValue().asTuple()), expected[i], rtol=2e-7, atol=1e-8)
        metal = shader.getInput("base_metalness")
        assert (metal is not None and metal.getValue() == 1.0) == (
            sharp.materials.materials[i].kind == "metal"
        )
    # The validator is not vacuous: a misspelt input fails it.
    doc.getNodes()[0].addInput("base_colour", "color3").setValueString("1, 1, 1")
    assert doc.validate()[0] is False


def test_materialx_standard_surface_in_a_named_space(tmp_path, written):
    palette = written["srgb"]
    path = write_palette(
        palette, "mtlx", tmp_path / "p.mtlx", WriteOptions(shader="standard_surface")
    )
    doc = mx.createDocument()
    mx.readFromXmlFile(doc, str(path))
    doc.setDataLibrary(_stdlib())
    assert doc.validate() == (True, "")
    assert doc.getColorSpace() == "lin_rec709"
    gold = next(m for m in doc.getMaterialNodes() if m.getName() == "M_gold")
    shader = mx.getShaderNodes(gold)[0]
    i = palette.names.index("gold")
    assert shader.getInput("metalness").getValue() == 1.0
    assert shader.getInput("base").getValue() == 1.0
    assert_allclose(shader.getInput("base_color").getValue().asTuple(), palette.rgb[i], rtol=2e-7)
    assert_allclose(
        shader.getInput("specular_color").getValue().asTuple(), palette.edge_color[i], rtol=2e-7
    )


def test_usd_stage_opens_and_round_trips(written):
    for space in ("sharp", "srgb"):
        palette = written[space]
        stage = Usd.Stage.Open(str(written[(space, "usda")]))
        assert stage.GetDefaultPrim().GetPath() == "/Palette"
        cache = Usd.ColorSpaceCache()
        looks = stage.GetPrimAtPath("/Palette/Looks").GetChildren()
        assert len(looks) == len(palette.names)
        for i, prim in enumerate(looks):
            assert prim.GetDisplayName() == palette.names[i]
            source = UsdShade.Material(prim).ComputeSurfaceSource()[0]
            assert source.GetIdAttr().Get() == "UsdPreviewSurface"
            attribute = source.GetInput("diffuseColor").GetAttr()
            assert_allclose(np.array(attribute.Get()), palette.rgb[i], rtol=2e-7, atol=1e-8)
        color_space = Usd.ColorSpaceAPI.ComputeColorSpace(attribute, cache)
        red, green, blue, white = color_space.GetPrimariesAndWhitePoint()
        if space == "srgb":
            assert Usd.ColorSpaceAPI.ComputeColorSpaceName(attribute, cache) == "lin_rec709_scene"
            reference = colour.RGB_COLOURSPACES["sRGB"]
        else:
            assert Usd.ColorSpaceAPI.ComputeColorSpaceName(attribute, cache) == "Linear Sharp RGB"
            reference = colour.RGB_COLOURSPACES["Sharp RGB"]  # same primaries, E white
            assert_allclose(white, [0.3127, 0.3290], atol=1e-6)
        # colour-science tabulates the Sharp primaries to 4 decimals.
        assert_allclose([red, green, blue], reference.primaries, atol=5e-5)
        lights = stage.GetPrimAtPath("/Palette/Lights").GetChildren()
        assert [p.GetName() for p in lights] == ["FL2", "A"]


# --- display-referred swatches ---------------------------------------------------------------


def read_ase(data: bytes) -> tuple[list[str], list[tuple[str, str, tuple, int]]]:
    """Parse ASE 1.0 per its published layout: groups and (name, model, values, type)."""
    assert data[:4] == b"ASEF"
    major, minor, count = struct.unpack(">HHI", data[4:12])
    assert (major, minor) == (1, 0)
    position, groups, swatches = 12, [], []
    for _ in range(count):
        kind, length = struct.unpack(">HI", data[position : position + 6])
        body = data[position + 6 : position + 6 + length]
        position += 6 + length
        if kind == 0xC002:
            assert length == 0
            continue
        units = struct.unpack(">H", body[:2])[0]
        name = body[2 : 2 + 2 * units].decode("utf-16-be")
        assert name.endswith("\0")
        if kind == 0xC001:
            groups.append(name[:-1])
            continue
        assert kind == 0x0001
        rest = body[2 + 2 * units :]
        model = rest[:4].decode("ascii")
        components = {"RGB ": 3, "CMYK": 4, "LAB ": 3, "Gray": 1}[model]
        values = struct.unpack(f">{components}f", rest[4 : 4 + 4 * components])
        (color_type,) = struct.unpack(">H", rest[4 + 4 * components :])
        swatches.append((name[:-1], model, values, color_type))
    assert position == len(data)
    return groups, swatches


def test_ase_parser_reads_a_real_file():
    groups, swatches = read_ase((DATA / "swatch_sampler.ase").read_bytes())
    assert groups == ["Whitefolder"] and len(swatches) == 5
    assert swatches[0] == ("White", "RGB ", (1.0, 1.0, 1.0), 2)
    assert swatches[3][1] == "Gray" and len(swatches[3][2]) == 1


def test_ase_round_trips_within_float32(written):
    palette = written["sharp"]
    groups, swatches = read_ase(written[("sharp", "ase")].read_bytes())
    assert groups == ["FL2 - Linear Sharp RGB"] and len(swatches) == len(palette.names)
    expected = _display_expected(palette)
    inside = _in_gamut(expected)
    assert 0 < inside.sum() < len(inside)  # cyan and gold leave sRGB under FL2
    for i, (name, model, values, color_type) in enumerate(swatches):
        assert model == "RGB " and color_type == 2
        if inside[i]:
            assert name == palette.names[i]
            assert_allclose(values, expected[i], atol=2e-5)
        else:
            assert name == palette.names[i] + " (out of gamut)"
            assert_allclose(values, np.clip(expected[i], 0, 1), atol=2e-5)


GPL_COLOR = re.compile(r"^\s*(\d{1,3})\s+(\d{1,3})\s+(\d{1,3})(?:\s+(.*))?$")


def read_gpl(text: str) -> tuple[dict, list[tuple[tuple[int, int, int], str]]]:
    """GIMP palette grammar: magic line, optional Name/Columns headers, # comments, colors."""
    lines = text.splitlines()
    assert lines[0] == "GIMP Palette"
    header, colors = {}, []
    for line in lines[1:]:
        if not colors and re.match(r"^(Name|Columns):", line):
            key, value = line.split(":", 1)
            header[key] = value.strip()
        elif line.startswith("#") or not line.strip():
            continue
        else:
            match = GPL_COLOR.match(line)
            assert match, line
            rgb = tuple(int(v) for v in match.groups()[:3])
            assert all(0 <= v <= 255 for v in rgb)
            colors.append((rgb, (match.group(4) or "").strip()))
    return header, colors


def test_gpl_parser_reads_a_real_file():
    header, colors = read_gpl((DATA / "mypaint_MyPaint_Default.gpl").read_text())
    assert header["Columns"] == "7" and len(colors) == 77


def test_gpl_round_trips_within_8_bits(written):
    palette = written["srgb"]
    header, colors = read_gpl(written[("srgb", "gpl")].read_text(encoding="utf-8"))
    assert header["Name"] == "FL2 - Linear Rec.709 (sRGB)" and header["Columns"] == "6"
    expected = _display_expected(palette)
    stored = np.array([rgb for rgb, _ in colors])
    assert np.max(np.abs(stored - np.clip(expected, 0, 1) * 255)) <= 0.5 + 1e-3
    for (_, name), inside, original in zip(colors, _in_gamut(expected), palette.names, strict=True):
        assert name == (original if inside else original + " (out of gamut)")


def test_kpl_has_krita_zip_layout(written):
    palette = written["sharp"]
    data = written[("sharp", "kpl")].read_bytes()
    # First zip entry: "mimetype", stored uncompressed, so its bytes sit right after the header.
    assert data[:4] == b"PK\x03\x04" and data[30:38] == b"mimetype"
    assert data[38 : 38 + 16] == b"krita/x-colorset"
    with zipfile.ZipFile(written[("sharp", "kpl")]) as archive:
        assert archive.namelist()[0] == "mimetype"
        assert archive.getinfo("mimetype").compress_type == zipfile.ZIP_STORED
        root = ET.fromstring(archive.read("colorset.xml"))
        assert ET.fromstring(archive.read("profiles.xml")).tag == "Profiles"
    assert root.tag == "ColorSet" and root.get("columns") == "6"
    entries = root.findall("ColorSetEntry")
    assert len(entries) == len(palette.names)
    expected = _display_expected(palette)
    for i, entry in enumerate(entries):
        rgb = entry.find("RGB")
        assert rgb.get("space") == "sRGB-elle-V2-srgbtrc.icc"
        values = [float(rgb.get(c)) for c in "rgb"]
        assert_allclose(values, np.clip(expected[i], 0, 1), atol=2e-5)
        position = entry.find("Position")
        assert (int(position.get("row")), int(position.get("column"))) == divmod(i, 6)
        assert entry.get("name").startswith(palette.names[i])


def test_css_custom_properties_round_trip_within_8_bits(written):
    palette = written["srgb"]
    text = written[("srgb", "css")].read_text(encoding="utf-8")
    assert text.lstrip().startswith("/*") and ":root {" in text
    found = re.findall(r"^\s*(--[a-z0-9-]+):\s*#([0-9a-f]{6});", text, re.MULTILINE)
    assert len(found) == len(palette.names) == len({name for name, _ in found})
    stored = np.array([[int(h[i : i + 2], 16) for i in (0, 2, 4)] for _, h in found])
    expected = np.clip(_display_expected(palette), 0, 1) * 255
    assert np.max(np.abs(stored - expected)) <= 0.5 + 1e-3
    assert text.count("(out of gamut): clipped from color(srgb") == int(
        (~_in_gamut(_display_expected(palette))).sum()
    )


# --- charts -----------------------------------------------------------------------------------


def _read_image(path):
    image = oiio.ImageInput.open(str(path))
    assert image, oiio.geterror()
    spec = image.spec()
    pixels = image.read_image()
    image.close()
    return spec, pixels


def _centres(pixels, layout, offset=0.5):
    out = []
    for x0, y0, x1, y1 in layout.boxes:
        x = int(x0 + (x1 - x0) * offset)
        out.append(pixels[(y0 + y1) // 2, x])
    return np.array(out)


def test_exr_chart_holds_rendering_space_values_and_chromaticities(written):
    for space, reference in (("sharp", "Sharp RGB"), ("srgb", "sRGB")):
        palette = written[space]
        spec, pixels = _read_image(written[(space, "exr")])
        assert spec.format == oiio.FLOAT and spec.nchannels == 3
        chroma = np.array(spec.getattribute("chromaticities")).reshape(4, 2)
        # colour-science tabulates the Sharp primaries to 4 decimals.
        assert_allclose(chroma[:3], colour.RGB_COLOURSPACES[reference].primaries, atol=5e-5)
        assert_allclose(chroma[3], [0.3127, 0.3290], atol=1e-6)
        values = _centres(pixels, chart_layout(len(palette.names)))
        assert np.array_equal(values, palette.rgb.astype(np.float32))


def test_png_chart_shows_the_display_encoded_colors(written):
    palette = written["sharp"]
    spec, pixels = _read_image(written[("sharp", "png")])
    assert spec.format == oiio.UINT8
    layout = chart_layout(len(palette.names))
    assert (spec.width, spec.height) == (layout.width, layout.height)
    values = _centres(pixels, layout) * 255
    expected = np.clip(_display_expected(palette), 0, 1) * 255
    assert np.max(np.abs(values - expected)) <= 0.5 + 1e-3
    # Labels are drawn: the strip under each patch is not plain background.
    x0, _, x1, y1 = layout.boxes[0]
    label = pixels[y1 + 2 : y1 + 20, x0:x1]
    assert label.max() - label.min() > 0.5


def _lab(XYZ):
    return colour.XYZ_to_Lab(XYZ, D65_XY)


def _lab_from_png(values):
    linear = colour.cctf_decoding(values, "sRGB")
    return _lab(
        colour.RGB_to_XYZ(linear, _srgb(), illuminant=D65_XY, chromatic_adaptation_transform=None)
    )


def test_fl2_comparison_chart_matches_the_metamerism_report(written):
    palette = written["sharp"]
    _, pixels = _read_image(written[("sharp", "compare")])
    layout = chart_layout(len(palette.names))
    naive = _centres(pixels, layout, 0.25)
    prefiltered = _centres(pixels, layout, 0.75)
    expected_naive = _display_expected(palette, "naive")
    expected_prefiltered = _display_expected(palette, "prefiltered")
    shown = _in_gamut(expected_naive) & _in_gamut(expected_prefiltered)
    shown &= np.isfinite(palette.delta_e)
    assert shown.sum() >= 20
    # The numbers behind the picture: each half is its color to 8-bit rounding ...
    for got, want in ((naive, expected_naive), (prefiltered, expected_prefiltered)):
        assert np.max(np.abs(got[shown] - want[shown]) * 255) <= 0.5 + 1e-3
    # ... and those colors differ by the report's ΔE2000 (colour-science's CIEDE2000).
    exact = colour.delta_E(
        _lab(palette.rendered_XYZ("naive")),
        _lab(palette.rendered_XYZ("prefiltered")),
        method="CIE 2000",
    )
    assert_allclose(exact[shown], palette.delta_e[shown], atol=1e-6)
    # What a person sees: rounding both halves to 8 bits moves ΔE2000 by up to ~1 on greys.
    seen = colour.delta_E(_lab_from_png(naive), _lab_from_png(prefiltered), method="CIE 2000")
    assert_allclose(seen[shown], palette.delta_e[shown], atol=1.0)
    large = shown & (palette.delta_e > 5)
    small = shown & (palette.delta_e < 0.5)
    assert large.sum() >= 3 and small.sum() >= 5  # FL2 moves orange, cyan...; not the greys
    assert np.all(seen[large] > 4) and np.all(seen[small] < 1.5)
    report = palette.statistics()
    assert report["worst"][0]["name"] in [
        n for n, big in zip(palette.names, large, strict=True) if big
    ]


@pytest.mark.parametrize("space", ["sharp-e", "xyz"])
def test_chart_background_and_greys_are_neutral_in_every_space(tmp_path, space):
    palette = compute_palette(gather_materials(["colorchecker"]), "LED-B3", space)
    options = WriteOptions(encoder=DisplayEncoder(load_ocio_config()))
    _, pixels = _read_image(write_palette(palette, "png", tmp_path / "c.png", options))
    corner = pixels[2, 2] * 255
    assert np.ptp(corner) <= 1 and 5 < corner[0] < 120
    greys = _centres(pixels, chart_layout(24))[18:] * 255
    # ColorChecker greys are not perfectly flat spectra: within 3 codes of neutral.
    assert np.all(np.ptp(greys, axis=1) <= 3)


def test_doc_figures_are_the_tools_own_current_output(tmp_path):
    from sharprgb.palette.figures import DOC_FIGURES, INCONSTANCY_FIGURE, write_doc_figures

    committed = Path(__file__).resolve().parents[1] / "docs" / "images" / "palettes"
    written = write_doc_figures(tmp_path)
    for path in written:
        _, fresh = _read_image(path)
        _, shown = _read_image(committed / path.name)
        # Regenerate with `python -m sharprgb.palette.figures` when this fails.
        assert np.array_equal(fresh, shown), path.name
    assert len(DOC_FIGURES) == 3
    assert [p.name for p in written][-1] == INCONSTANCY_FIGURE
