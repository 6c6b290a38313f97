"""The lamp guard: a lamp that leaves a channel of a space near zero breaks prefiltering there.

Von Kries in a space divides every material's channel by the lamp's: when the lamp has almost
nothing in a channel (high-pressure sodium in sRGB's blue), the materials' colors in that
channel are ratios of tiny numbers, and every second bounce multiplies the error.  The measure
is the lamp's smallest channel over its largest in the space (:func:`channel_fraction`); below
:data:`CHANNEL_WARNING` the ColorChecker's two-bounce paths go wrong by tens of ΔE2000 (the
study behind it is :func:`channel_study`, tabulated in docs/spaces.md).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sharprgb.basis.constraints import light_channel_fractions, normalise_rows
from sharprgb.colorimetry import white_XYZ
from sharprgb.illuminants import Illuminant
from sharprgb.spaces import RENDERING_SPACES, ColorSpace, get_space

__all__ = [
    "CHANNEL_WARNING",
    "CHANNELS",
    "channel_fraction",
    "LampWarning",
    "lamp_warning",
    "channel_study",
]

#: Smallest channel / largest channel of a lamp below which a space is flagged for it.
CHANNEL_WARNING = 0.05
#: Channel names in order.
CHANNELS = ("red", "green", "blue")


def _matrix(space: ColorSpace | np.ndarray) -> np.ndarray:
    if isinstance(space, ColorSpace):
        return normalise_rows(space.matrix_from_XYZ_D65)
    return normalise_rows(space)


def channel_fraction(illuminant: Illuminant, space: ColorSpace | np.ndarray) -> tuple[float, int]:
    """The lamp's smallest channel over its largest in ``space``, and which channel it is.

    Examples
    --------
    >>> from sharprgb.illuminants import get_illuminant
    >>> f, channel = channel_fraction(get_illuminant("HP1"), get_space("srgb"))
    >>> f < 0.01, CHANNELS[channel]
    (True, 'blue')
    """
    fractions = light_channel_fractions(_matrix(space), white_XYZ(illuminant))
    return float(fractions.min()), int(np.argmin(fractions))


@dataclass(frozen=True)
class LampWarning:
    """A lamp that leaves a channel of a space near zero, and a space that does not."""

    illuminant: str
    space: str
    channel: str
    fraction: float
    alternative: str | None

    def line(self) -> str:
        """The one-line warning."""
        instead = (f"; render in {self.alternative} instead" if self.alternative
                   else "; no rendering space keeps every channel of it")
        amount = f"{max(self.fraction, 0.0):.3f}" if self.fraction > -5e-4 else (
            f"negative, {self.fraction:.3f}")
        return (f"{self.illuminant} leaves the {self.channel} channel of {self.space} near zero "
                f"({amount} of its largest, below {CHANNEL_WARNING:g}): prefiltered "
                f"interreflections in {self.space} go wrong by tens of ΔE{instead}")


def lamp_warning(
    illuminant: Illuminant,
    space: ColorSpace,
    alternatives: Sequence[str] = RENDERING_SPACES,
    threshold: float = CHANNEL_WARNING,
) -> LampWarning | None:
    """The warning for rendering under ``illuminant`` in ``space``, or ``None`` when safe.

    The alternative named is the first space of ``alternatives`` (the paper's Sharp first)
    in which the lamp keeps every channel above ``threshold``.

    Examples
    --------
    >>> from sharprgb.illuminants import get_illuminant
    >>> lamp_warning(get_illuminant("A"), get_space("srgb")) is None
    True
    >>> lamp_warning(get_illuminant("HP1"), get_space("srgb")).channel
    'blue'
    """
    fraction, channel = channel_fraction(illuminant, space)
    if fraction >= threshold:
        return None
    alternative = next((key for key in alternatives if key != space.key
                        and channel_fraction(illuminant, get_space(key))[0] >= threshold), None)
    return LampWarning(illuminant.name, space.key, CHANNELS[channel], fraction, alternative)


def channel_study(
    illuminants: Sequence[Illuminant],
    bases: dict[str, np.ndarray],
    materials,
    count: int = 1000,
    seed: int = 0,
) -> list[dict]:
    """Per lamp and basis: the channel fraction and the p98 ΔE2000 of two-bounce paths.

    The lamp is the only light; ``materials`` is a
    :class:`~sharprgb.basis.paths.MaterialSpectra`.
    """
    from sharprgb.basis.objective import evaluate
    from sharprgb.basis.paths import sample_paths

    rows = []
    for illuminant in illuminants:
        paths = sample_paths(materials, [illuminant], 2, count, seed, min_bounces=2)
        for key, matrix in bases.items():
            summary = evaluate(matrix, paths)
            rows.append({
                "illuminant": illuminant.name,
                "space": key,
                "fraction": channel_fraction(illuminant, matrix)[0],
                "p98": summary.p98,
                "mean": summary.mean,
            })
    return rows


def blue_leak_sweep(
    materials, additions: Sequence[float] = (0.0, 0.01, 0.04, 0.16, 0.32, 0.64, 1.0, 1.5),
    space: str = "srgb", count: int = 1000,
) -> list[dict]:
    """The threshold measurement: HP1 plus a flat short-wave (< 480 nm) component, in ``space``.

    HP1 (high-pressure sodium) has its blue channel at zero in sRGB; adding ``t`` (relative to
    the lamp's mean power) below 480 nm moves that channel off zero step by step.
    """
    from sharprgb.basis.paths import GRID
    from sharprgb.colorimetry import illuminant_on_grid
    from sharprgb.illuminants import get_illuminant

    base = illuminant_on_grid(get_illuminant("HP1"), GRID)
    base = base / base.mean()
    lamps = [Illuminant(f"HP1+{t:g}", GRID, base + t * (GRID < 480), "HP1 plus short-wave",
                        spiky=True) for t in additions]
    matrix = normalise_rows(get_space(space).matrix_from_XYZ_D65)
    return channel_study(lamps, {space: matrix}, materials, count)
