"""CSV and JSON palettes: scene-linear values in the rendering space, exactly as computed.

Floats are written with Python's shortest round-trip representation, so reading a CSV or
JSON palette back gives the computed float64 values bit for bit.  The JSON document follows
:data:`PALETTE_JSON_SCHEMA` (``schema_version`` 1; docs/palettes.md describes every field)
and carries the full provenance; the CSV carries the numbers only.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from sharprgb.io_utils import atomic_write
from sharprgb.palette.compute import Palette

__all__ = [
    "SCHEMA_NAME",
    "SCHEMA_VERSION",
    "CSV_COLUMNS",
    "PALETTE_JSON_SCHEMA",
    "palette_document",
    "write_csv",
    "write_json",
]

SCHEMA_NAME = "sharprgb-palette"
SCHEMA_VERSION = 1

#: CSV header, in order.  Empty cells mean "does not apply" (naive values of pass-through RGB,
#: edge tints of non-metals).
CSV_COLUMNS: tuple[str, ...] = (
    "name",
    "r",
    "g",
    "b",
    "naive_r",
    "naive_g",
    "naive_b",
    "delta_e2000_naive",
    "gamut",
    "kind",
    "method",
    "input",
    "f82_tint_r",
    "f82_tint_g",
    "f82_tint_b",
    "edge_color_r",
    "edge_color_g",
    "edge_color_b",
)

_NUMBER_OR_NULL = {"type": ["number", "null"]}
_TRIPLE = {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3}
_TRIPLE_OR_NULL = {
    "type": ["array", "null"],
    "items": {"type": "number"},
    "minItems": 3,
    "maxItems": 3,
}

_CONDUCTOR = {
    "oneOf": [
        {"type": "null"},
        {
            "type": "object",
            "required": ["ior", "extinction", "rms"],
            "properties": {"ior": _TRIPLE, "extinction": _TRIPLE, "rms": _TRIPLE},
        },
    ]
}

#: JSON Schema (draft 2020-12) of a JSON palette.
PALETTE_JSON_SCHEMA: dict = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "sharprgb palette",
    "type": "object",
    "required": ["schema", "schema_version", "provenance", "statistics", "materials", "lights"],
    "properties": {
        "schema": {"const": SCHEMA_NAME},
        "schema_version": {"const": SCHEMA_VERSION},
        "provenance": {
            "type": "object",
            "required": [
                "generator",
                "illuminant",
                "observer",
                "space",
                "display_white",
                "cat",
                "grid",
                "inputs",
            ],
        },
        "statistics": {
            "type": "object",
            "required": ["count", "median", "max", "worst"],
            "properties": {
                "count": {"type": "integer"},
                "median": _NUMBER_OR_NULL,
                "max": _NUMBER_OR_NULL,
                "worst": {
                    "type": "array",
                    "items": {
                        "type": "object",
                        "required": ["name", "delta_e2000"],
                    },
                },
            },
        },
        "materials": {
            "type": "array",
            "items": {
                "type": "object",
                "required": [
                    "name",
                    "kind",
                    "input",
                    "method",
                    "rgb",
                    "naive_rgb",
                    "delta_e2000_naive",
                    "gamut",
                    "f82_tint",
                    "edge_color",
                ],
                "properties": {
                    "name": {"type": "string"},
                    "kind": {"enum": ["measured", "metal", "rgb"]},
                    "input": {"type": "string"},
                    "method": {
                        "enum": ["spectral", "fresnel", "passthrough", "mallett2019", "jakob2019"]
                    },
                    "rgb": _TRIPLE,
                    "naive_rgb": _TRIPLE_OR_NULL,
                    "delta_e2000_naive": _NUMBER_OR_NULL,
                    "gamut": {"enum": ["", "negative", "above-1", "negative+above-1"]},
                    "f82_tint": _TRIPLE_OR_NULL,
                    "edge_color": _TRIPLE_OR_NULL,
                    "conductor": _CONDUCTOR,
                    "groups": {
                        "type": "object",
                        "description": (
                            "per secondary illuminant D: this material for the light group of "
                            "the palette's illuminant when D dominates the scene"
                        ),
                        "additionalProperties": {
                            "type": "object",
                            "required": ["rgb", "f82_tint", "conductor"],
                            "properties": {
                                "rgb": _TRIPLE,
                                "f82_tint": _TRIPLE_OR_NULL,
                                "conductor": _CONDUCTOR,
                            },
                        },
                    },
                },
            },
        },
        "lights": {
            "type": "array",
            "items": {
                "type": "object",
                "required": ["name", "role", "rgb", "naive_rgb"],
                "properties": {
                    "name": {"type": "string"},
                    "role": {"enum": ["dominant", "secondary"]},
                    "rgb": _TRIPLE,
                    "naive_rgb": _TRIPLE,
                },
            },
        },
    },
}


def _number(value: float) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


def _triple(values: np.ndarray) -> list[float] | None:
    values = np.asarray(values, dtype=np.float64)
    if not np.all(np.isfinite(values)):
        return None
    return [float(v) for v in values]


def _conductor(palette, index: int) -> dict | None:
    """A metal's fitted per-channel ``{"ior", "extinction", "rms"}``, else ``None``.

    ``palette``: a :class:`Palette` or one of its :class:`~sharprgb.palette.groups.GroupColors`.
    """
    if palette.conductor_ior is None:
        return None
    ior = _triple(palette.conductor_ior[index])
    if ior is None:
        return None
    return {"ior": ior, "extinction": _triple(palette.conductor_extinction[index]),
            "rms": _triple(palette.conductor_rms[index])}


def _groups(palette: Palette, index: int) -> dict:
    """Material ``index`` for its light group under each secondary illuminant."""
    return {name: {"rgb": [float(v) for v in group.rgb[index]],
                   "f82_tint": _triple(group.f82_tint[index]),
                   "conductor": _conductor(group, index)}
            for name, group in palette.groups.items()}


def palette_document(palette: Palette, extra_provenance: dict | None = None) -> dict:
    """The JSON palette as a Python dict (see :data:`PALETTE_JSON_SCHEMA`).

    Examples
    --------
    >>> from sharprgb.palette.materials import gather_materials
    >>> from sharprgb.palette.compute import compute_palette
    >>> doc = palette_document(compute_palette(gather_materials(["colorchecker"]), "D65"))
    >>> doc["schema"], doc["materials"][18]["name"], len(doc["materials"])
    ('sharprgb-palette', 'white 9.5 (.05 D)', 24)
    """
    provenance = palette.provenance()
    if extra_provenance:
        provenance.update(extra_provenance)
    materials = []
    for i, material in enumerate(palette.materials.materials):
        materials.append(
            {
                "name": material.name,
                "kind": material.kind,
                "input": material.input,
                "method": material.method,
                "rgb": [float(v) for v in palette.rgb[i]],
                "naive_rgb": _triple(palette.naive[i]),
                "delta_e2000_naive": _number(palette.delta_e[i]),
                "gamut": str(palette.gamut[i]),
                "f82_tint": _triple(palette.f82_tint[i]),
                "edge_color": _triple(palette.edge_color[i]),
                "conductor": _conductor(palette, i),
                **({"groups": _groups(palette, i)} if palette.groups else {}),
            }
        )
    lights = [
        {
            "name": light.name,
            "role": light.role,
            "rgb": _triple(light.rgb),
            "naive_rgb": _triple(light.naive),
        }
        for light in palette.lights
    ]
    return {
        "schema": SCHEMA_NAME,
        "schema_version": SCHEMA_VERSION,
        "provenance": provenance,
        "statistics": palette.statistics(),
        "materials": materials,
        "lights": lights,
    }


def write_json(palette: Palette, path: str | Path, extra_provenance: dict | None = None) -> Path:
    """Write the JSON palette to ``path`` atomically; return the path."""
    document = palette_document(palette, extra_provenance)
    with atomic_write(path) as handle:
        json.dump(document, handle, indent=2, ensure_ascii=False, allow_nan=False)
        handle.write("\n")
    return Path(path)


def _cell(value: float) -> str:
    value = float(value)
    return repr(value) if math.isfinite(value) else ""


def write_csv(palette: Palette, path: str | Path) -> Path:
    """Write one row per material (then one per light, ``kind`` = ``light``) to ``path``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from sharprgb.palette.materials import gather_materials
    >>> from sharprgb.palette.compute import compute_palette
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "p.csv"
    >>> _ = write_csv(compute_palette(gather_materials(["colorchecker"]), "A"), target)
    >>> target.read_text().splitlines()[0].startswith("name,r,g,b,")
    True
    """
    with atomic_write(path) as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(CSV_COLUMNS)
        for i, material in enumerate(palette.materials.materials):
            writer.writerow(
                [
                    material.name,
                    *(_cell(v) for v in palette.rgb[i]),
                    *(_cell(v) for v in palette.naive[i]),
                    _cell(palette.delta_e[i]),
                    str(palette.gamut[i]),
                    material.kind,
                    material.method,
                    material.input,
                    *(_cell(v) for v in palette.f82_tint[i]),
                    *(_cell(v) for v in palette.edge_color[i]),
                ]
            )
        for light in palette.lights:
            writer.writerow(
                [
                    f"light: {light.name}",
                    *(_cell(v) for v in light.rgb),
                    *(_cell(v) for v in light.naive),
                    "",
                    "",
                    "light",
                    light.role,
                    light.name,
                    "",
                    "",
                    "",
                    "",
                    "",
                    "",
                ]
            )
    return Path(path)
