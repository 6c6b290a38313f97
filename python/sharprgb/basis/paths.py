"""Interreflection paths: materials on one spectral grid, sampled paths and their exact XYZ.

A path that leaves light ``L`` and bounces off materials ``m1 … mk`` before reaching the eye
carries the spectrum ``I_L(λ) · ρ_m1(λ) ⋯ ρ_mk(λ)`` (diffuse geometry factors are spectrally
flat and cancel in a color comparison).  Its exact color is the XYZ of that product; an RGB
renderer computes instead the per-channel product of the materials' prefiltered colors and the
light's color.  Products are formed on the 1 nm integration grid, where every reflectance is
brought first (Sprague, constant ends: the same operator the prefilter uses).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sharprgb.colorimetry import (
    INTEGRATION_WAVELENGTHS,
    resampling_matrix,
    tristimulus_weights,
    white_XYZ,
)
from sharprgb.errors import SharpRGBError
from sharprgb.illuminants import Illuminant

__all__ = [
    "GRID",
    "MaterialSpectra",
    "materials_on_grid",
    "PathSet",
    "sample_paths",
    "path_products",
    "path_set",
    "checked_request",
    "draw_uniform",
    "material_indices",
]

#: The grid products of reflectances are formed on.
GRID = INTEGRATION_WAVELENGTHS


@dataclass(frozen=True, eq=False)
class MaterialSpectra:
    """Named reflectances on :data:`GRID`.

    Attributes
    ----------
    names
        One name per material.
    reflectance
        Shape (materials, len(GRID)).
    source
        Where they came from (for reports).
    """

    names: tuple[str, ...]
    reflectance: np.ndarray
    source: str = ""

    def __len__(self) -> int:
        return len(self.names)

    def subset(self, indices: Sequence[int], source: str | None = None) -> MaterialSpectra:
        """The materials at ``indices``, in that order."""
        indices = list(indices)
        return MaterialSpectra(
            tuple(self.names[i] for i in indices),
            self.reflectance[indices],
            self.source if source is None else source,
        )


def materials_on_grid(
    names: Sequence[str],
    spectra: Sequence[tuple[np.ndarray, np.ndarray]],
    source: str = "",
) -> MaterialSpectra:
    """Bring reflectances ``(wavelengths, values)`` onto :data:`GRID`.

    Examples
    --------
    >>> wl = np.arange(380.0, 781.0, 10.0)
    >>> m = materials_on_grid(["grey"], [(wl, np.full(wl.size, 0.5))])
    >>> m.reflectance.shape, round(float(m.reflectance.min()), 9)
    ((1, 471), 0.5)
    """
    if not names:
        raise SharpRGBError("no spectral materials given: the path model needs reflectances")
    rows = []
    for wavelengths, values in spectra:
        matrix = resampling_matrix(np.asarray(wavelengths, dtype=np.float64), GRID)
        rows.append(matrix @ np.asarray(values, dtype=np.float64))
    return MaterialSpectra(tuple(names), np.array(rows), source)


@dataclass(frozen=True, eq=False)
class PathSet:
    """Sampled interreflection paths with everything the objective needs precomputed.

    Attributes
    ----------
    materials
        The materials the paths bounce off.
    lights
        The lights, dominant first; materials are prefiltered for the dominant one.
    indices
        (paths, max_bounces) material indices, ``-1`` past the path's last bounce.
    light_index
        (paths,) which light each path leaves.
    reference_XYZ
        (paths, 3) exact XYZ of each spectral product, every light at unit luminance.
    material_XYZ
        (materials, 3) XYZ of each material under the dominant light (white Y = 1).
    light_XYZ
        (lights, 3) XYZ of each light's white (Y = 1).
    seed
        The seed the paths were drawn with.
    """

    materials: MaterialSpectra
    lights: tuple[Illuminant, ...]
    indices: np.ndarray
    light_index: np.ndarray
    reference_XYZ: np.ndarray
    material_XYZ: np.ndarray
    light_XYZ: np.ndarray
    seed: int

    def __len__(self) -> int:
        return int(self.indices.shape[0])

    @property
    def bounces(self) -> np.ndarray:
        """(paths,) number of reflections of each path."""
        return (self.indices >= 0).sum(axis=1)


def path_products(reflectance: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Spectral products ``∏ ρ`` of each path, (paths, bands); ``-1`` indices are skipped."""
    padded = np.vstack([reflectance, np.ones((1, reflectance.shape[1]))])
    return np.prod(padded[np.where(indices < 0, len(reflectance), indices)], axis=1)


def sample_paths(
    materials: MaterialSpectra,
    lights: Sequence[Illuminant],
    max_bounces: int = 4,
    count: int = 2000,
    seed: int = 0,
    min_bounces: int = 1,
) -> PathSet:
    """Draw ``count`` paths: a light, a number of bounces and the materials, all uniformly.

    Parameters
    ----------
    materials
        Where the bounces land (drawn with replacement).
    lights
        Dominant light first, then secondary ones; each path leaves one of them.
    max_bounces, min_bounces
        Reflections per path (1-4 in the study).
    count
        Number of paths.
    seed
        Seed of :func:`numpy.random.default_rng`: the same seed gives the same paths.

    Examples
    --------
    >>> from sharprgb.illuminants import get_illuminant
    >>> wl = np.arange(380.0, 781.0, 10.0)
    >>> m = materials_on_grid(["a", "b"], [(wl, np.full(wl.size, 0.5)), (wl, wl / 800)])
    >>> paths = sample_paths(m, [get_illuminant("A")], count=8, seed=1)
    >>> len(paths), int(paths.bounces.max()) <= 4
    (8, True)
    """
    lights = checked_request(lights, min_bounces, max_bounces, count)
    rng = np.random.default_rng(seed)
    light_index, bounces, drawn = draw_uniform(rng, len(lights), len(materials), count,
                                               min_bounces, max_bounces)
    return path_set(materials, lights, material_indices(drawn, bounces), light_index, seed)


def checked_request(lights: Sequence[Illuminant], min_bounces: int, max_bounces: int,
                    count: int) -> tuple[Illuminant, ...]:
    """``lights`` as a tuple, after checking the bounce range, the count and the lights."""
    if not 1 <= min_bounces <= max_bounces <= 8:
        raise SharpRGBError(f"--paths wants bounces within 1-8, not {min_bounces}-{max_bounces}")
    if count < 1:
        raise SharpRGBError(f"the path count must be positive, not {count}")
    lights = tuple(lights)
    if not lights:
        raise SharpRGBError("the path model needs at least one light (the dominant one)")
    return lights


def draw_uniform(rng: np.random.Generator, lights: int, materials: int, count: int,
                 min_bounces: int, max_bounces: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``count`` uniform draws: light index, bounce count and (count, max_bounces) materials."""
    light_index = rng.integers(0, lights, size=count)
    bounces = rng.integers(min_bounces, max_bounces + 1, size=count)
    drawn = rng.integers(0, materials, size=(count, max_bounces))
    return light_index, bounces, drawn


def material_indices(drawn: np.ndarray, bounces: np.ndarray) -> np.ndarray:
    """``drawn`` with ``-1`` past each path's last bounce."""
    return np.where(np.arange(drawn.shape[1])[None, :] < bounces[:, None], drawn, -1)


def path_set(materials: MaterialSpectra, lights: tuple[Illuminant, ...], indices: np.ndarray,
             light_index: np.ndarray, seed: int) -> PathSet:
    """The :class:`PathSet` of chosen paths: their exact XYZ and the lights' and materials'."""
    products = path_products(materials.reflectance, indices)
    weights = np.array([tristimulus_weights(light, GRID) for light in lights])
    reference = np.zeros((len(indices), 3))
    for i, light_weights in enumerate(weights):
        reference[light_index == i] = products[light_index == i] @ light_weights
    return PathSet(
        materials=materials,
        lights=lights,
        indices=indices,
        light_index=light_index,
        reference_XYZ=reference,
        material_XYZ=materials.reflectance @ weights[0],
        light_XYZ=np.array([white_XYZ(light) for light in lights]),
        seed=seed,
    )
