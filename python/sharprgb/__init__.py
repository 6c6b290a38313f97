"""sharprgb: color-accurate RGB rendering by spectral prefiltering and Sharp RGB primaries."""

from __future__ import annotations

__version__ = "0.1.0"

__all__ = ["__version__"]
