"""The paper's von Kries white balance (Eq. 2) as the config carries it: one per illuminant.

In the D65-normalised Linear Sharp RGB a von Kries adaptation in Sharp space is diagonal:
the illuminant's white, ``MATRIX_XYZ_D65_TO_SHARP @ white_XYZ(illuminant)``, is scaled to
(1, 1, 1), which is D65.  In XYZ the same map is
``sharprgb.prefilter.adaptation_matrix(illuminant, "D65", "sharp")``, the matrix the
prefilter white-balances materials with.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sharprgb.colorimetry import white_XYZ
from sharprgb.errors import SharpRGBError
from sharprgb.illuminants import Illuminant, get_illuminant
from sharprgb.ocio.definitions import ADAPTATION_ILLUMINANTS, SCENE_LINEAR
from sharprgb.ocio.files import slug
from sharprgb.prefilter import adaptation_matrix
from sharprgb.spaces import MATRIX_XYZ_D65_TO_SHARP

__all__ = ["Adaptation", "adaptation_for", "standard_adaptations"]

_UNSAFE = re.compile(r"[,:|\"\[\]{}#&*!<>]")


@dataclass(frozen=True, eq=False)
class Adaptation:
    """White balance of one illuminant's white to D65 by von Kries in Sharp space.

    Attributes
    ----------
    label
        The name the config's entries are built from (``"FL2"``, ``"Studio LED"``).
    illuminant
        The light source.
    description
        What the light is.
    white_XYZ
        The perfect reflector under the illuminant, Y = 1 (spectrally integrated, CIE 1931).

    Examples
    --------
    >>> a = adaptation_for("A")
    >>> a.look_name, (a.sharp_gains * a.white_sharp).round(12)
    ('A to D65', array([ 1.,  1.,  1.]))
    """

    label: str
    illuminant: Illuminant
    description: str
    white_XYZ: np.ndarray

    @property
    def white_sharp(self) -> np.ndarray:
        """The illuminant's white in Linear Sharp RGB (D65 = (1, 1, 1))."""
        return MATRIX_XYZ_D65_TO_SHARP @ self.white_XYZ

    @property
    def sharp_gains(self) -> np.ndarray:
        """Per-channel gains in Linear Sharp RGB: the von Kries diagonal."""
        return 1.0 / self.white_sharp

    @property
    def matrix_sharp(self) -> np.ndarray:
        """The adaptation on Linear Sharp RGB values: ``diag(sharp_gains)``."""
        return np.diag(self.sharp_gains)

    @property
    def matrix_XYZ(self) -> np.ndarray:
        """The same adaptation on XYZ values (the prefilter's matrix)."""
        return adaptation_matrix(self.illuminant, "D65", "sharp")

    @property
    def slug(self) -> str:
        """Lower-case identifier for aliases and file names (``"led_b1"``)."""
        return slug(self.label)

    @property
    def look_name(self) -> str:
        """The Look: applied in Linear Sharp RGB."""
        return f"{self.label} to D65"

    @property
    def named_transform_name(self) -> str:
        """The NamedTransform: the same diagonal on Linear Sharp RGB values."""
        return f"{self.label} to D65 - Sharp von Kries"

    @property
    def color_space_name(self) -> str:
        """The input color space: Linear Sharp RGB of a scene lit by the illuminant."""
        return f"{SCENE_LINEAR} ({self.label} scene white, adapted to D65)"


def adaptation_for(
    illuminant: str | Path | Illuminant, label: str | None = None, description: str | None = None
) -> Adaptation:
    """Return the adaptation of ``illuminant``'s white to D65.

    Parameters
    ----------
    illuminant
        A name, alias, CCT or spectrum file (see :func:`sharprgb.illuminants.get_illuminant`).
    label
        The name the config shows (default: the illuminant's own name).
    description
        What the light is (default: from the config's table, else the illuminant's).

    Raises
    ------
    SharpRGBError
        When ``label`` holds characters OCIO names cannot carry.

    Examples
    --------
    >>> adaptation_for("cool-white").color_space_name
    'Linear Sharp RGB (FL2 scene white, adapted to D65)'
    """
    light = get_illuminant(illuminant)
    label = (label or light.name).strip()
    if not label or _UNSAFE.search(label):
        raise SharpRGBError(
            f'adaptation name "{label}" must be non-empty and free of , : | " [ ] {{ }} '
            "# & * ! < >"
        )
    if description is None and light.name in ADAPTATION_ILLUMINANTS:
        description = ADAPTATION_ILLUMINANTS[light.name]
    elif description is None:
        source = Path(str(illuminant))
        measured = f" measured in {source.name}" if source.is_file() else ""
        description = f'the light "{label}"{measured}'
    return Adaptation(label, light, description, white_XYZ(light))


def standard_adaptations() -> tuple[Adaptation, ...]:
    """The adaptations the shipped config carries, in its order."""
    return tuple(adaptation_for(name) for name in ADAPTATION_ILLUMINANTS)
