"""Gather a palette's materials from datasets, measurement files, metals and RGB-only lists.

Each ``--materials`` argument is resolved, in this order, as:

1. ``metal:NAME`` or ``metal:PATH`` — a shipped metal or a ``wavelength_nm,n,k`` table;
2. a shipped metal name (``gold``, ``silver``, ``copper``, ``Au``, ``gold-mcpeak``...);
3. a shipped dataset name (``colorchecker``, ``babelcolor``, ``iso17321``, ``mgf``);
4. a file: ``.json`` is an RGB-only list; a CSV whose header has ``n`` and ``k`` columns is a
   metal table, one with ``r, g, b`` columns an RGB-only list; a CxF3 file (``.cxf``, or XML
   naming CxF) a swatch book (:mod:`~sharprgb.palette.cxf_inputs`, ``condition`` chooses
   among its measurement conditions); anything else is a measured reflectance file read by
   :func:`sharprgb.datasets.load_materials`.

Names must be unique across all inputs: a clash is an error naming both inputs, because a
palette with two "red" swatches cannot be imported into any host without one overwriting the
other.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from sharprgb.colorimetry import INTEGRATION_WAVELENGTHS
from sharprgb.conductor_fit import FIT_COS
from sharprgb.datasets import dataset_names, load_materials
from sharprgb.errors import InputError, SharpRGBError, UnknownNameError, closest_names
from sharprgb.metals import Metal, get_metal, metal_names, read_nk_csv
from sharprgb.palette.rgb_inputs import RGB_METHODS, read_rgb_materials, upsample
from sharprgb.spectra import REQUIRED_RANGE_NM

__all__ = [
    "GRAZING_COS",
    "Material",
    "MaterialInput",
    "MaterialSet",
    "gather_materials",
    "metal_material",
]

#: cos θ of the F82 edge-tint angle (θ ≈ 81.8°) used by OpenPBR and MaterialX.
GRAZING_COS = 1.0 / 7.0

_TABLE_SUFFIXES = {".csv", ".tsv", ".txt"}


@dataclass(frozen=True, eq=False)
class Material:
    """One swatch of a palette, before prefiltering.

    Attributes
    ----------
    name
        Unique name within the palette.
    kind
        ``measured`` (a reflectance spectrum), ``metal`` (from n, k) or ``rgb`` (RGB only).
    input
        The ``--materials`` argument it came from.
    method
        How its color is made: ``spectral``, ``fresnel`` (metals), ``passthrough``,
        ``mallett2019`` or ``jakob2019`` (RGB-only).
    wavelengths, reflectance
        The spectrum prefiltered for the color (``None`` for pass-through RGB).
    grazing_reflectance
        Metals only: the Fresnel reflectance at cos θ = 1/7, for the edge tint.
    fresnel_reflectance
        Metals only: the Fresnel reflectance at each cos θ of
        :data:`sharprgb.conductor_fit.FIT_COS` (angles, bands), for the per-channel n, k fit.
    rgb, rgb_space
        RGB-only materials: the linear input values and the key of their color space.
    source_id
        The material's identifier in its file, where the file has one (CxF ``Id``).
    """

    name: str
    kind: str
    input: str
    method: str
    wavelengths: np.ndarray | None = None
    reflectance: np.ndarray | None = None
    grazing_reflectance: np.ndarray | None = None
    rgb: np.ndarray | None = None
    rgb_space: str | None = None
    source_id: str | None = None
    fresnel_reflectance: np.ndarray | None = None

    @property
    def spectral(self) -> bool:
        """True when the color comes from a spectrum (measured, metal or upsampled)."""
        return self.reflectance is not None


@dataclass(frozen=True)
class MaterialInput:
    """What one ``--materials`` argument turned out to be (kept for the provenance)."""

    argument: str
    kind: str
    source: str
    names: tuple[str, ...]
    notes: tuple[str, ...] = ()
    rgb_method: str | None = None

    def as_dict(self) -> dict:
        """JSON-ready description."""
        out = {
            "argument": self.argument,
            "kind": self.kind,
            "source": self.source,
            "count": len(self.names),
            "notes": list(self.notes),
        }
        if self.rgb_method is not None:
            out["rgb_method"] = self.rgb_method
        return out


@dataclass(frozen=True)
class MaterialSet:
    """The materials of a palette, in input order, with where each came from."""

    materials: tuple[Material, ...]
    inputs: tuple[MaterialInput, ...]

    def __len__(self) -> int:
        return len(self.materials)

    @property
    def names(self) -> tuple[str, ...]:
        """Material names in order."""
        return tuple(m.name for m in self.materials)

    def spectral_groups(self) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Spectral materials grouped by wavelength grid: ``(wavelengths, indices, values)``.

        One prefilter is built per group, so a palette mixing a 5 nm dataset with a 10 nm
        measurement file costs two matrix products.
        """
        groups: dict[tuple[float, ...], list[int]] = {}
        for i, material in enumerate(self.materials):
            if material.spectral:
                key = tuple(float(w) for w in material.wavelengths)
                groups.setdefault(key, []).append(i)
        out = []
        for key, indices in groups.items():
            values = np.array([self.materials[i].reflectance for i in indices])
            out.append((np.array(key), np.array(indices), values))
        return out


def metal_material(metal: Metal, argument: str, name: str | None = None) -> Material:
    """The material of ``metal``: normal-incidence and grazing (cos θ = 1/7) Fresnel spectra.

    The spectra are sampled at 1 nm where the n, k table covers the 360-830 nm integration
    range (the table is never extrapolated: Fresnel reflectance is not a smooth function to
    hold constant), which must include 400-700 nm.

    Examples
    --------
    >>> from sharprgb.metals import get_metal
    >>> gold = metal_material(get_metal("gold"), "gold")
    >>> gold.kind, gold.reflectance.shape
    ('metal', (471,))
    """
    low, high = REQUIRED_RANGE_NM
    table_wl = metal.wavelengths
    if table_wl[0] > low or table_wl[-1] < high:
        raise InputError(
            metal.path or metal.name,
            f"{metal.name} n,k table covers {table_wl[0]:g}-{table_wl[-1]:g} nm, "
            f"not {low:g}-{high:g} nm",
        )
    grid = INTEGRATION_WAVELENGTHS
    grid = grid[(grid >= table_wl[0]) & (grid <= table_wl[-1])]
    reflectance = metal.reflectance(grid, np.array([1.0, GRAZING_COS]))
    return Material(
        name=name or metal.name,
        kind="metal",
        input=argument,
        method="fresnel",
        wavelengths=grid,
        reflectance=reflectance[0],
        grazing_reflectance=reflectance[1],
        fresnel_reflectance=metal.reflectance(grid, FIT_COS),
    )


def _header_cells(path: Path) -> list[str] | None:
    """Lower-cased cells of the first non-comment line of a delimited text file."""
    try:
        with open(path, encoding="utf-8-sig", errors="replace") as handle:
            for line in handle:
                stripped = line.strip()
                if not stripped or stripped.startswith("#"):
                    continue
                delimiter = "\t" if "\t" in stripped else ("," if "," in stripped else ";")
                if delimiter == ";" and ";" not in stripped:
                    return [c.strip().strip('"').lower() for c in stripped.split()]
                return [c.strip().strip('"').lower() for c in stripped.split(delimiter)]
    except OSError as error:
        raise InputError(path, f"cannot read the file: {error.strerror or error}") from None
    return None


def _metal_from_file(path: Path, argument: str) -> tuple[list[Material], MaterialInput]:
    cells = _header_cells(path) or []
    missing = [c for c in ("n", "k") if c not in cells]
    if missing and cells and not cells[0].replace(".", "", 1).isdigit():
        raise InputError(
            path,
            f"a metal table needs columns wavelength_nm,n,k; no {' or '.join(missing)} column "
            f"in the header ({','.join(cells)})",
        )
    metal = read_nk_csv(path, path.stem)
    material = metal_material(metal, argument)
    return [material], MaterialInput(
        argument,
        "metal n,k file",
        str(path),
        (material.name,),
        ("normal-incidence and cos θ = 1/7 Fresnel reflectance from n + ik",),
    )


def _resolve_one(
    argument: str, rgb_method: str, condition: str | None = None
) -> tuple[list[Material], MaterialInput]:
    text = argument.strip()
    if text.lower().startswith("metal:"):
        target = text[len("metal:") :].strip()
        path = Path(target)
        if path.suffix or path.exists():
            if not path.is_file():
                raise InputError(path, "metal n,k file not found")
            return _metal_from_file(path, argument)
        return _shipped_metal(target, argument)
    try:
        return _shipped_metal(text, argument)
    except UnknownNameError:
        pass
    path = Path(text)
    if not (path.suffix or path.exists()):
        try:
            spectra = load_materials(text)
        except UnknownNameError:
            raise UnknownNameError(
                "material set or metal",
                text,
                closest_names(text, dataset_names() + metal_names()),
            ) from None
        return _measured(spectra, argument, "dataset")
    if not path.exists():
        raise InputError(path, "file not found")
    if not path.is_file():
        raise InputError(path, "not a file")
    suffix = path.suffix.lower()
    if suffix == ".cxf" or _looks_like_cxf(path):
        return _cxf(path, argument, rgb_method, condition)
    if suffix == ".json":
        return _rgb(path, argument, rgb_method)
    if suffix in _TABLE_SUFFIXES:
        cells = _header_cells(path) or []
        if "n" in cells and ("k" in cells or any("wavelength" in c or c == "nm" for c in cells)):
            return _metal_from_file(path, argument)
        rgb_columns = ({"r", "g", "b"} <= set(cells)) or ({"red", "green", "blue"} <= set(cells))
        if rgb_columns and "name" in cells:
            return _rgb(path, argument, rgb_method)
    return _measured(load_materials(path), argument, "measurement file")


def _shipped_metal(name: str, argument: str) -> tuple[list[Material], MaterialInput]:
    metal = get_metal(name)
    material = metal_material(metal, argument)
    return [material], MaterialInput(
        argument,
        "metal",
        metal.source,
        (material.name,),
        ("normal-incidence and cos θ = 1/7 Fresnel reflectance from n + ik",),
    )


def _measured(spectra, argument: str, kind: str) -> tuple[list[Material], MaterialInput]:
    materials = [
        Material(name, "measured", argument, "spectral", spectra.wavelengths, spectra.values[i])
        for i, name in enumerate(spectra.names)
    ]
    return materials, MaterialInput(argument, kind, spectra.source, spectra.names, spectra.notes)


def _looks_like_cxf(path: Path) -> bool:
    from sharprgb.readers.cxf import is_cxf

    try:
        with open(path, "rb") as handle:
            return is_cxf(handle.read(4096))
    except OSError:
        return False


def _cxf(
    path: Path, argument: str, rgb_method: str, condition: str | None
) -> tuple[list[Material], MaterialInput]:
    from sharprgb.palette.cxf_inputs import read_cxf_swatches

    spectra, entries, notes = read_cxf_swatches(path, condition)
    materials = [
        Material(
            one.names[0],
            "measured",
            argument,
            "spectral",
            one.wavelengths,
            one.values[0],
            source_id=source_id,
        )
        for one, source_id in spectra
    ]
    rgb_materials = _rgb_materials([e for e, _ in entries], argument, rgb_method, path)
    materials += [
        replace(material, source_id=source_id)
        for material, (_, source_id) in zip(rgb_materials, entries, strict=True)
    ]
    return materials, MaterialInput(
        argument,
        "CxF3 file",
        str(path),
        tuple(m.name for m in materials),
        tuple(notes),
        rgb_method if entries else None,
    )


def _rgb(path: Path, argument: str, rgb_method: str) -> tuple[list[Material], MaterialInput]:
    entries, notes = read_rgb_materials(path)
    materials = _rgb_materials(entries, argument, rgb_method, path)
    return materials, MaterialInput(
        argument, "rgb file", str(path), tuple(e.name for e in entries), tuple(notes), rgb_method
    )


def _rgb_materials(entries, argument: str, rgb_method: str, path: Path) -> list[Material]:
    materials = []
    for entry in entries:
        if rgb_method == "passthrough":
            materials.append(
                Material(
                    entry.name,
                    "rgb",
                    argument,
                    "passthrough",
                    rgb=entry.linear,
                    rgb_space=entry.space,
                )
            )
            continue
        wavelengths, reflectance = upsample(entry, rgb_method, path)
        materials.append(
            Material(
                entry.name,
                "rgb",
                argument,
                rgb_method,
                wavelengths,
                reflectance,
                rgb=entry.linear,
                rgb_space=entry.space,
            )
        )
    return materials


def gather_materials(
    arguments: Sequence[str], rgb_method: str = "mallett2019", condition: str | None = None
) -> MaterialSet:
    """Resolve every ``--materials`` argument and join them into one set with unique names.

    Parameters
    ----------
    arguments
        Dataset names, metal names, ``metal:`` tables, measurement files and RGB-only files.
    rgb_method
        How RGB-only materials become palette colors: ``passthrough`` (converted into the
        rendering space only), ``mallett2019`` (spectral upsampling by Mallett & Yuksel's
        sRGB basis, then prefiltered) or ``jakob2019`` (Jakob & Hanika's sigmoid spectra,
        then prefiltered).
    condition
        CxF3 files: the measurement condition to read (``M0``-``M3`` or a
        ``ColorSpecification`` Id) when a file holds several.

    Raises
    ------
    SharpRGBError
        When two inputs hold the same material name (the message names both inputs).

    Examples
    --------
    >>> materials = gather_materials(["colorchecker", "gold"])
    >>> len(materials), materials.names[-1]
    (25, 'gold')
    """
    if rgb_method not in RGB_METHODS:
        raise UnknownNameError("RGB method", rgb_method, list(RGB_METHODS))
    if not arguments:
        raise SharpRGBError("no materials given: pass --materials colorchecker (or a file)")
    materials: list[Material] = []
    inputs: list[MaterialInput] = []
    owner: dict[str, str] = {}
    for argument in arguments:
        found, described = _resolve_one(str(argument), rgb_method, condition)
        for material in found:
            if material.name in owner:
                other = owner[material.name]
                where = (
                    f'both in "{argument}"'
                    if other == argument
                    else f'in "{other}" and in "{argument}"'
                )
                raise SharpRGBError(
                    f'material name "{material.name}" appears {where}; names must be unique '
                    "(rename one in its file, or leave one input out)"
                )
            owner[material.name] = str(argument)
        materials.extend(found)
        inputs.append(described)
    return MaterialSet(tuple(materials), tuple(inputs))
