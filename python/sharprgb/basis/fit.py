"""The scene-optimal basis: minimise expected path ΔE2000 under the usability constraints.

The objective is the mean ΔE2000 of the sampled paths (:func:`~sharprgb.basis.objective.
path_errors`) plus ``λ ‖B − B_sharp‖²``; the six parameters move each row of the basis in the
plane orthogonal to D65 (:mod:`~sharprgb.basis.constraints`).  scipy's SLSQP imposes the
condition-number and light-channel constraints, started from every standard candidate that
satisfies them; the best end point wins.  Nothing is random but the paths, drawn from a seed,
so a fit is reproducible to rounding.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.optimize import minimize

from sharprgb.basis.constraints import (
    CONDITION_MAX,
    LIGHT_CHANNEL_FLOOR,
    REGULARISATION,
    basis_from_parameters,
    condition_number,
    light_channel_fractions,
    normalise_rows,
    parameters_from_basis,
    violations,
)
from sharprgb.basis.objective import PATH_Y, path_errors
from sharprgb.basis.paths import PathSet
from sharprgb.basis.space import FIT_FORMAT
from sharprgb.io_utils import atomic_write
from sharprgb.spaces import MATRIX_XYZ_D65_TO_SHARP

__all__ = ["FitSettings", "FitResult", "fit_basis", "FIT_FORMAT", "write_fit_document"]

@dataclass(frozen=True)
class FitSettings:
    """The documented knobs of a fit (defaults in :mod:`~sharprgb.basis.constraints`)."""

    regularisation: float = REGULARISATION
    condition_max: float = CONDITION_MAX
    light_floor: float = LIGHT_CHANNEL_FLOOR
    path_y: float | None = PATH_Y
    max_iterations: int = 200

    def as_dict(self) -> dict:
        """JSON-ready."""
        return {
            "regulariser": "lambda * ||B - B_sharp||_F^2 (rows normalised to D65)",
            "regularisation": self.regularisation,
            "condition_max": self.condition_max,
            "light_floor": self.light_floor,
            "path_y": self.path_y,
        }


@dataclass(frozen=True)
class FitResult:
    """A fitted basis and how the optimiser got there."""

    matrix: np.ndarray
    objective: float
    mean_delta_e: float
    start: str
    message: str
    iterations: int
    starts: dict[str, float] = field(default_factory=dict)


def _objective(parameters, paths, settings) -> float:
    matrix = basis_from_parameters(parameters)
    regulariser = settings.regularisation * float(
        np.sum((matrix - normalise_rows(MATRIX_XYZ_D65_TO_SHARP)) ** 2)
    )
    return float(np.mean(path_errors(matrix, paths, settings.path_y))) + regulariser


def _constraints(paths: PathSet, settings: FitSettings) -> list[dict]:
    def conditioning(parameters):
        return np.array([settings.condition_max - condition_number(
            basis_from_parameters(parameters))])

    def lights(parameters):
        fractions = light_channel_fractions(basis_from_parameters(parameters), paths.light_XYZ)
        return fractions.reshape(-1) - settings.light_floor

    return [{"type": "ineq", "fun": conditioning}, {"type": "ineq", "fun": lights}]


def fit_basis(
    paths: PathSet,
    settings: FitSettings | None = None,
    starts: dict[str, np.ndarray] | None = None,
) -> FitResult:
    """Fit the basis that renders ``paths`` best under the constraints.

    Parameters
    ----------
    paths
        The sampled paths (materials, lights, seed) to fit.
    settings
        Regularisation and constraint bounds.
    starts
        Name → basis to start SLSQP from (default: Sharp only); starts that break a
        constraint are skipped.

    Returns
    -------
    FitResult
        The best end point over the starts.
    """
    settings = settings or FitSettings()
    starts = starts or {"sharp": MATRIX_XYZ_D65_TO_SHARP}
    best: FitResult | None = None
    tried: dict[str, float] = {}
    for name, start in starts.items():
        if violations(start, paths.light_XYZ, settings.condition_max, settings.light_floor):
            continue
        result = minimize(
            _objective,
            parameters_from_basis(start),
            args=(paths, settings),
            method="SLSQP",
            constraints=_constraints(paths, settings),
            options={"maxiter": settings.max_iterations, "ftol": 1e-9},
        )
        matrix = basis_from_parameters(result.x)
        if violations(matrix, paths.light_XYZ, settings.condition_max, settings.light_floor):
            continue
        value = float(result.fun)
        tried[name] = value
        if best is None or value < best.objective - 1e-12:
            best = FitResult(
                matrix=matrix,
                objective=value,
                mean_delta_e=float(np.mean(path_errors(matrix, paths, settings.path_y))),
                start=name,
                message=str(result.message),
                iterations=int(result.nit),
            )
    if best is None:  # Sharp itself breaks a constraint (e.g. a lamp with a dead channel)
        matrix = normalise_rows(MATRIX_XYZ_D65_TO_SHARP)
        best = FitResult(matrix, _objective(np.zeros(6), paths, settings),
                         float(np.mean(path_errors(matrix, paths, settings.path_y))),
                         "sharp", "no start satisfies the constraints: Sharp kept", 0)
    return FitResult(best.matrix, best.objective, best.mean_delta_e, best.start, best.message,
                     best.iterations, tried)


def write_fit_document(document: dict, path: str | Path) -> Path:
    """Write a fit document as JSON atomically; return the path."""
    text = json.dumps(document, indent=2, ensure_ascii=False, allow_nan=False) + "\n"
    with atomic_write(path) as handle:
        handle.write(text)
    return Path(path)
