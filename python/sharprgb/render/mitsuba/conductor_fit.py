"""The per-channel conductor fit, for old imports: it lives in :mod:`sharprgb.conductor_fit`."""

from __future__ import annotations

from sharprgb.conductor_fit import ConductorFit, fit_conductor

__all__ = ["ConductorFit", "fit_conductor"]
