"""Display-referred swatch values through the project's OCIO config (the ``sRGB - Display`` view).

Swatch formats (ASE, GPL, KPL, CSS) and the PNG charts hold encoded sRGB, as their hosts
expect, so their values come from the same OCIO config a renderer uses: the scene-linear
rendering space through the ``sRGB - Display`` display's colorimetric ``Un-tone-mapped`` view.
Nothing is clipped here; :func:`clip_flags` says which swatches an 8-bit or 0-1 format must
clip.

The config is found by :mod:`sharprgb.ocio.locate`: ``$SHARPRGB_OCIO`` (a path, or an
``ocio://`` built-in name); the repository's ``ocio/config.ocio`` (what ``sharprgb ocio build``
writes); else the same config built in memory by :func:`sharprgb.ocio.config.build_config`.
"""

from __future__ import annotations

import numpy as np
import PyOpenColorIO as ocio

from sharprgb.errors import SharpRGBError
from sharprgb.ocio.locate import ENV_VAR, config_location, load_config

__all__ = [
    "DISPLAY",
    "VIEW",
    "ENV_VAR",
    "find_ocio_config",
    "load_ocio_config",
    "DisplayEncoder",
    "clip_flags",
]

#: The display every display-referred palette file is encoded for.
DISPLAY = "sRGB - Display"
#: Its colorimetric view: scene white 1.0 is display white, no tone mapping.
VIEW = "Un-tone-mapped"
#: Largest overshoot of [0, 1] that is float noise rather than out of gamut.
GAMUT_TOLERANCE = 1e-5


def find_ocio_config() -> str:
    """Say which config :func:`load_ocio_config` uses (see :mod:`sharprgb.ocio.locate`)."""
    return config_location()


def load_ocio_config() -> ocio.Config:
    """The project's OCIO config (see :mod:`sharprgb.ocio.locate` for where it is looked for)."""
    return load_config()


class DisplayEncoder:
    """Scene-linear values → display-encoded values through an OCIO display and view.

    Parameters
    ----------
    config
        An OCIO config; ``None`` loads the project's (:func:`load_ocio_config`).
    display, view
        The display and view; a config without that display but with a color space called
        ``display`` is used through a plain color-space conversion.

    Examples
    --------
    >>> import PyOpenColorIO as ocio
    >>> cfg = ocio.Config.CreateRaw()
    >>> DisplayEncoder(cfg, "raw", "Raw").encode(np.array([[0.5, 0.5, 0.5]]), "raw").round(3)
    array([[ 0.5,  0.5,  0.5]])
    """

    def __init__(
        self, config: ocio.Config | None = None, display: str = DISPLAY, view: str = VIEW
    ) -> None:
        self.config = config if config is not None else load_ocio_config()
        self.display = display
        self.view = view
        self._processors: dict[str, ocio.CPUProcessor] = {}

    def describe(self) -> str:
        """One line for provenance: which display, view and config."""
        name = self.config.getName() or "unnamed config"
        return f'OCIO display "{self.display}", view "{self.view}" of {name}'

    def _processor(self, source: str) -> ocio.CPUProcessor:
        if source in self._processors:
            return self._processors[source]
        config = self.config
        if config.getColorSpace(source) is None:
            raise SharpRGBError(f'the OCIO config has no color space "{source}"')
        displays = list(config.getDisplays())
        try:
            if self.display in displays:
                views = list(config.getViews(self.display))
                if self.view not in views:
                    raise SharpRGBError(
                        f'OCIO display "{self.display}" has no view "{self.view}" '
                        f"(it has {', '.join(views)})"
                    )
                transform = ocio.DisplayViewTransform(
                    src=source, display=self.display, view=self.view
                )
                processor = config.getProcessor(transform)
            elif config.getColorSpace(self.display) is not None:
                processor = config.getProcessor(source, self.display)
            else:
                raise SharpRGBError(
                    f'the OCIO config has no display "{self.display}" (it has '
                    f"{', '.join(displays)})"
                )
        except ocio.Exception as error:
            raise SharpRGBError(
                f"OCIO cannot convert {source} to {self.display}: {error}"
            ) from None
        # Lossless: the default optimisation approximates pow() (errors of a few 1e-6).
        cpu = processor.getOptimizedCPUProcessor(ocio.OPTIMIZATION_LOSSLESS)
        self._processors[source] = cpu
        return cpu

    def encode(self, values: np.ndarray, source: str) -> np.ndarray:
        """Display-encoded values of ``values`` (any leading shape, last axis 3) in ``source``.

        OCIO computes in float32; the result is returned as float64, unclipped.
        """
        values = np.asarray(values, dtype=np.float64)
        flat = np.ascontiguousarray(values.reshape(-1, 3), dtype=np.float32)
        if flat.size:
            self._processor(source).applyRGB(flat)
        return flat.astype(np.float64).reshape(values.shape)


def clip_flags(encoded: np.ndarray, tolerance: float = GAMUT_TOLERANCE) -> np.ndarray:
    """True where a display-encoded color lies outside [0, 1] and must be clipped to encode."""
    encoded = np.asarray(encoded)
    bad = (encoded < -tolerance) | (encoded > 1 + tolerance) | ~np.isfinite(encoded)
    return np.any(bad, axis=-1)
