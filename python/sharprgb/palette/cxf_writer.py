"""CxF3 palettes (ISO 17972-1): each swatch's spectrum and its prefiltered rendering-space RGB.

One file per palette (illuminant × space), readable by any CxF3 reader:

* one ``Object`` per material (``Name`` kept, ``Id`` the input file's where it had one and it
  is unique, else the position), holding in ``ColorValues``:

  - ``ReflectanceSpectrum`` — the reflectance that was prefiltered (metals: the normal-incidence
    Fresnel reflectance), on the ``ColorSpecification`` of its wavelength grid
    (``Reflectance_<start>_<step>nm``, ``WavelengthRange StartWL Increment``); grids CxF cannot
    state (not uniform, not whole nanometres, or starting below 360 nm) are given from the
    first whole nanometre ≥ 360 nm at 1 nm, resampled as the integration does;
  - ``CustomColorSpace Name="<rendering space>"`` with ``Value Label="R" / "G" / "B"`` — the
    prefiltered scene-linear color, unclipped, on the ``ColorSpecification``
    ``sharprgb_<illuminant>_<space>``, whose ``TristimulusSpec`` names the illuminant (CxF's
    enumeration where it has the lamp, else ``Custom``) and observer;

  and in ``TagCollection`` the ``sharprgb:kind``, ``sharprgb:method``, ``sharprgb:input``,
  ``sharprgb:gamut`` and ``sharprgb:delta_e2000_naive`` of the swatch;
* ``FileInformation`` tags ``sharprgb:illuminant``, ``sharprgb:space``,
  ``sharprgb:display_white``, ``sharprgb:cat``, ``sharprgb:observer``, ``sharprgb:method``.

No ``CreationDate`` is written (so two runs give the same bytes) unless ``SOURCE_DATE_EPOCH``
is set.  Pass-through RGB materials have no spectrum: only their ``CustomColorSpace``.
"""

from __future__ import annotations

import datetime
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from sharprgb import __version__
from sharprgb.colorimetry import resampling_matrix
from sharprgb.io_utils import atomic_write
from sharprgb.palette.compute import Palette
from sharprgb.readers.cxf import CXF3_NAMESPACE

__all__ = ["write_cxf", "cxf_grid"]

#: CxF3's ``Illuminant`` enumeration, by sharprgb illuminant name.
_CXF_ILLUMINANTS = {
    "A": "A", "B": "B", "C": "C", "D50": "D50", "D55": "D55", "D60": "D60", "D65": "D65",
    "D75": "D75", "E": "E", "FL2": "F2", "FL3": "F3", "FL7": "F7", "FL9": "F9", "FL10": "F10",
    "FL11": "F11", "FL12": "F12",
}
_OBSERVERS = {"CIE 1931 2 Degree Standard Observer": "2_Degree",
              "CIE 1964 10 Degree Standard Observer": "10_Degree"}


def _q(name: str) -> str:
    return f"{{{CXF3_NAMESPACE}}}{name}"


def _sub(parent: ET.Element, name: str, text: str | None = None, **attributes) -> ET.Element:
    element = ET.SubElement(parent, _q(name), {k: str(v) for k, v in attributes.items()})
    if text is not None:
        element.text = text
    return element


def cxf_grid(wavelengths: np.ndarray, values: np.ndarray) -> tuple[int, int, np.ndarray]:
    """``(StartWL, Increment, values)`` of a spectrum on a grid CxF3 can state.

    Examples
    --------
    >>> cxf_grid(np.arange(380.0, 781.0, 5.0), np.ones(81))[:2]
    (380, 5)
    >>> start, step, v = cxf_grid(np.arange(350.0, 801.0, 10.0), np.linspace(0, 1, 46))
    >>> start, step, v.size
    (360, 10, 45)
    """
    wavelengths = np.asarray(wavelengths, dtype=np.float64)
    values = np.asarray(values, dtype=np.float64)
    keep = wavelengths >= 360.0
    wl, vals = wavelengths[keep], values[keep]
    steps = np.diff(wl)
    whole = np.allclose(wl, np.round(wl), atol=1e-9) and np.allclose(steps, steps[0], atol=1e-9)
    if whole and 360 <= wl[0] <= 400 and steps[0] >= 1:
        return int(round(wl[0])), int(round(steps[0])), vals
    start = int(np.ceil(max(wavelengths[0], 360.0)))
    grid = np.arange(start, np.floor(wavelengths[-1]) + 0.5, 1.0)
    return start, 1, resampling_matrix(wavelengths, grid) @ values


def _number(value: float) -> str:
    return repr(float(value))


def _specification(collection: ET.Element, spec_id: str, kind: str, palette: Palette,
                   grid: tuple[int, int] | None = None) -> None:
    spec = _sub(collection, "ColorSpecification", Id=spec_id)
    if kind == "colorimetric":
        tristimulus = _sub(spec, "TristimulusSpec")
        _sub(tristimulus, "Illuminant", _CXF_ILLUMINANTS.get(palette.illuminant.name, "Custom"))
        _sub(tristimulus, "Observer", _OBSERVERS.get(palette.observer, "2_Degree"))
        _sub(tristimulus, "Method", "E308_1nm")
    measurement = _sub(spec, "MeasurementSpec")
    _sub(measurement, "MeasurementType",
         "Spectrum_Reflectance" if kind == "spectrum" else "Colorimetric_Reflectance")
    _sub(_sub(measurement, "GeometryChoice"), "UnknownGeometry")
    if grid is not None:
        _sub(measurement, "WavelengthRange", StartWL=grid[0], Increment=grid[1])


def _object_ids(palette: Palette) -> list[str]:
    wanted = [m.source_id for m in palette.materials.materials]
    counts = {i: wanted.count(i) for i in wanted if i}
    out, used = [], set()
    for index, source_id in enumerate(wanted, start=1):
        candidate = source_id if source_id and counts[source_id] == 1 else str(index)
        while candidate in used:
            candidate = f"sharprgb-{index}"
        used.add(candidate)
        out.append(candidate)
    return out


def cxf_document(palette: Palette) -> ET.ElementTree:
    """The CxF3 document of ``palette`` (see the module docstring for what goes where)."""
    ET.register_namespace("cc", CXF3_NAMESPACE)
    root = ET.Element(_q("CxF"))
    info = _sub(root, "FileInformation")
    _sub(info, "Creator", f"sharprgb {__version__}")
    stamp = os.environ.get("SOURCE_DATE_EPOCH")
    if stamp and stamp.isdigit():
        when = datetime.datetime.fromtimestamp(int(stamp), datetime.UTC)
        _sub(info, "CreationDate", when.strftime("%Y-%m-%dT%H:%M:%SZ"))
    _sub(info, "Description", f"{len(palette.names)} materials prefiltered for "
         f"{palette.illuminant.name} in {palette.space.ocio_name}, balanced to "
         f"{palette.display_white} ({palette.cat} von Kries)")
    for name, value in (("illuminant", palette.illuminant.name),
                        ("space", palette.space.ocio_name),
                        ("display_white", palette.display_white), ("cat", palette.cat),
                        ("observer", palette.observer),
                        ("method", "spectral prefiltering (Ward & Eydelberg-Vileshin 2002)")):
        _sub(info, "Tag", Name=f"sharprgb:{name}", Value=value)
    resources = _sub(root, "Resources")
    objects = _sub(resources, "ObjectCollection")
    rgb_spec = f"sharprgb_{palette.illuminant.name}_{palette.space.key}"
    grids: dict[tuple[int, int], str] = {}
    for i, (material, object_id) in enumerate(
        zip(palette.materials.materials, _object_ids(palette), strict=True)
    ):
        element = _sub(objects, "Object", ObjectType="Standard", Name=material.name, Id=object_id)
        if stamp and stamp.isdigit():
            _sub(element, "CreationDate", when.strftime("%Y-%m-%dT%H:%M:%SZ"))
        values = _sub(element, "ColorValues")
        if material.spectral:
            start, step, samples = cxf_grid(material.wavelengths, material.reflectance)
            spec_id = grids.setdefault((start, step), f"Reflectance_{start}_{step}nm")
            _sub(values, "ReflectanceSpectrum", " ".join(_number(v) for v in samples),
                 ColorSpecification=spec_id, StartWL=start)
        custom = _sub(values, "CustomColorSpace", Name=palette.space.ocio_name,
                      ColorSpecification=rgb_spec)
        for label, value in zip("RGB", palette.rgb[i], strict=True):
            _sub(custom, "Value", _number(value), Label=label)
        tags = _sub(element, "TagCollection")
        for name, value in (("kind", material.kind), ("method", material.method),
                            ("input", material.input), ("gamut", str(palette.gamut[i])),
                            ("delta_e2000_naive", "" if not np.isfinite(palette.delta_e[i])
                             else _number(palette.delta_e[i]))):
            _sub(tags, "Tag", Name=f"sharprgb:{name}", Value=value)
    collection = _sub(resources, "ColorSpecificationCollection")
    for (start, step), spec_id in grids.items():
        _specification(collection, spec_id, "spectrum", palette, (start, step))
    _specification(collection, rgb_spec, "colorimetric", palette)
    tree = ET.ElementTree(root)
    ET.indent(tree, "  ")
    return tree


def write_cxf(palette: Palette, path: str | Path) -> Path:
    """Write ``palette`` as a CxF3 file (atomically); return the path.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from sharprgb.palette.materials import gather_materials
    >>> from sharprgb.palette.compute import compute_palette
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "p.cxf"
    >>> _ = write_cxf(compute_palette(gather_materials(["colorchecker"]), "FL2"), target)
    >>> "<cc:CustomColorSpace" in target.read_text()
    True
    """
    tree = cxf_document(palette)
    with atomic_write(path, "wb") as handle:
        tree.write(handle, encoding="UTF-8", xml_declaration=True)
        handle.write(b"\n")
    return Path(path)
