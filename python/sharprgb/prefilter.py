"""Spectral prefiltering (the paper's Eq. 1 and 2): reflectances → rendering-space colors.

A material's color for an RGB renderer is its XYZ under the scene's dominant illuminant,
white-balanced by a von Kries transform in Sharp space to the display white, then expressed in
the rendering space.  Everything from the reflectance samples to the rendering-space triple is
linear, so a :class:`Prefilter` is one (bands × 3) matrix: direct lighting under the dominant
illuminant is then exact in every space, at the cost of a matrix product.

Methods
-------
``prefiltered``
    Materials as above; dominant lights white, other lights relative to the dominant (their
    XYZ taken through the same white balance, then divided per channel by the dominant's).
    In the ``xyz`` space materials are XYZ_m / XYZ_w per channel, lights keep their XYZ, and
    the von Kries step is applied after rendering (the paper's XYZ method).
``naive``
    Materials as if under an equal-energy illuminant, normalised so the perfect reflector is
    (1, 1, 1); lights carry their own color relative to E; the image is white-balanced after
    rendering.
"""

from __future__ import annotations

from dataclasses import dataclass

import colour
import numpy as np
from colour.adaptation import CAT_BRADFORD, CAT_CAT02, CAT_CAT16, CAT_SHARP

from sharprgb.colorimetry import (
    display_white_XYZ,
    observer_name,
    tristimulus_weights,
    white_XYZ,
)
from sharprgb.errors import UnknownNameError, closest_names
from sharprgb.illuminants import Illuminant, get_illuminant
from sharprgb.spaces import ColorSpace, get_space, matrix_adaptation

__all__ = [
    "ADAPT_IN_SPACE",
    "CATS",
    "get_cat",
    "adaptation_matrix",
    "Prefilter",
    "prefilter_reflectances",
    "light_colors",
    "light_group_transform",
    "naive_reflectance_colors",
    "naive_light_color",
    "display_matrix",
    "gamut_flags",
    "delta_E_naive",
]

#: Chromatic-adaptation (cone) matrices by name; ``sharp`` is the paper's and the default.
CATS: dict[str, np.ndarray] = {
    "sharp": CAT_SHARP,
    "bradford": CAT_BRADFORD,
    "cat02": CAT_CAT02,
    "cat16": CAT_CAT16,
}


#: The ``cat`` that white-balances in the rendering space's own primaries (a diagonal scaling
#: of that space's RGB), instead of in a fixed cone space.
ADAPT_IN_SPACE = "space"


def get_cat(name: str, space: str | ColorSpace | None = None) -> np.ndarray:
    """Return the cone matrix of chromatic-adaptation transform ``name`` (case-insensitive).

    ``name="space"`` (:data:`ADAPT_IN_SPACE`) is von Kries in the primaries of ``space``: its
    XYZ → RGB matrix (the identity for ``xyz``), so the white balance is a diagonal scaling of
    the rendering space's own channels.

    Examples
    --------
    >>> bool(np.allclose(get_cat("space", "xyz"), np.eye(3)))
    True
    """
    key = name.strip().lower().replace(" ", "")
    if key == ADAPT_IN_SPACE:
        if space is None:
            raise UnknownNameError("chromatic adaptation", name, list(CATS))
        space_ = space if isinstance(space, ColorSpace) else get_space(space)
        if space_.key == "xyz":
            return np.eye(3)
        return space_.matrix_from_XYZ_D65
    if key not in CATS:
        raise UnknownNameError(
            "chromatic adaptation", name, closest_names(name, [*CATS, ADAPT_IN_SPACE])
        )
    return CATS[key]


def adaptation_matrix(
    illuminant: str | Illuminant,
    display_white: str | Illuminant = "D65",
    cat: str = "sharp",
    observer: str = "1931",
    space: str | ColorSpace | None = None,
) -> np.ndarray:
    """Von Kries matrix taking XYZ under ``illuminant`` to XYZ at ``display_white`` (Eq. 2).

    ``space`` is needed only for ``cat="space"`` (von Kries in that space's primaries).

    Examples
    --------
    >>> from sharprgb.colorimetry import white_XYZ
    >>> M = adaptation_matrix("A")
    >>> (M @ white_XYZ("A")).round(4)
    array([ 0.9505,  1.    ,  1.0891])
    """
    return matrix_adaptation(
        white_XYZ(illuminant, observer), display_white_XYZ(display_white, observer),
        get_cat(cat, space),
    )


@dataclass(frozen=True, eq=False)
class Prefilter:
    """The linear map from reflectance samples to rendering-space colors under one illuminant.

    Build it once with :meth:`build`, then :meth:`apply` it to arrays of any leading shape.

    Attributes
    ----------
    wavelengths
        The sample wavelengths the reflectances come on.
    illuminant
        The dominant illuminant.
    space
        The rendering space.
    display_white, cat, observer
        As given to :meth:`build`.
    xyz_weights
        (bands, 3): reflectance → XYZ under the illuminant, white Y = 1 (Eq. 1).
    adaptation
        (3, 3): von Kries from the illuminant's white to the display white.
    matrix
        (bands, 3): reflectance → rendering-space color.
    """

    wavelengths: np.ndarray
    illuminant: Illuminant
    space: ColorSpace
    display_white: str
    cat: str
    observer: str
    xyz_weights: np.ndarray
    adaptation: np.ndarray
    matrix: np.ndarray

    @classmethod
    def build(
        cls,
        wavelengths: np.ndarray,
        illuminant: str | Illuminant,
        space: str | ColorSpace = "sharp",
        display_white: str = "D65",
        cat: str = "sharp",
        observer: str = "1931",
    ) -> Prefilter:
        """Assemble the prefilter for reflectances sampled at ``wavelengths``."""
        illuminant = get_illuminant(illuminant)
        space = space if isinstance(space, ColorSpace) else get_space(space)
        observer = observer_name(observer)
        wavelengths = np.asarray(wavelengths, dtype=np.float64)
        weights = tristimulus_weights(illuminant, wavelengths, observer)
        adaptation = adaptation_matrix(illuminant, display_white, cat, observer, space)
        if space.key == "xyz":
            matrix = weights / white_XYZ(illuminant, observer)
        else:
            matrix = weights @ (space.matrix_from_XYZ_D65 @ adaptation).T
        return cls(
            wavelengths,
            illuminant,
            space,
            display_white,
            cat,
            observer,
            weights,
            adaptation,
            np.ascontiguousarray(matrix),
        )

    def apply(self, reflectances: np.ndarray) -> np.ndarray:
        """Rendering-space colors of ``reflectances`` (shape (..., bands)) → (..., 3)."""
        return np.asarray(reflectances, dtype=np.float64) @ self.matrix

    def xyz(self, reflectances: np.ndarray) -> np.ndarray:
        """Unadapted XYZ under the illuminant (white Y = 1) of ``reflectances``."""
        return np.asarray(reflectances, dtype=np.float64) @ self.xyz_weights

    def display_xyz(self, reflectances: np.ndarray) -> np.ndarray:
        """The reference: spectral XYZ adapted to the display white by the same von Kries."""
        return self.xyz(reflectances) @ self.adaptation.T


def prefilter_reflectances(
    reflectances: np.ndarray,
    wavelengths: np.ndarray,
    illuminant: str | Illuminant,
    space: str = "sharp",
    display_white: str = "D65",
    cat: str = "sharp",
    observer: str = "1931",
) -> np.ndarray:
    """Prefiltered rendering-space colors of ``reflectances`` under ``illuminant``.

    Parameters
    ----------
    reflectances
        Shape (..., bands), fractions of 1, sampled at ``wavelengths`` (nm).
    illuminant
        The scene's dominant illuminant (name, alias, CCT or file; see ``get_illuminant``).
    space
        Rendering space: ``sharp`` (default), ``sharp-e``, ``srgb``, ``acescg``, ``rec2020``,
        ``xyz``.
    display_white
        White the scene is balanced to (``D65``; ``D50`` or any illuminant).
    cat
        ``sharp`` (von Kries in Sharp space, the paper's), ``bradford``, ``cat02``, ``cat16``.
    observer
        ``1931`` (2°) or ``1964`` (10°).

    Returns
    -------
    ndarray
        Shape (..., 3).  Out-of-gamut values are kept (see :func:`gamut_flags`).

    Examples
    --------
    >>> wl = np.arange(380.0, 781.0, 5.0)
    >>> prefilter_reflectances(np.ones(81), wl, "FL2").round(12)
    array([ 1.,  1.,  1.])
    """
    prefilter = Prefilter.build(wavelengths, illuminant, space, display_white, cat, observer)
    return prefilter.apply(reflectances)


def light_colors(
    illuminants: list[str | Illuminant],
    dominant: str | Illuminant,
    space: str = "sharp",
    display_white: str = "D65",
    cat: str = "sharp",
    observer: str = "1931",
) -> np.ndarray:
    """Colors of ``illuminants`` for a prefiltered render with ``dominant`` as dominant light.

    Each light is taken at unit luminance (Y = 1).  The dominant one becomes (1, 1, 1); another
    gets its XYZ through the same white balance as the materials, divided per channel by the
    dominant's (in Sharp space exactly the paper's ``R_s/R_w, G_s/G_w, B_s/B_w``).  In the
    ``xyz`` space lights keep their XYZ (the paper's XYZ method).

    Returns
    -------
    ndarray
        Shape (len(illuminants), 3).

    Examples
    --------
    >>> light_colors(["A", "FL2"], "A").round(3)[0]
    array([ 1.,  1.,  1.])
    """
    space_ = get_space(space)
    whites = np.array([white_XYZ(i, observer) for i in illuminants])
    if space_.key == "xyz":
        return whites
    adaptation = adaptation_matrix(dominant, display_white, cat, observer, space_)
    to_space = space_.matrix_from_XYZ_D65 @ adaptation
    dominant_white = white_XYZ(dominant, observer)
    colors = (whites @ to_space.T) / (to_space @ dominant_white)
    # The dominant is white exactly: the two matrix products above may round differently
    # (BLAS picks its kernels by CPU and shape).
    colors[np.all(whites == dominant_white, axis=1)] = 1.0
    return colors


def light_group_transform(
    illuminant: str | Illuminant,
    scene_white: np.ndarray,
    space: str | ColorSpace = "sharp",
    display_white: str = "D65",
    cat: str = "sharp",
    observer: str = "1931",
) -> tuple[np.ndarray, np.ndarray]:
    """The colors of one per-illuminant light group: its XYZ → space matrix and light color.

    A scene lit by lamps of several spectra is rendered as one pass per spectrum (only that
    spectrum's lamps on, materials prefiltered for it) and the passes summed.  Every pass is
    white-balanced by the *same* von Kries step, from ``scene_white`` (the lamps' combined
    white, XYZ) to ``display_white``, so the sum is the spectral image balanced as a viewer
    of the whole scene would be, and direct light is exact under every lamp.

    Returns ``(T, light)``: ``T`` (3, 3) takes XYZ under ``illuminant`` (white Y = 1) to the
    rendering space (for ``xyz``, the identity: it is balanced after rendering); ``light``
    (3,) is the group's lamp color ``T · XYZ_w`` at unit luminance.  A material's color is
    ``T · XYZ_m / light`` per channel, so that the renderer's product with the lamp gives
    ``T · XYZ_m``, and the perfect reflector is (1, 1, 1).

    Examples
    --------
    >>> from sharprgb.colorimetry import white_XYZ
    >>> T, light = light_group_transform("A", white_XYZ("A"))
    >>> light.round(6)
    array([ 1.,  1.,  1.])
    """
    space_ = space if isinstance(space, ColorSpace) else get_space(space)
    scene_white = np.asarray(scene_white, dtype=np.float64)
    if space_.key == "xyz":
        transform = np.eye(3)
    else:
        adaptation = matrix_adaptation(
            scene_white / scene_white[1], display_white_XYZ(display_white, observer),
            get_cat(cat, space_),
        )
        transform = space_.matrix_from_XYZ_D65 @ adaptation
    return transform, transform @ white_XYZ(illuminant, observer)


def _equal_energy_rgb(space: ColorSpace, observer: str) -> np.ndarray:
    return space.from_XYZ(white_XYZ("E", observer))


def naive_reflectance_colors(
    reflectances: np.ndarray, wavelengths: np.ndarray, space: str = "sharp", observer: str = "1931"
) -> np.ndarray:
    """Naive material colors: as under equal-energy light, the perfect reflector at (1, 1, 1)."""
    space_ = get_space(space)
    XYZ = np.asarray(reflectances, dtype=np.float64) @ tristimulus_weights(
        "E", wavelengths, observer
    )
    return space_.from_XYZ(XYZ) / _equal_energy_rgb(space_, observer)


def naive_light_color(
    illuminant: str | Illuminant, space: str = "sharp", observer: str = "1931"
) -> np.ndarray:
    """A light's own color in a naive render (relative to E, unit luminance)."""
    space_ = get_space(space)
    return space_.from_XYZ(white_XYZ(illuminant, observer)) / _equal_energy_rgb(space_, observer)


def display_matrix(
    space: str,
    method: str,
    scene_white: np.ndarray | str | Illuminant,
    display_white: str = "D65",
    cat: str = "sharp",
    observer: str = "1931",
) -> np.ndarray:
    """3×3 matrix from a rendered pixel to XYZ at the display white.

    Parameters
    ----------
    space
        The rendering space the image was rendered in.
    method
        ``prefiltered`` or ``naive``.
    scene_white
        The white the after-render von Kries step starts from (the dominant illuminant, or the
        combined white of several lights, as XYZ or an illuminant); unused for prefiltered RGB
        spaces, which were white-balanced before rendering.
    """
    space_ = get_space(space)
    if method == "prefiltered" and space_.key != "xyz":
        return space_.matrix_to_XYZ_D65
    if isinstance(scene_white, (str, Illuminant)):
        scene_white = white_XYZ(scene_white, observer)
    scene_white = np.asarray(scene_white, dtype=np.float64)
    adaptation = matrix_adaptation(
        scene_white / scene_white[1], display_white_XYZ(display_white, observer),
        get_cat(cat, space_),
    )
    if method == "prefiltered":
        return adaptation
    if method != "naive":
        raise UnknownNameError("method", method, ["prefiltered", "naive"])
    return adaptation @ space_.matrix_to_XYZ_D65 @ np.diag(_equal_energy_rgb(space_, observer))


def gamut_flags(rgb: np.ndarray, tolerance: float = 1e-9) -> np.ndarray:
    """Per-color flag: ``""`` in gamut, else ``"negative"``, ``"above-1"`` or both (``+``)."""
    rgb = np.asarray(rgb)
    negative = np.any(rgb < -tolerance, axis=-1)
    above = np.any(rgb > 1 + tolerance, axis=-1)
    flags = np.where(negative & above, "negative+above-1", np.where(negative, "negative", ""))
    return np.where(~negative & above, "above-1", flags)


def delta_E_naive(
    reflectances: np.ndarray,
    wavelengths: np.ndarray,
    illuminant: str | Illuminant,
    space: str = "sharp",
    display_white: str = "D65",
    cat: str = "sharp",
    observer: str = "1931",
) -> np.ndarray:
    """ΔE2000 between the naive and the prefiltered (exact) color of each material.

    Both are rendered under ``illuminant`` alone, taken to XYZ at the display white, and
    compared in CIELAB with the display white as reference white.
    """
    prefilter = Prefilter.build(wavelengths, illuminant, space, display_white, cat, observer)
    reference = prefilter.display_xyz(reflectances)
    naive = naive_reflectance_colors(reflectances, wavelengths, space, observer) * (
        naive_light_color(illuminant, space, observer)
    )
    naive_xyz = naive @ display_matrix(space, "naive", illuminant, display_white, cat, observer).T
    white = display_white_XYZ(display_white, observer)
    white_xy = colour.XYZ_to_xy(white)
    lab_reference = colour.XYZ_to_Lab(reference, white_xy)
    lab_naive = colour.XYZ_to_Lab(naive_xyz, white_xy)
    return colour.delta_E(lab_reference, lab_naive, method="CIE 2000")
