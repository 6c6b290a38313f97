"""CxF3 in and out: files from colour-cxf's writer, by hand (ISO 17972-1), a real X-Rite export."""

from __future__ import annotations

import importlib.resources

import colour
import colour_cxf
import colour_cxf.cxf3 as cxf3
import numpy as np
import pytest

from sharprgb.cli import main
from sharprgb.datasets import load_materials
from sharprgb.errors import InputError
from sharprgb.palette.compute import compute_palette
from sharprgb.palette.cxf_writer import cxf_grid, write_cxf
from sharprgb.palette.materials import gather_materials
from sharprgb.readers.cxf import read_cxf, select_condition

D50 = colour.CCS_ILLUMINANTS["CIE 1931 2 Degree Standard Observer"]["D50"]
CHECKER = colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"]
NAMES = ["dark skin", "light skin", "blue sky"]
WL = np.arange(380, 781, 10)
LAB_ONLY = np.array([52.0, 38.0, 21.0])
SRGB_ONLY = (200, 40, 60)


def checker(name: str) -> np.ndarray:
    return np.array([CHECKER[name][w] for w in WL])


def _spec(spec_id: str, illumination: str | None, lab: bool = False) -> cxf3.ColorSpecification:
    device = None
    if illumination:
        device = cxf3.Device(
            device_illumination=cxf3.DeviceIllumination(cxf3.EdeviceIlluminationType(illumination))
        )
    return cxf3.ColorSpecification(
        tristimulus_spec=cxf3.TristimulusSpec(
            illuminant_or_custom_illuminant=cxf3.Illuminant(cxf3.EilluminantType.D50),
            observer=cxf3.Observer(cxf3.EobserverType.VALUE_2_DEGREE),
            method=cxf3.Method(cxf3.EastmTableType.E308_TABLE5),
        ) if lab else None,
        measurement_spec=cxf3.MeasurementSpec(
            measurement_type=cxf3.MeasurementType(cxf3.EspectrumType.SPECTRUM_REFLECTANCE),
            geometry_choice=cxf3.GeometryChoice(),
            wavelength_range=None if lab else cxf3.WavelengthRange(start_wl=380, increment=10),
            device=device,
        ),
        id=spec_id,
    )


def colour_cxf_book(path) -> None:
    """Three spectral swatches measured M0 and M1 (M1 5 % darker), one Lab-only, one sRGB-only."""
    objects = []
    for i, name in enumerate(NAMES, start=1):
        values = [
            cxf3.ReflectanceSpectrum(value=list(checker(name)), start_wl=380,
                                     color_specification="CS_M0"),
            cxf3.ReflectanceSpectrum(value=list(checker(name) * 0.95), start_wl=380,
                                     color_specification="CS_M1"),
        ]
        objects.append(cxf3.Object(object_type="Standard", name=name, id=f"P{i}",
                                   color_values=cxf3.ColorValues(choice=values)))
    objects.append(cxf3.Object(object_type="Standard", name="brand red", id="L1",
                               color_values=cxf3.ColorValues(choice=[cxf3.ColorCielab(
                                   l=LAB_ONLY[0], a=LAB_ONLY[1], b=LAB_ONLY[2],
                                   color_specification="CS_Lab")])))
    objects.append(cxf3.Object(object_type="Standard", name="web red", id="S1",
                               color_values=cxf3.ColorValues(choice=[cxf3.ColorSrgb(
                                   r=SRGB_ONLY[0], g=SRGB_ONLY[1], b=SRGB_ONLY[2],
                                   color_specification="CS_Lab")])))
    document = cxf3.CxF(
        file_information=cxf3.FileInformation(creator="test", description="paint book"),
        resources=cxf3.Resources(
            object_collection=cxf3.ObjectCollection(object_value=objects),
            color_specification_collection=cxf3.ColorSpecificationCollection(
                color_specification=[_spec("CS_M0", "M0_Incandescent"),
                                     _spec("CS_M1", "M1_Daylight"),
                                     _spec("CS_Lab", None, lab=True)]
            ),
        ),
    )
    path.write_bytes(colour_cxf.write_cxf(document))


#: ISO 17972-1's structure by hand: default namespace, the range's StartWL only, two object
#: collections, a vendor namespace in CustomResources.
HAND = """<?xml version="1.0" encoding="UTF-8"?>
<CxF xmlns="http://colorexchangeformat.com/CxF3-core" xmlns:v="urn:vendor">
  <FileInformation><Creator>hand</Creator><Description>tiles</Description></FileInformation>
  <Resources>
    <ObjectCollection>
      <Object ObjectType="Standard" Name="white tile" Id="W" GUID="g-1">
        <ColorValues>
          <ReflectanceSpectrum ColorSpecification="CS20">{white}</ReflectanceSpectrum>
        </ColorValues>
      </Object>
    </ObjectCollection>
    <ObjectCollection>
      <Object ObjectType="Standard" Name="grey tile" Id="G">
        <ColorValues>
          <ReflectanceSpectrum ColorSpecification="CS20">{grey}</ReflectanceSpectrum>
        </ColorValues>
      </Object>
    </ObjectCollection>
    <ColorSpecificationCollection>
      <ColorSpecification Id="CS20">
        <MeasurementSpec>
          <MeasurementType>Spectrum_Reflectance</MeasurementType>
          <GeometryChoice><SingleAngle><SingleAngleConfiguration>Annular</SingleAngleConfiguration>
            <IlluminationAngle>45</IlluminationAngle><MeasurementAngle>0</MeasurementAngle>
          </SingleAngle></GeometryChoice>
          <WavelengthRange StartWL="400" Increment="20"/>
        </MeasurementSpec>
      </ColorSpecification>
    </ColorSpecificationCollection>
  </Resources>
  <CustomResources><v:Note>ignored</v:Note></CustomResources>
</CxF>
"""


def hand_book(path, white: str | None = None, grey: str | None = None) -> None:
    path.write_text(HAND.format(white=white or " ".join(["0.9"] * 16),
                                grey=grey or " ".join(["0.4"] * 16)))


def test_colour_cxf_book_reads_each_condition_exactly(tmp_path):
    path = tmp_path / "book.cxf"
    colour_cxf_book(path)
    for condition, scale in (("M0", 1.0), ("m1", 0.95), ("CS_M1", 0.95)):
        spectra = load_materials(path, condition)
        assert spectra.names == tuple(NAMES)
        np.testing.assert_array_equal(spectra.wavelengths, WL)
        np.testing.assert_allclose(spectra.values[1], checker("light skin") * scale, atol=1e-12)
        assert "left out" in spectra.notes[-1]


def test_several_conditions_need_one_and_unknown_one_is_named(tmp_path):
    path = tmp_path / "book.cxf"
    colour_cxf_book(path)
    with pytest.raises(InputError, match=r"2 measurement conditions \(M0, M1\).*--condition"):
        load_materials(path)
    with pytest.raises(InputError, match=r'book.cxf: field "ColorSpecification": no measurement '
                       r'condition "M3" \(the file has M0, M1, unspecified'):
        load_materials(path, "M3")


def test_colorimetric_only_objects_become_rgb_materials(tmp_path):
    path = tmp_path / "book.cxf"
    colour_cxf_book(path)
    materials = gather_materials([str(path)], condition="M1")
    by_name = {m.name: m for m in materials.materials}
    assert [m.source_id for m in materials.materials] == ["P1", "P2", "P3", "L1", "S1"]
    lab = by_name["brand red"]
    assert (lab.kind, lab.method, lab.rgb_space) == ("rgb", "mallett2019", "srgb")
    # Independent: colour's RGB colourspace model, Bradford from D50 to sRGB's D65.  Its sRGB
    # matrix is IEC 61966-2-1's rounded one, sharprgb's is derived from the primaries: 1e-4.
    expected = colour.XYZ_to_RGB(colour.Lab_to_XYZ(LAB_ONLY, D50), "sRGB", D50, "Bradford")
    np.testing.assert_allclose(lab.rgb, expected, atol=1e-4)
    web = by_name["web red"]
    expected = colour.cctf_decoding(np.array(SRGB_ONLY) / 255, "sRGB")
    np.testing.assert_allclose(web.rgb, expected, atol=1e-12)
    notes = " ".join(materials.inputs[0].notes)
    assert "2 objects had only CIELab / sRGB values (brand red, web red)" in notes
    assert "measurement condition M1" in notes


def test_hand_written_iso_structure(tmp_path):
    path = tmp_path / "tiles.xml"
    hand_book(path)
    spectra = load_materials(path)
    assert spectra.names == ("white tile", "grey tile")
    np.testing.assert_array_equal(spectra.wavelengths, np.arange(400, 701, 20))
    assert spectra.metadata["ids"] == ("W", "G")
    # Known by its content, not its name, in a palette too.
    assert gather_materials([str(path)]).inputs[0].kind == "CxF3 file"
    document = read_cxf(path)
    assert [o.guid for o in document.objects] == ["g-1", None]
    assert [o.collection for o in document.objects] == [0, 1]


def test_real_xrite_export_matches_its_own_lab():
    """colour-cxf ships an X-Rite ColorPort export with spectra and D50 Lab of 144 patches."""
    sample = importlib.resources.files("colour_cxf") / "tests" / "resources" / "sample.cxf"
    selection = select_condition(read_cxf(sample))
    assert len(selection.spectral) == 144
    errors = []
    for obj, wavelengths, values in selection.spectral:
        sd = colour.SpectralDistribution(dict(zip(wavelengths, values, strict=True)))
        XYZ = colour.sd_to_XYZ(sd, illuminant=colour.SDS_ILLUMINANTS["D50"], method="ASTM E308")
        lab = next(v.values for v in obj.values if v.kind == "lab")
        errors.append(colour.delta_E(colour.XYZ_to_Lab(XYZ / 100, D50), lab))
    # The file's Lab were computed by X-Rite from these spectra: they agree to ΔE2000 0.14.
    assert np.median(errors) < 0.1 and np.max(errors) < 0.2
    # It ends at 680 nm, short of what sharprgb needs.
    with pytest.raises(InputError, match="sample.cxf: wavelengths 380-680 nm do not cover"):
        load_materials(sample)


MALFORMED = {
    "truncated.cxf": (lambda: HAND[:900], ["truncated.cxf:", "not well-formed XML"]),
    "no_start.cxf": (
        lambda: HAND.replace('StartWL="400" ', "").format(white="0.9 0.9", grey="0.4 0.4"),
        ["missing StartWL", 'ReflectanceSpectrum of object "white tile"'],
    ),
    "counts.cxf": (
        lambda: HAND.format(white=" ".join(["0.9"] * 16), grey=" ".join(["0.4"] * 15)),
        ["counts.cxf:", '15 values, but object "white tile" has 16',
         'ReflectanceSpectrum of object "grey tile"'],
    ),
    "word.cxf": (
        lambda: HAND.format(white="0.9 high" + " 0.9" * 14, grey=" ".join(["0.4"] * 16)),
        ["word.cxf:", "every spectral value must be a finite number, not 'high'",
         "white tile"],
    ),
    "bomb.cxf": (
        lambda: '<?xml version="1.0"?><!DOCTYPE CxF [<!ENTITY a "aaaaaaaaaa">'
        '<!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">]><CxF>&b;</CxF>',
        ["bomb.cxf", "DTDs and entities are not allowed"],
    ),
    "no_increment.cxf": (
        lambda: HAND.replace(' Increment="20"', ""),
        ["no_increment.cxf:", "missing Increment", "WavelengthRange"],
    ),
}


@pytest.mark.parametrize("name", sorted(MALFORMED))
def test_malformed_file_is_one_line_exit_2(tmp_path, capsys, name):
    make, expected = MALFORMED[name]
    source = tmp_path / name
    source.write_text(make())
    status = main(["palette", "--materials", str(source), "--illuminant", "A",
                   "--format", "all", "--out-dir", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert status == 2
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for fragment in expected:
        assert fragment in err, (fragment, err)
    assert not (tmp_path / "out").exists()


def test_unknown_condition_through_the_command(tmp_path, capsys):
    source = tmp_path / "book.cxf"
    colour_cxf_book(source)
    status = main(["palette", "-m", str(source), "--condition", "M2", "-i", "A"])
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1
    assert 'book.cxf: field "ColorSpecification": no measurement condition "M2"' in err


def test_cxf_output_holds_spectra_and_prefiltered_rgb(tmp_path):
    materials = gather_materials(["colorchecker", "gold"])
    palette = compute_palette(materials, "FL2", "sharp")
    path = write_cxf(palette, tmp_path / "p.cxf")
    # Read by colour-cxf's schema-bound parser: an independent reader.
    document = colour_cxf.read_cxf(path.read_bytes())
    objects = document.resources.object_collection.object_value
    assert [o.name for o in objects] == list(palette.names)
    for i, obj in enumerate(objects):
        spectrum, custom = obj.color_values.choice
        assert custom.name == "Linear Sharp RGB"
        assert [v.label for v in custom.value] == ["R", "G", "B"]
        np.testing.assert_array_equal([v.value for v in custom.value], palette.rgb[i])
        start, step, values = cxf_grid(materials.materials[i].wavelengths,
                                       materials.materials[i].reflectance)
        assert spectrum.start_wl == start
        np.testing.assert_array_equal(spectrum.value, values)
    specs = {s.id: s for s in
             document.resources.color_specification_collection.color_specification}
    assert sorted(specs) == ["Reflectance_360_1nm", "Reflectance_380_5nm", "sharprgb_FL2_sharp"]
    lamp = specs["sharprgb_FL2_sharp"].tristimulus_spec.illuminant_or_custom_illuminant
    assert lamp.value.value == "F2"
    assert specs["Reflectance_380_5nm"].measurement_spec.wavelength_range.increment == 5
    tags = {t.name: t.value for t in document.file_information.tag}
    assert tags["sharprgb:illuminant"] == "FL2"
    # Back in through sharprgb's reader: the same palette, and the same bytes when rewritten.
    again = compute_palette(gather_materials([str(path)]), "FL2", "sharp")
    np.testing.assert_allclose(again.rgb, palette.rgb, atol=1e-12)
    assert write_cxf(palette, tmp_path / "q.cxf").read_bytes() == path.read_bytes()


def test_cxf_grid_states_what_cxf_cannot():
    wl = np.array([350.0, 400.0, 450.0, 500.0, 600.0, 700.0, 800.0])
    start, step, values = cxf_grid(wl, wl / 1000)
    assert (start, step) == (360, 1)
    assert values.size == 800 - 360 + 1
    np.testing.assert_allclose(values[[40, 140]], [0.4, 0.5], atol=1e-12)


def test_palette_from_cxf_with_format_all(tmp_path, capsys):
    source = tmp_path / "swatches.cxf"
    colour_cxf_book(source)
    out = tmp_path / "out"
    status = main(["palette", "--materials", str(source), "--condition", "M0",
                   "--illuminant", "FL2", "--format", "all", "--out-dir", str(out), "-q"])
    assert status == 0, capsys.readouterr().err
    assert (out / "FL2_sharp.cxf").is_file() and (out / "FL2_sharp.mtlx").is_file()
    back = gather_materials([str(out / "FL2_sharp.cxf")])
    assert back.names == (*NAMES, "brand red", "web red")
    assert [m.source_id for m in back.materials] == ["P1", "P2", "P3", "L1", "S1"]
