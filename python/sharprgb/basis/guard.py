"""The generalisation guard: does a fitted basis still win on materials it never saw?

The held-out pool is every measured material sharprgb ships (ColorChecker N Ohta, BabelColor
Average, ISO 17321-1, MGF) less those that are (nearly) one of the fit's materials.  It is split
into folds (seeded); each fold's materials make their own paths under the same lights, and
every basis is scored on them.  A fit that is worse out of sample than Sharp or ACEScg (mean
ΔE2000 over all folds' paths) is flagged, and the space that wins there is recommended.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from sharprgb.basis.candidates import LABELS
from sharprgb.basis.objective import PATH_Y, ErrorSummary, path_errors, summarise
from sharprgb.basis.paths import MaterialSpectra, materials_on_grid, sample_paths
from sharprgb.datasets import dataset_names, load_materials
from sharprgb.errors import SharpRGBError
from sharprgb.illuminants import Illuminant

__all__ = [
    "DUPLICATE_RMS",
    "RIVALS",
    "shipped_materials",
    "held_out_pool",
    "HeldOut",
    "cross_validate",
    "Verdict",
    "guard_verdict",
]

#: Reflectances closer than this (RMS over 360-830 nm) to a fit material are not held out.
DUPLICATE_RMS = 0.01
#: The spaces a fitted basis must not lose to out of sample.
RIVALS: tuple[str, ...] = ("sharp", "acescg")


@lru_cache(maxsize=1)
def shipped_materials() -> MaterialSpectra:
    """Every measured material sharprgb ships, names prefixed by their dataset."""
    names, spectra = [], []
    for dataset in dataset_names():
        found = load_materials(dataset)
        for name, values in zip(found.names, found.values, strict=True):
            names.append(f"{dataset}:{name}")
            spectra.append((found.wavelengths, values))
    return materials_on_grid(names, spectra, "shipped measured materials: " + ", ".join(
        dataset_names()))


def held_out_pool(
    fitted: MaterialSpectra, pool: MaterialSpectra | None = None, rms: float = DUPLICATE_RMS
) -> MaterialSpectra:
    """``pool`` (default: :func:`shipped_materials`) less the near-duplicates of ``fitted``."""
    pool = pool or shipped_materials()
    distance = np.sqrt(np.mean(
        (pool.reflectance[:, None, :] - fitted.reflectance[None, :, :]) ** 2, axis=-1))
    keep = np.flatnonzero(distance.min(axis=1) >= rms)
    if keep.size < 2:
        raise SharpRGBError("fewer than two held-out materials left: the guard needs more")
    return pool.subset(keep, f"{pool.source} (less {len(pool) - keep.size} near the fit set)")


@dataclass(frozen=True)
class HeldOut:
    """Held-out scores: per basis, the pooled summary and each fold's mean."""

    pooled: dict[str, ErrorSummary]
    fold_means: dict[str, list[float]]
    folds: int
    materials: int

    def as_dict(self) -> dict:
        """JSON-ready."""
        return {
            "folds": self.folds,
            "materials": self.materials,
            "pooled": {k: v.as_dict() for k, v in self.pooled.items()},
            "fold_means": {k: [round(m, 9) for m in v] for k, v in self.fold_means.items()},
        }


def cross_validate(
    bases: dict[str, np.ndarray],
    pool: MaterialSpectra,
    lights: tuple[Illuminant, ...],
    folds: int = 5,
    paths_per_fold: int = 1000,
    max_bounces: int = 4,
    seed: int = 0,
    path_y: float | None = PATH_Y,
) -> HeldOut:
    """Score every basis on paths within each of ``folds`` seeded folds of ``pool``."""
    folds = max(1, min(folds, len(pool) // 2))
    order = np.random.default_rng(seed).permutation(len(pool))
    errors: dict[str, list[np.ndarray]] = {k: [] for k in bases}
    for f, members in enumerate(np.array_split(order, folds)):
        paths = sample_paths(pool.subset(members), lights, max_bounces, paths_per_fold,
                             seed + 1 + f)
        for key, matrix in bases.items():
            errors[key].append(path_errors(matrix, paths, path_y))
    return HeldOut(
        pooled={k: summarise(np.concatenate(v)) for k, v in errors.items()},
        fold_means={k: [float(np.mean(e)) for e in v] for k, v in errors.items()},
        folds=folds,
        materials=len(pool),
    )


@dataclass(frozen=True)
class Verdict:
    """What the guard concluded."""

    passed: bool
    recommended: str
    message: str


def guard_verdict(held_out: HeldOut, fitted: str = "fit", rivals=RIVALS) -> Verdict:
    """Whether ``fitted`` is no worse than each rival out of sample; the space to use.

    Examples
    --------
    >>> s = lambda m: ErrorSummary(m, 2 * m, 3 * m, 10)
    >>> h = HeldOut({"fit": s(3.0), "sharp": s(2.0), "acescg": s(2.5)}, {}, 2, 9)
    >>> v = guard_verdict(h)
    >>> v.passed, v.recommended
    (False, 'sharp')
    """
    pooled = held_out.pooled
    fit = pooled[fitted]
    losses = [r for r in rivals if r in pooled and pooled[r].mean < fit.mean]
    winner = min(pooled, key=lambda k: (pooled[k].mean, pooled[k].p98))
    means = held_out.fold_means
    lost = sum(
        1 for f, value in enumerate(means.get(fitted, []))
        if any(r in means and means[r][f] < value for r in rivals)
    )
    folds = f"; it loses {lost} of {held_out.folds} folds" if means.get(fitted) else ""
    if not losses:
        return Verdict(True, winner, (
            f"held out ({held_out.materials} materials, {held_out.folds} folds): the fitted "
            f"basis holds up (mean ΔE2000 {fit.mean:.2f}, p98 {fit.p98:.2f}; "
            + ", ".join(f"{LABELS.get(r, r)} {pooled[r].mean:.2f}" for r in rivals if r in pooled)
            + f"{folds})"))
    standard = min((k for k in pooled if k != fitted),
                   key=lambda k: (pooled[k].mean, pooled[k].p98))
    worse = ", ".join(f"{LABELS.get(r, r)} ({pooled[r].mean:.2f})" for r in losses)
    return Verdict(False, standard, (
        f"the fitted basis is WORSE out of sample than {worse}: held-out mean ΔE2000 "
        f"{fit.mean:.2f} on {held_out.materials} materials it was not fitted to{folds}; it "
        f"is tuned to the materials it was fitted to — render in "
        f"{LABELS.get(standard, standard)} instead ({pooled[standard].mean:.2f})"))
