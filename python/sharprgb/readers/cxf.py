"""Read CxF3 swatch books (ISO 17972-1): reflectance spectra per measurement condition, Lab, sRGB.

CxF3 keeps every color value of an object under ``Resources/ObjectCollection/Object/
ColorValues``; each value names a ``ColorSpecification`` (``Resources/
ColorSpecificationCollection``) that says how it was measured: the ISO 13655 measurement
condition (``MeasurementSpec/Device/DeviceIllumination``, M0-M3), the wavelength range
(``WavelengthRange StartWL Increment``) and, for colorimetric values, the illuminant and
observer (``TristimulusSpec``).  A ``ReflectanceSpectrum`` holds its values as one
whitespace-separated list, fractions of 1, from ``StartWL`` (its own attribute, else the
range's) in steps of ``Increment``.

The file is parsed with defusedxml (no DTDs, no entity expansion, no external references), and
elements are matched by local name, so any namespace prefix (or none) reads.  Every error names
the file, the line and the element (or the object) that is wrong.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from defusedxml import DefusedXmlException
from defusedxml.ElementTree import DefusedXMLParser

from sharprgb.errors import InputError
from sharprgb.memory import require
from sharprgb.spectra import SpectralSet

__all__ = [
    "CXF3_NAMESPACE",
    "CxFCondition",
    "CxFObject",
    "CxFDocument",
    "CxFSelection",
    "cxf_spectral_set",
    "is_cxf",
    "read_cxf",
    "select_condition",
]

#: The CxF3 core namespace (ISO 17972-1).
CXF3_NAMESPACE = "http://colorexchangeformat.com/CxF3-core"

#: The condition of values whose specification names no device illumination.
UNSPECIFIED = "unspecified"
_M_CONDITION = re.compile(r"^(M[0-3])(?:_|$)", re.IGNORECASE)


@dataclass(frozen=True)
class CxFCondition:
    """One ``ColorSpecification``: how a set of color values was measured or computed.

    ``label`` is the ISO 13655 condition (``M0``-``M3``) when the device illumination says so,
    else the device illumination as written (``LED``, ``Flash``...), else ``unspecified``.
    """

    id: str
    line: int | None
    illumination: str | None = None
    start_wl: float | None = None
    increment: float | None = None
    illuminant: str | None = None
    observer: str | None = None

    @property
    def label(self) -> str:
        """``M0``-``M3``, another device illumination, or ``unspecified``."""
        match = _M_CONDITION.match(self.illumination or "")
        return match.group(1).upper() if match else (self.illumination or UNSPECIFIED)


@dataclass(frozen=True)
class _Value:
    """One color value of an object: its kind, numbers, specification and line."""

    kind: str  # "spectrum", "lab" or "srgb"
    values: np.ndarray
    specification: str
    line: int | None
    start_wl: float | None = None
    max_value: float = 255.0


@dataclass(frozen=True)
class CxFObject:
    """An ``Object``: its name, ``Id``, ``GUID``, collection and color values."""

    name: str
    object_id: str | None
    guid: str | None
    collection: int
    line: int | None
    values: tuple[_Value, ...] = ()


@dataclass(frozen=True)
class CxFDocument:
    """A parsed CxF3 file: its objects in file order and its color specifications by ``Id``."""

    path: str
    objects: tuple[CxFObject, ...]
    conditions: dict[str, CxFCondition]
    description: str = ""


@dataclass(frozen=True)
class CxFSelection:
    """What one measurement condition of a document gives.

    Attributes
    ----------
    condition
        The condition chosen (``M1``, or a ``ColorSpecification`` Id).
    spectral
        ``(object, wavelengths, reflectance)`` for every object with a reflectance spectrum.
    colorimetric
        ``(object, kind, values, condition)`` for objects with only ``lab`` (L*, a*, b*) or
        ``srgb`` (encoded, 0-1) values.
    """

    condition: str
    spectral: tuple[tuple[CxFObject, np.ndarray, np.ndarray], ...]
    colorimetric: tuple[tuple[CxFObject, str, np.ndarray, CxFCondition | None], ...]
    notes: tuple[str, ...] = field(default_factory=tuple)


def is_cxf(data: bytes) -> bool:
    """Whether ``data`` looks like a CxF3 document (XML whose text names CxF)."""
    head = data[:4096].lstrip(b"\xef\xbb\xbf \t\r\n")
    return head.startswith(b"<") and (b"CxF" in head or b"colorexchangeformat" in head)


class _LineParser(DefusedXMLParser):
    """defusedxml's parser that also remembers the line each element starts on."""

    def __init__(self) -> None:
        super().__init__(forbid_dtd=True, forbid_entities=True, forbid_external=True)
        self.lines: dict[ET.Element, int] = {}

    def _start(self, tag, attr_list):  # expat's start-element callback
        element = super()._start(tag, attr_list)
        self.lines[element] = self.parser.CurrentLineNumber
        return element


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def _children(element: ET.Element, name: str) -> list[ET.Element]:
    return [child for child in element if _local(child.tag) == name]


def _child(element: ET.Element, name: str) -> ET.Element | None:
    found = _children(element, name)
    return found[0] if found else None


def _descendant(element: ET.Element, *names: str) -> ET.Element | None:
    for name in names:
        if element is None:
            return None
        element = _child(element, name)
    return element


def _text(element: ET.Element | None) -> str | None:
    if element is None or element.text is None:
        return None
    return element.text.strip() or None


class _Reader:
    def __init__(self, path: str, lines: dict[ET.Element, int]) -> None:
        self.path = path
        self.lines = lines

    def error(self, element: ET.Element | None, message: str, where: str | None = None):
        line = self.lines.get(element) if element is not None else None
        name = where or (_local(element.tag) if element is not None else None)
        return InputError(self.path, message, line=line, field=name)

    def number(
        self, element: ET.Element, text: str | None, what: str, where: str | None = None
    ) -> float:
        try:
            value = float(text) if text is not None else None
        except ValueError:
            value = None
        if value is None or not np.isfinite(value):
            shown = "nothing" if text is None else repr(text)
            raise self.error(element, f"{what} must be a finite number, not {shown}", where)
        return value

    def condition(self, element: ET.Element) -> CxFCondition:
        spec_id = element.get("Id")
        if not spec_id:
            raise self.error(element, "a ColorSpecification needs an Id")
        measurement = _child(element, "MeasurementSpec")
        wavelength_range = _descendant(element, "MeasurementSpec", "WavelengthRange")
        start = increment = None
        if wavelength_range is not None:
            if wavelength_range.get("StartWL") is not None:
                start = self.number(wavelength_range, wavelength_range.get("StartWL"), "StartWL")
            if wavelength_range.get("Increment") is None:
                raise self.error(wavelength_range, "missing Increment", "WavelengthRange")
            increment = self.number(wavelength_range, wavelength_range.get("Increment"),
                                    "Increment")
            if increment <= 0:
                raise self.error(wavelength_range, f"Increment must be positive, not {increment:g}")
        tristimulus = _child(element, "TristimulusSpec")
        return CxFCondition(
            spec_id,
            self.lines.get(element),
            _text(_descendant(measurement, "Device", "DeviceIllumination")),
            start,
            increment,
            _text(_child(tristimulus, "Illuminant")) if tristimulus is not None else None,
            _text(_child(tristimulus, "Observer")) if tristimulus is not None else None,
        )

    def value(self, element: ET.Element, object_name: str) -> _Value | None:
        kind = _local(element.tag)
        spec = element.get("ColorSpecification") or ""
        where = f'{kind} of object "{object_name}"'
        if kind == "ReflectanceSpectrum":
            tokens = (element.text or "").split()
            if len(tokens) < 2:
                raise self.error(element, f"needs at least two values, found {len(tokens)}", where)
            values = np.array(
                [self.number(element, t, "every spectral value", where) for t in tokens]
            )
            start = element.get("StartWL")
            start_wl = None if start is None else self.number(element, start, "StartWL", where)
            return _Value("spectrum", values, spec, self.lines.get(element), start_wl)
        channels = {"ColorCIELab": ("L", "A", "B"), "ColorSRGB": ("R", "G", "B")}.get(kind)
        if channels is None:
            return None
        numbers = []
        for channel in channels:
            cell = _child(element, channel)
            if cell is None:
                raise self.error(element, f"missing {channel}", where)
            numbers.append(self.number(cell, _text(cell), f"{kind} {channel}", where))
        if kind == "ColorCIELab":
            return _Value("lab", np.array(numbers), spec, self.lines.get(element))
        top = _child(element, "MaxRange")
        max_value = 255.0 if top is None else self.number(top, _text(top), "MaxRange", where)
        if max_value <= 0:
            raise self.error(top, "MaxRange must be positive", where)
        return _Value("srgb", np.array(numbers), spec, self.lines.get(element),
                      max_value=max_value)

    def objects(self, root: ET.Element) -> list[CxFObject]:
        resources = _child(root, "Resources")
        collections = _children(resources, "ObjectCollection") if resources is not None else []
        if not collections:
            raise self.error(root, "no Resources/ObjectCollection: the file holds no objects",
                             "ObjectCollection")
        out = []
        for index, collection in enumerate(collections):
            for element in _children(collection, "Object"):
                name = element.get("Name") or element.get("Id")
                if not name or not name.strip():
                    raise self.error(element, "an Object needs a Name (or an Id)", "Object")
                name = name.strip()
                color_values = _child(element, "ColorValues")
                values = []
                if color_values is not None:
                    for child in color_values:
                        value = self.value(child, name)
                        if value is not None:
                            values.append(value)
                out.append(CxFObject(name, element.get("Id"), element.get("GUID"), index,
                                     self.lines.get(element), tuple(values)))
        if not out:
            raise self.error(collections[0], "no Object in any ObjectCollection")
        return out


def read_cxf(path: str | Path) -> CxFDocument:
    """Parse a CxF3 file into its objects and color specifications (no condition chosen yet).

    Raises
    ------
    InputError
        For XML that does not parse (with its line), DTDs or entities (refused), and any
        malformed color value, naming the element and the object.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "one.cxf"
    >>> _ = path.write_text('<CxF xmlns="http://colorexchangeformat.com/CxF3-core"><Resources>'
    ...     '<ObjectCollection><Object Name="grey" Id="7"><ColorValues>'
    ...     '<ReflectanceSpectrum ColorSpecification="CS" StartWL="400">0.5 0.5'
    ...     '</ReflectanceSpectrum>'
    ...     '</ColorValues></Object></ObjectCollection></Resources></CxF>')
    >>> document = read_cxf(path)
    >>> document.objects[0].name, document.objects[0].object_id
    ('grey', '7')
    """
    source = str(path)
    try:
        # Parsed element tree and values: 7.3 × the file (tracemalloc, a 7.5 MB, 5000-object
        # book written by sharprgb); 12 leaves room for denser XML.
        require(12 * Path(path).stat().st_size, "parsing the CxF3 file", source,
                "split the swatch book")
        data = Path(path).read_bytes()
    except OSError as error:
        raise InputError(source, f"cannot read the file: {error.strerror or error}") from None
    parser = _LineParser()
    try:
        parser.feed(data)
        root = parser.close()
    except ET.ParseError as error:
        line = error.position[0] if error.position else None
        message = str(error).split(":", 1)[0]
        raise InputError(source, f"not well-formed XML: {message}", line=line) from None
    except DefusedXmlException as error:
        raise InputError(
            source, f"DTDs and entities are not allowed in a CxF file ({type(error).__name__})"
        ) from None
    reader = _Reader(source, parser.lines)
    if _local(root.tag) != "CxF":
        raise reader.error(root, f"the root element is {_local(root.tag)}, not CxF")
    conditions: dict[str, CxFCondition] = {}
    collection = _descendant(root, "Resources", "ColorSpecificationCollection")
    for element in _children(collection, "ColorSpecification") if collection is not None else []:
        condition = reader.condition(element)
        if condition.id in conditions:
            raise reader.error(element, f'duplicate ColorSpecification Id "{condition.id}"')
        conditions[condition.id] = condition
    objects = reader.objects(root)
    description = _text(_descendant(root, "FileInformation", "Description")) or ""
    return CxFDocument(source, tuple(objects), conditions, description)


def _label(document: CxFDocument, spec_id: str) -> str:
    condition = document.conditions.get(spec_id)
    return condition.label if condition is not None else UNSPECIFIED


def _matches(document: CxFDocument, spec_id: str, wanted: str) -> bool:
    wanted = wanted.strip().lower()
    return wanted in (_label(document, spec_id).lower(), spec_id.lower())


def _grid(document: CxFDocument, obj: CxFObject, value: _Value) -> np.ndarray:
    condition = document.conditions.get(value.specification)
    where = f'ReflectanceSpectrum of object "{obj.name}"'
    start = value.start_wl if value.start_wl is not None else (
        condition.start_wl if condition is not None else None
    )
    if start is None:
        raise InputError(document.path, "missing StartWL (on the spectrum or its "
                         f'ColorSpecification "{value.specification}"\'s WavelengthRange)',
                         line=value.line, field=where)
    if condition is None:
        message = (f'missing Increment: ColorSpecification "{value.specification}" is not '
                   "defined (its WavelengthRange gives the Increment)")
        raise InputError(document.path, message, line=value.line, field=where)
    if condition.increment is None:
        message = (f'missing Increment: ColorSpecification "{value.specification}" has no '
                   "WavelengthRange")
        raise InputError(document.path, message, line=value.line, field=where)
    return start + condition.increment * np.arange(value.values.size)


def select_condition(document: CxFDocument, condition: str | None = None) -> CxFSelection:
    """The values of one measurement condition: spectra, and colorimetric-only objects.

    Parameters
    ----------
    document
        From :func:`read_cxf`.
    condition
        ``M0``-``M3`` (or another device illumination) or a ``ColorSpecification`` Id
        (case-insensitive).  ``None`` takes the file's only condition; a file whose spectra
        were measured under several needs one.

    Raises
    ------
    InputError
        For an unknown condition (listing the file's), several conditions and none chosen, an
        object without values for the condition, or spectra of one specification with
        different numbers of values.
    """
    values = [v for o in document.objects for v in o.values]
    if not values:
        raise InputError(document.path, "no object has a ReflectanceSpectrum, ColorCIELab or "
                         "ColorSRGB value", field="ColorValues")
    spectral_labels = {_label(document, v.specification) for v in values if v.kind == "spectrum"}
    all_labels = {_label(document, v.specification) for v in values}
    available = sorted(spectral_labels or all_labels)
    if condition is None:
        if len(available) > 1:
            raise InputError(
                document.path,
                f"{len(available)} measurement conditions ({', '.join(available)}): choose one "
                "with --condition", field="ColorSpecification",
            )
        chosen = available[0]
    else:
        if not any(_matches(document, v.specification, condition) for v in values):
            ids = sorted({v.specification for v in values})
            raise InputError(
                document.path,
                f'no measurement condition "{condition}" (the file has '
                f"{', '.join(sorted(all_labels))}; ColorSpecification Ids {', '.join(ids)})",
                field="ColorSpecification",
            )
        # Report the condition as the file names it (M1, not m1).
        chosen = next(
            (label for label in sorted(all_labels) if label.lower() == condition.strip().lower()),
            condition.strip(),
        )
    spectral, colorimetric, counts = [], [], {}
    for obj in document.objects:
        mine = [v for v in obj.values if _matches(document, v.specification, chosen)]
        spectrum = next((v for v in mine if v.kind == "spectrum"), None)
        if spectrum is not None:
            count = counts.setdefault(spectrum.specification, (spectrum.values.size, obj.name))
            if count[0] != spectrum.values.size:
                raise InputError(
                    document.path,
                    f"{spectrum.values.size} values, but object \"{count[1]}\" has {count[0]} "
                    f'under the same ColorSpecification "{spectrum.specification}"',
                    line=spectrum.line, field=f'ReflectanceSpectrum of object "{obj.name}"',
                )
            spectral.append((obj, _grid(document, obj, spectrum), spectrum.values))
            continue
        # Colorimetric values of another (or no ISO) condition still identify the color.
        candidates = mine or [v for v in obj.values if v.kind != "spectrum"]
        color = next((v for v in candidates if v.kind == "lab"), None) or next(
            (v for v in candidates if v.kind == "srgb"), None
        )
        if color is None:
            raise InputError(document.path, f'object "{obj.name}" has no values for measurement '
                             f"condition {chosen}", line=obj.line, field="Object")
        values = color.values if color.kind == "lab" else color.values / color.max_value
        colorimetric.append((obj, color.kind, values, document.conditions.get(color.specification)))
    notes = [f"CxF3 measurement condition {chosen}"]
    if document.description:
        notes.append(f"CxF description: {document.description}")
    return CxFSelection(chosen, tuple(spectral), tuple(colorimetric), tuple(notes))


def cxf_spectral_set(selection: CxFSelection, path: str) -> SpectralSet:
    """The spectra of ``selection`` as one :class:`SpectralSet` (they must share one grid).

    Colorimetric-only objects are left out, with a note: only the palette command, which
    upsamples RGB, can use them.
    """
    if not selection.spectral:
        raise InputError(path, f"no object has a ReflectanceSpectrum under condition "
                         f"{selection.condition} (only CIELab / sRGB values); sharprgb palette "
                         "upsamples those", field="ReflectanceSpectrum")
    first, grid, _ = selection.spectral[0]
    for obj, wavelengths, _ in selection.spectral[1:]:
        if wavelengths.shape != grid.shape or not np.allclose(wavelengths, grid):
            raise InputError(
                path,
                f'object "{obj.name}" is sampled {wavelengths[0]:g}-{wavelengths[-1]:g} nm but '
                f'"{first.name}" {grid[0]:g}-{grid[-1]:g} nm; one file, one grid',
                line=obj.line, field="ReflectanceSpectrum",
            )
    notes = list(selection.notes)
    if selection.colorimetric:
        names = [obj.name for obj, *_ in selection.colorimetric]
        notes.append(f"{len(names)} objects with only CIELab / sRGB values left out "
                     f"({', '.join(names[:5])}{'…' if len(names) > 5 else ''})")
    return SpectralSet(
        tuple(obj.name for obj, _, _ in selection.spectral),
        grid,
        np.array([values for _, _, values in selection.spectral]),
        path,
        tuple(notes),
        tuple(obj.line or 0 for obj, _, _ in selection.spectral),
        {"dialect": "CxF3", "condition": selection.condition,
         "ids": tuple(obj.object_id for obj, _, _ in selection.spectral)},
    )
