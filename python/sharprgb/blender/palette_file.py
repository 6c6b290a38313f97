"""Reading sharprgb palette JSON files (schema ``sharprgb-palette`` 1) into one checked set.

Plain Python (no ``bpy``): every field the add-on uses is checked here, so an operator either
gets a complete :class:`PaletteSet` or a :class:`PaletteError` naming the file and the field,
before anything in the scene changes.  One file holds one dominant illuminant; the palettes of
a batch (``sharprgb palette --illuminant A --illuminant FL2 ... --out-dir``) load together.
"""

from __future__ import annotations

import json
import math
import os

__all__ = ["SCHEMA_NAME", "SCHEMA_VERSIONS", "PaletteError", "Palette", "PaletteSet",
           "read_palette", "read_palettes", "to_text", "from_text"]

SCHEMA_NAME = "sharprgb-palette"
#: The ``schema_version`` values this add-on reads.
SCHEMA_VERSIONS = (1,)


class PaletteError(ValueError):
    """A palette file the add-on cannot use; the message names the file and the field."""


def _fail(where: str, field: str, message: str) -> PaletteError:
    return PaletteError(f"{where}: {field}: {message}")


def _get(mapping, key, where, field):
    """``mapping[key]``, or raise naming ``field`` as missing."""
    if not isinstance(mapping, dict) or key not in mapping:
        raise _fail(where, field, "missing")
    return mapping[key]


def _field(document: dict, path: str, where: str):
    """``document`` at the dotted ``path`` (``provenance.space.key``), or raise."""
    value = document
    keys = path.split(".")
    for depth, key in enumerate(keys, 1):
        value = _get(value, key, where, ".".join(keys[:depth]))
    return value


def _string(value, where, field) -> str:
    if not isinstance(value, str) or not value:
        raise _fail(where, field, "must be a non-empty string")
    return value


def _triple(value, where, field) -> tuple[float, float, float]:
    if (not isinstance(value, list) or len(value) != 3
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
            or not all(math.isfinite(v) for v in value)):
        raise _fail(where, field, "must be three finite numbers")
    return tuple(float(v) for v in value)


def _matrix(value, where, field) -> tuple[tuple[float, ...], ...]:
    if not isinstance(value, list) or len(value) != 3:
        raise _fail(where, field, "must be a 3×3 matrix")
    return tuple(_triple(row, where, f"{field}[{i}]") for i, row in enumerate(value))


def _conductor(value, where, field) -> dict | None:
    """A metal's optional per-channel ``{"ior", "extinction"}`` (``None`` when absent)."""
    if value is None:
        return None
    if not isinstance(value, dict):
        raise _fail(where, field, "must be an object with ior and extinction, or null")
    ior = _triple(_get(value, "ior", where, f"{field}.ior"), where, f"{field}.ior")
    extinction = _triple(_get(value, "extinction", where, f"{field}.extinction"),
                         where, f"{field}.extinction")
    if min(ior) <= 0:
        raise _fail(where, f"{field}.ior", "must be three positive numbers")
    if min(extinction) < 0:
        raise _fail(where, f"{field}.extinction", "must be three numbers of at least 0")
    return {"ior": ior, "extinction": extinction}


def _groups(value, kind: str, where: str, field: str) -> dict[str, dict]:
    """A swatch's optional light-group values ``{dominant: {"rgb", "f82_tint", "conductor"}}``."""
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise _fail(where, field, "must be an object keyed by illuminant name")
    groups = {}
    for dominant, entry in value.items():
        at = f"{field}.{dominant}"
        if not isinstance(entry, dict):
            raise _fail(where, at, "must be an object with rgb, f82_tint and conductor")
        tint = conductor = None
        if kind == "metal":
            tint = _triple(_get(entry, "f82_tint", where, f"{at}.f82_tint"),
                           where, f"{at}.f82_tint")
            conductor = _conductor(entry.get("conductor"), where, f"{at}.conductor")
        groups[str(dominant)] = {"rgb": _triple(_get(entry, "rgb", where, f"{at}.rgb"),
                                                where, f"{at}.rgb"),
                                 "f82_tint": tint, "conductor": conductor}
    return groups


class Palette:
    """One palette file: its dominant illuminant, space, swatches and light colors.

    Attributes
    ----------
    illuminant
        Name of the dominant illuminant the swatches were prefiltered for.
    space_key, space_name
        The rendering space (sharprgb key and OCIO name) the values are in.
    matrix_from_XYZ_D65
        3×3 matrix from CIE XYZ (D65 display white) to the space.
    swatches
        ``{name: {"kind", "rgb", "f82_tint", "conductor", "groups"}}`` (``f82_tint`` ``None``
        except for metals; ``conductor`` a metal's fitted per-channel ``{"ior",
        "extinction"}`` in the palette's space, ``None`` where the palette has none;
        ``groups``: per dominant illuminant, the same values for this palette's light group
        when that illuminant dominates, ``{}`` in palettes made without ``--secondary``).
    lights
        ``{illuminant name: rgb}``: lamp colors with this palette's illuminant dominant.
    """

    def __init__(self, document: dict, where: str):
        if not isinstance(document, dict) or document.get("schema") != SCHEMA_NAME:
            raise _fail(where, "schema", f"not a sharprgb palette (want \"{SCHEMA_NAME}\"; "
                        "write one with: sharprgb palette --format json)")
        version = _field(document, "schema_version", where)
        if version not in SCHEMA_VERSIONS:
            raise _fail(where, "schema_version",
                        f"{version!r} is not one this add-on reads "
                        f"({', '.join(map(str, SCHEMA_VERSIONS))}); install the add-on of the "
                        "sharprgb that wrote the file, or rewrite the palette")
        self.where = where
        self.document = document
        self.illuminant = _string(_field(document, "provenance.illuminant.name", where),
                                  where, "provenance.illuminant.name")
        self.space_key = _string(_field(document, "provenance.space.key", where),
                                 where, "provenance.space.key")
        self.space_name = _string(_field(document, "provenance.space.ocio_name", where),
                                  where, "provenance.space.ocio_name")
        # The xyz space (the paper's XYZ method) holds XYZ over the scene white: no matrix
        # carries it into an RGB working space.
        if (_field(document, "provenance.space.white_balanced", where) is not True
                or _field(document, "provenance.space.primaries_xy", where) is None):
            raise _fail(where, "provenance.space",
                        f"space {self.space_key} is not a white-balanced RGB space; Blender "
                        "needs a palette in an RGB rendering space (--space sharp)")
        self.matrix_from_XYZ_D65 = _matrix(
            _field(document, "provenance.space.matrix_from_XYZ_D65", where),
            where, "provenance.space.matrix_from_XYZ_D65")
        self.display_white = _string(_field(document, "provenance.display_white.name", where),
                                     where, "provenance.display_white.name")
        self.cat = _string(_field(document, "provenance.cat", where), where, "provenance.cat")
        self.observer = _string(_field(document, "provenance.observer", where),
                                where, "provenance.observer")
        materials = _field(document, "materials", where)
        if not isinstance(materials, list) or not materials:
            raise _fail(where, "materials", "must be a non-empty list")
        self.swatches: dict[str, dict] = {}
        for i, entry in enumerate(materials):
            field = f"materials[{i}]"
            name = _string(_get(entry, "name", where, f"{field}.name"),
                           where, f"{field}.name")
            if name in self.swatches:
                raise _fail(where, f"{field}.name", f'"{name}" appears twice')
            kind = _string(_get(entry, "kind", where, f"{field}.kind"),
                           where, f"{field}.kind")
            rgb = _triple(_get(entry, "rgb", where, f"{field}.rgb"),
                          where, f"{field}.rgb")
            tint = conductor = None
            if kind == "metal":
                tint = _triple(_get(entry, "f82_tint", where, f"{field}.f82_tint"),
                               where, f"{field}.f82_tint")
                conductor = _conductor(entry.get("conductor"), where, f"{field}.conductor")
            self.swatches[name] = {"kind": kind, "rgb": rgb, "f82_tint": tint,
                                   "conductor": conductor,
                                   "groups": _groups(entry.get("groups"), kind, where,
                                                     f"{field}.groups")}
        lights = _field(document, "lights", where)
        if not isinstance(lights, list):
            raise _fail(where, "lights", "must be a list")
        self.lights: dict[str, tuple[float, float, float]] = {self.illuminant: (1.0, 1.0, 1.0)}
        for i, entry in enumerate(lights):
            name = _string(_get(entry, "name", where, f"lights[{i}].name"),
                           where, f"lights[{i}].name")
            self.lights[name] = _triple(_get(entry, "rgb", where, f"lights[{i}].rgb"),
                                        where, f"lights[{i}].rgb")

    def settings(self) -> tuple[str, str, str, str]:
        """What palettes loaded together must share: space, display white, CAT, observer."""
        return (self.space_key, self.display_white, self.cat, self.observer)


def read_palette(path: str) -> Palette:
    """Read and check one palette JSON file; raise :class:`PaletteError`."""
    where = os.path.basename(path) or path
    try:
        with open(path, encoding="utf-8") as handle:
            document = json.load(handle)
    except OSError as error:
        raise PaletteError(f"{path}: cannot read: {error.strerror or error}") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        line = getattr(error, "lineno", None)
        at = f"line {line}" if line else "text"
        raise PaletteError(f"{where}: {at}: not JSON ({error})") from None
    return Palette(document, where)


class PaletteSet:
    """Palettes of one material set for several dominant illuminants, keyed by illuminant."""

    def __init__(self, palettes: list[Palette]):
        if not palettes:
            raise PaletteError("no palette file given")
        self.palettes: dict[str, Palette] = {}
        first = palettes[0]
        for palette in palettes:
            if palette.settings() != first.settings():
                raise PaletteError(
                    f"{palette.where}: provenance: made for space/white/CAT/observer "
                    f"{', '.join(palette.settings())}, but {first.where} for "
                    f"{', '.join(first.settings())}; load palettes of one batch together")
            if palette.illuminant in self.palettes:
                raise PaletteError(
                    f"{palette.where}: provenance.illuminant.name: {palette.illuminant} is "
                    f"also the illuminant of {self.palettes[palette.illuminant].where}")
            self.palettes[palette.illuminant] = palette

    @property
    def illuminants(self) -> list[str]:
        """Dominant illuminants, in the order loaded."""
        return list(self.palettes)

    @property
    def space_name(self) -> str:
        """OCIO name of the palettes' rendering space."""
        return next(iter(self.palettes.values())).space_name

    def palette(self, illuminant: str) -> Palette:
        """The palette for dominant ``illuminant``; raise :class:`PaletteError` if none."""
        if illuminant not in self.palettes:
            raise PaletteError(f"no palette loaded for illuminant \"{illuminant}\" "
                               f"(loaded: {', '.join(self.palettes)})")
        return self.palettes[illuminant]


def _is_palette(path: str) -> bool:
    """Whether a file in a palette folder is a palette (batches also write other JSON)."""
    try:
        with open(path, encoding="utf-8") as handle:
            return json.load(handle).get("schema") == SCHEMA_NAME
    except (OSError, ValueError, AttributeError):
        return True  # let read_palette say what is wrong with it


def to_text(palettes: PaletteSet) -> str:
    """The set as JSON text, to keep in the .blend (see :func:`from_text`)."""
    return json.dumps([[p.where, p.document] for p in palettes.palettes.values()])


def from_text(text: str) -> PaletteSet:
    """The set :func:`to_text` wrote."""
    try:
        stored = json.loads(text)
        return PaletteSet([Palette(document, where) for where, document in stored])
    except (ValueError, TypeError) as error:
        raise PaletteError(f"the palettes stored in this file are damaged ({error}); "
                           "load the palette files again") from None


def read_palettes(paths: list[str]) -> PaletteSet:
    """Read palette files (a folder stands for every ``*.json`` palette in it) into one set."""
    files: list[str] = []
    for path in paths:
        if os.path.isdir(path):
            found = sorted(os.path.join(path, name) for name in os.listdir(path)
                           if name.lower().endswith(".json"))
            files.extend(name for name in found if _is_palette(name))
            if not any(_is_palette(name) for name in found):
                raise PaletteError(f"{path}: no sharprgb palette JSON in this folder")
        else:
            files.append(path)
    return PaletteSet([read_palette(path) for path in files])
