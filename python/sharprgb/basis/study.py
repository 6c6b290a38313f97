"""One study of a scene's materials and lamps: every basis scored in and out of sample.

:func:`basis_study` samples the scene's paths, scores the standard candidates (and a fitted
basis, when given) on them and on the held-out materials, applies the guard and the lamp
check, and says which space to render in.  :func:`fit_document` is what ``basis fit`` writes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import colour
import numpy as np

from sharprgb.basis.candidates import LABELS, standard_bases
from sharprgb.basis.constraints import condition_number
from sharprgb.basis.fit import FitResult, FitSettings
from sharprgb.basis.guard import HeldOut, Verdict, cross_validate, guard_verdict, held_out_pool
from sharprgb.basis.lamps import CHANNEL_WARNING, CHANNELS, LampWarning, channel_fraction
from sharprgb.basis.objective import PATH_Y, ErrorSummary, evaluate
from sharprgb.basis.paths import MaterialSpectra, PathSet, sample_paths
from sharprgb.basis.space import FIT_FORMAT
from sharprgb.illuminants import Illuminant

__all__ = ["StudySettings", "BasisStudy", "basis_study", "recommend", "fit_document"]


@dataclass(frozen=True)
class StudySettings:
    """How many paths, how deep, which seed, how many held-out folds."""

    max_bounces: int = 4
    min_bounces: int = 1
    count: int = 2000
    seed: int = 0
    folds: int = 5
    paths_per_fold: int = 1000
    path_y: float | None = PATH_Y

    def as_dict(self) -> dict:
        """JSON-ready."""
        return {
            "bounces": [self.min_bounces, self.max_bounces],
            "count": self.count,
            "seed": self.seed,
            "folds": self.folds,
            "paths_per_fold": self.paths_per_fold,
            "path_y": self.path_y,
        }


@dataclass(frozen=True)
class BasisStudy:
    """Scores of every basis, the guard's verdict, the lamp warnings and the advice."""

    bases: dict[str, np.ndarray]
    in_sample: dict[str, ErrorSummary]
    held_out: HeldOut | None
    verdict: Verdict | None
    lamp_warnings: list[str]
    recommended: str
    recommendation: str
    lights: tuple[str, ...]
    materials: tuple[str, ...]
    settings: StudySettings = field(default_factory=StudySettings)


def _lamp_lines(lights: tuple[Illuminant, ...], bases: dict[str, np.ndarray]) -> list[str]:
    lines = []
    for light in lights:
        fractions = {k: channel_fraction(light, m) for k, m in bases.items()}
        safe = [k for k, (f, _) in fractions.items() if f >= CHANNEL_WARNING]
        for key, (fraction, channel) in fractions.items():
            if fraction < CHANNEL_WARNING:
                best = next((k for k in ("sharp", *bases) if k in safe), None)
                lines.append(LampWarning(light.name, LABELS.get(key, key), CHANNELS[channel],
                                         fraction, LABELS.get(best, best)).line())
    return lines


def recommend(
    in_sample: dict[str, ErrorSummary], verdict: Verdict | None, lamp_bad: set[str]
) -> tuple[str, str]:
    """The space to render in and the one-line reason.

    The lowest in-sample mean ΔE2000 wins, among the bases no lamp breaks; a fitted basis
    qualifies only if the guard passed it.
    """
    allowed = {k: v for k, v in in_sample.items() if k not in lamp_bad}
    if verdict is not None and not verdict.passed:
        allowed.pop("fit", None)
    allowed = allowed or dict(in_sample)
    best = min(allowed, key=lambda k: (allowed[k].mean, allowed[k].p98))
    s = allowed[best]
    reason = f"mean ΔE2000 {s.mean:.2f}, p98 {s.p98:.2f} on this scene's paths"
    if "sharp" in in_sample and best != "sharp":
        reason += f" (Sharp {in_sample['sharp'].mean:.2f} / {in_sample['sharp'].p98:.2f})"
    if verdict is not None and not verdict.passed:
        reason += "; the fitted basis failed the held-out guard"
    return best, f"recommendation: render in {LABELS.get(best, best)} — {reason}"


def basis_study(
    materials: MaterialSpectra,
    lights: tuple[Illuminant, ...],
    fitted: np.ndarray | None = None,
    settings: StudySettings | None = None,
    held_out: bool = True,
    paths: PathSet | None = None,
) -> BasisStudy:
    """Score the standard bases (and ``fitted``) on the scene and on held-out materials."""
    settings = settings or StudySettings()
    paths = paths or sample_paths(materials, lights, settings.max_bounces, settings.count,
                                  settings.seed, settings.min_bounces)
    bases = standard_bases()
    if fitted is not None:
        bases["fit"] = np.asarray(fitted, dtype=np.float64)
    in_sample = {k: evaluate(m, paths, settings.path_y) for k, m in bases.items()}
    scores = verdict = None
    if held_out:
        pool = held_out_pool(materials)
        scores = cross_validate(bases, pool, lights, settings.folds, settings.paths_per_fold,
                                settings.max_bounces, settings.seed, settings.path_y)
        if fitted is not None:
            verdict = guard_verdict(scores)
    lamp_lines = _lamp_lines(lights, bases)
    lamp_bad = {k for k, m in bases.items()
                if any(channel_fraction(light, m)[0] < CHANNEL_WARNING for light in lights)}
    best, line = recommend(in_sample, verdict, lamp_bad)
    return BasisStudy(bases, in_sample, scores, verdict, lamp_lines, best, line,
                      tuple(light.name for light in lights), materials.names, settings)


def fit_document(
    name: str,
    result: FitResult,
    study: BasisStudy,
    fit_settings: FitSettings,
    source: str,
) -> dict:
    """The JSON a fit file holds: the matrix, how it was fitted, and the study's numbers."""
    matrix = result.matrix
    columns = np.linalg.inv(matrix).T
    primaries = columns[:, :2] / columns.sum(axis=1, keepdims=True)
    return {
        "format": FIT_FORMAT,
        "version": 1,
        "name": name,
        "description": "XYZ (D65, Y = 1) to a rendering basis with D65 at (1, 1, 1); render "
                       "with von Kries in the basis itself (--cat space).",
        "matrix_from_XYZ_D65": [[round(float(v), 12) for v in row] for row in matrix],
        "primaries_xy": [[round(float(v), 9) for v in row] for row in primaries],
        "primaries_uv": [[round(float(v), 9) for v in row]
                         for row in colour.xy_to_Luv_uv(primaries)],
        "white_xy": [0.3127, 0.329],
        "condition_number": round(condition_number(matrix), 9),
        "fit": {
            "materials": list(study.materials),
            "material_source": source,
            "lights": list(study.lights),
            **study.settings.as_dict(),
            **fit_settings.as_dict(),
            "objective": round(result.objective, 9),
            "start": result.start,
            "optimiser": f"scipy SLSQP: {result.message} ({result.iterations} iterations)",
        },
        "in_sample": {k: v.as_dict() for k, v in study.in_sample.items()},
        "held_out": study.held_out.as_dict() if study.held_out else None,
        "guard": None if study.verdict is None else {
            "passed": study.verdict.passed,
            "recommended": study.verdict.recommended,
            "message": study.verdict.message,
        },
        "lamp_warnings": study.lamp_warnings,
        "recommendation": study.recommendation,
    }
