"""Color inconstancy: how far each swatch moves between lamps, for a viewer adapted to each lamp.

A viewer in a room lit by lamp L adapts to L's white.  So the swatch's appearance under L is
its spectral XYZ under L (white Y = 1) taken by the palette's von Kries transform (Sharp by
default, ``cat``) from L's white to the display white, then CIELAB relative to the display
white.  The *color inconstancy* of a swatch for lamp L is the CIEDE2000 difference between that
and its appearance under the reference lamp.  A perfect von Kries material (a grey) scores 0;
a paint whose spectrum crosses the lamps' spikes scores high.

For pairs of swatches (``pairs``, "standard, sample") the CIE special metamerism index for a
change in illuminant (CIE 15:2004, ISO 18314-4) is given per test lamp: the CIEDE2000
difference between standard and sample under the test lamp, after the additive CIELAB
correction for their mismatch under the reference lamp,
``M_t = ΔE00(Lab_std,t, Lab_spl,t − (Lab_spl,r − Lab_std,r))`` — colour-science's
:func:`colour.difference.Lab_to_metamerism_index` (``correction="Additive"``, ISO 18314-4's
recommendation), with the same adapted CIELAB as above.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import colour
import numpy as np

from sharprgb.colorimetry import display_white_XYZ, observer_name
from sharprgb.errors import SharpRGBError, UnknownNameError, closest_names
from sharprgb.illuminants import Illuminant, get_illuminant
from sharprgb.palette.materials import MaterialSet
from sharprgb.prefilter import Prefilter, get_cat

__all__ = ["MetamerismPair", "InconstancyReport", "compute_inconstancy", "parse_pair"]


@dataclass(frozen=True)
class MetamerismPair:
    """The special metamerism index of one pair for each test lamp.

    Attributes
    ----------
    standard, sample
        The two swatch names.
    reference_delta_e
        Their CIEDE2000 difference under the reference lamp (0 for a perfect metameric match).
    index
        (lamps,) the metamerism index M_t under each test lamp.
    """

    standard: str
    sample: str
    reference_delta_e: float
    index: np.ndarray


@dataclass(frozen=True, eq=False)
class InconstancyReport:
    """Per-swatch color inconstancy between a reference lamp and test lamps.

    Attributes
    ----------
    names
        Swatch names, in input order.
    kinds
        Their material kinds (``measured``, ``metal``, ``rgb``).
    reference, lamps
        The reference lamp and the test lamps (the reference not among them).
    display_white, cat, observer
        The adaptation settings.
    XYZ
        (1 + lamps, n, 3) adapted XYZ (display white Y = 1); index 0 is the reference lamp.
    Lab
        (1 + lamps, n, 3) CIELAB of ``XYZ`` relative to the display white.
    delta_e
        (n, lamps) CIEDE2000 from the reference appearance; NaN for swatches without a
        spectrum (pass-through RGB), which cannot change by construction.
    pairs
        The metamerism indices asked for.
    inputs
        Where the materials came from (:meth:`MaterialInput.as_dict` of each input).
    """

    names: tuple[str, ...]
    kinds: tuple[str, ...]
    reference: Illuminant
    lamps: tuple[Illuminant, ...]
    display_white: str
    cat: str
    observer: str
    XYZ: np.ndarray
    Lab: np.ndarray
    delta_e: np.ndarray
    pairs: tuple[MetamerismPair, ...] = ()
    inputs: tuple[dict, ...] = ()

    @property
    def worst(self) -> np.ndarray:
        """(n,) each swatch's largest ΔE2000 over the test lamps (NaN without a spectrum)."""
        finite = np.where(np.isfinite(self.delta_e), self.delta_e, -np.inf)
        out = finite.max(axis=1)
        return np.where(np.isfinite(out), out, np.nan)

    def order(self) -> np.ndarray:
        """Swatch indices worst-first (by largest ΔE2000; ties in input order; NaN last)."""
        worst = self.worst
        key = np.where(np.isfinite(worst), -worst, np.inf)
        return np.argsort(key, kind="stable")

    def rows(self) -> list[dict]:
        """One JSON-ready row per swatch, worst-first."""
        rows = []
        for i in self.order():
            values = self.delta_e[i]
            finite = bool(np.any(np.isfinite(values)))
            worst_lamp = self.lamps[int(np.nanargmax(values))].name if finite else None
            rows.append(
                {
                    "name": self.names[i],
                    "kind": self.kinds[i],
                    "max_delta_e2000": _number(self.worst[i]),
                    "worst_lamp": worst_lamp,
                    "delta_e2000": {
                        lamp.name: _number(values[j]) for j, lamp in enumerate(self.lamps)
                    },
                    "Lab": {
                        lamp.name: [float(v) for v in self.Lab[j, i]]
                        for j, lamp in enumerate((self.reference, *self.lamps))
                    },
                }
            )
        return rows


def _number(value: float) -> float | None:
    value = float(value)
    return value if np.isfinite(value) else None


def parse_pair(text: str) -> tuple[str, str]:
    """``"standard,sample"`` → the two names (a name may not contain a comma).

    Examples
    --------
    >>> parse_pair("dark skin, light skin")
    ('dark skin', 'light skin')
    """
    parts = [part.strip() for part in str(text).split(",")]
    if len(parts) != 2 or not all(parts):
        raise SharpRGBError(f'--pair wants two swatch names "standard,sample", not "{text}"')
    return parts[0], parts[1]


def _appearance(
    materials: MaterialSet, lamp: Illuminant, display_white: str, cat: str, observer: str
) -> np.ndarray:
    XYZ = np.full((len(materials), 3), np.nan)
    for wavelengths, indices, values in materials.spectral_groups():
        prefilter = Prefilter.build(wavelengths, lamp, "sharp", display_white, cat, observer)
        XYZ[indices] = prefilter.display_xyz(values)
    return XYZ


def compute_inconstancy(
    materials: MaterialSet,
    illuminants: Sequence[str | Illuminant],
    reference: str | Illuminant | None = None,
    pairs: Sequence[tuple[str, str]] = (),
    display_white: str = "D65",
    cat: str = "sharp",
    observer: str = "1931",
) -> InconstancyReport:
    """Each swatch's color inconstancy between ``reference`` and every other lamp.

    Parameters
    ----------
    materials
        The swatches.
    illuminants
        The lamps; the first is the reference unless ``reference`` is given.
    reference
        The reference lamp (added in front when not among ``illuminants``).
    pairs
        ``(standard, sample)`` swatch names for the special metamerism index.
    display_white, cat, observer
        As for palettes: the white every lamp's appearance is adapted to, the CAT, the observer.

    Examples
    --------
    >>> from sharprgb.palette.materials import gather_materials
    >>> report = compute_inconstancy(gather_materials(["colorchecker"]), ["A", "FL2"])
    >>> report.names[report.order()[0]], round(float(report.worst.max()), 1)
    ('orange', 9.1)
    """
    lamps = [get_illuminant(i) for i in illuminants]
    reference = get_illuminant(reference) if reference is not None else (
        lamps[0] if lamps else None
    )
    if reference is None:
        raise SharpRGBError("the inconstancy report needs lamps: --illuminant A --illuminant FL2")
    tests = []
    for lamp in lamps:
        if lamp.name != reference.name and lamp.name not in [t.name for t in tests]:
            tests.append(lamp)
    if not tests:
        raise SharpRGBError(
            f"the inconstancy report compares lamps with the reference {reference.name}: give "
            "at least one other --illuminant"
        )
    get_cat(cat)
    white = display_white_XYZ(display_white, observer)
    white_xy = colour.XYZ_to_xy(white)
    XYZ = np.array(
        [_appearance(materials, lamp, display_white, cat, observer) for lamp in (reference, *tests)]
    )
    Lab = colour.XYZ_to_Lab(XYZ, white_xy)
    delta_e = np.stack(
        [colour.delta_E(Lab[0], Lab[k], method="CIE 2000") for k in range(1, len(tests) + 1)],
        axis=-1,
    )
    names = materials.names
    found = []
    for standard, sample in pairs:
        indices = []
        for name in (standard, sample):
            if name not in names:
                raise UnknownNameError("swatch", name, closest_names(name, list(names)))
            index = names.index(name)
            if not np.all(np.isfinite(Lab[0, index])):
                raise SharpRGBError(
                    f'swatch "{name}" has no spectrum (pass-through RGB): it has no metamerism'
                )
            indices.append(index)
        std, spl = indices
        index = colour.difference.Lab_to_metamerism_index(
            Lab[1:, spl], Lab[1:, std], Lab[0, spl], Lab[0, std],
            correction="Additive", method="CIE 2000",
        )
        reference_delta = float(colour.delta_E(Lab[0, std], Lab[0, spl], method="CIE 2000"))
        found.append(MetamerismPair(standard, sample, reference_delta, np.atleast_1d(index)))
    return InconstancyReport(
        names,
        tuple(m.kind for m in materials.materials),
        reference,
        tuple(tests),
        display_white,
        cat,
        observer_name(observer),
        XYZ,
        Lab,
        delta_e,
        tuple(found),
        tuple(i.as_dict() for i in materials.inputs),
    )
