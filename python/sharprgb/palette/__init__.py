"""Palettes for artists: materials prefiltered for a scene's light, in every host's format.

The flow reads in one direction:

* :mod:`~sharprgb.palette.materials` gathers datasets, measurement files, metals, RGB-only
  lists (:mod:`~sharprgb.palette.rgb_inputs`) and CxF3 swatch books
  (:mod:`~sharprgb.palette.cxf_inputs`) into one set with unique names;
* :mod:`~sharprgb.palette.compute` prefilters it for one illuminant in one rendering space
  (colors, naive colors, ΔE2000, gamut flags, metal edge tints from
  :mod:`~sharprgb.palette.metal_tints`, light colors);
* :mod:`~sharprgb.palette.batch` does that for many illuminants × spaces with a progress bar
  and a metamerism summary;
* :mod:`~sharprgb.palette.inconstancy` says how far each swatch moves between lamps for a
  viewer adapted to each (with :mod:`~sharprgb.palette.inconstancy_report`'s CSV, JSON, table
  and chart);
* writers, one per format family: :mod:`~sharprgb.palette.tabular` (CSV, JSON),
  :mod:`~sharprgb.palette.materialx`, :mod:`~sharprgb.palette.usd`,
  :mod:`~sharprgb.palette.cxf_writer` (CxF3),
  :mod:`~sharprgb.palette.swatches` (ASE, GPL, KPL, CSS) and :mod:`~sharprgb.palette.charts`
  (EXR and PNG charts), chosen by name in :mod:`~sharprgb.palette.formats`; display-referred
  ones encode through the OCIO config (:mod:`~sharprgb.palette.display`).

Examples
--------
>>> from sharprgb.palette import compute_palette, gather_materials
>>> palette = compute_palette(gather_materials(["colorchecker"]), "FL2", "sharp")
>>> palette.statistics()["worst"][0]["name"]
'orange'
"""

from __future__ import annotations

from sharprgb.palette.batch import BatchResult, run_batch
from sharprgb.palette.compute import Palette, compute_palette
from sharprgb.palette.formats import FORMATS, WriteOptions, write_palette
from sharprgb.palette.materials import Material, MaterialSet, gather_materials

__all__ = [
    "BatchResult",
    "FORMATS",
    "Material",
    "MaterialSet",
    "Palette",
    "WriteOptions",
    "compute_palette",
    "gather_materials",
    "run_batch",
    "write_palette",
]
