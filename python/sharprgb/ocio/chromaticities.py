"""The EXR ``chromaticities`` of a config's color space, measured through the config itself.

A linear space whose link to the reference is a matrix has primaries and a white: they are
found by converting probe colors to CIE XYZ with OCIO (no colour-science, no table), so any
config's spaces — a studio's, or ours with a fitted basis — get correct EXR headers.
Display-referred targets and views are followed to their display's space; tone-mapped or
non-linear ones have none.
"""

from __future__ import annotations

import numpy as np
import PyOpenColorIO as ocio

__all__ = ["PRIMARY_PROBES", "PROBE_TOLERANCE", "chromaticities_for", "is_linear"]


def is_linear(processor: ocio.Processor) -> bool:
    """Whether ``processor`` optimises to matrices only (no curve, LUT or tone map)."""
    optimized = processor.getOptimizedProcessor(ocio.OPTIMIZATION_DEFAULT)
    return all(isinstance(t, ocio.MatrixTransform) for t in optimized.createGroupTransform())


#: Encoded values whose differences give the primaries: (a, b) pairs, probed at two levels.
PRIMARY_PROBES = ((1.0, 0.0), (0.5, 0.25))
#: How far the two probes' primaries may differ for the space to count as matrix + curves.
PROBE_TOLERANCE = 1e-5


def _xy(XYZ: np.ndarray) -> np.ndarray:
    return XYZ[..., :2] / XYZ.sum(axis=-1, keepdims=True)


def _is_linear_transform(config: ocio.Config, transform: ocio.Transform | None) -> bool:
    if transform is None:
        return True
    try:
        return is_linear(config.getProcessor(transform))
    except ocio.Exception:
        return False


def _colorimetric_link(config: ocio.Config) -> bool:
    """Whether the config's default scene <-> display view transform is a matrix (no tone map)."""
    view_transform = config.getDefaultSceneToDisplayViewTransform()
    if view_transform is None:
        return False
    return all(
        _is_linear_transform(config, view_transform.getTransform(direction))
        for direction in (ocio.VIEWTRANSFORM_DIR_TO_REFERENCE,
                          ocio.VIEWTRANSFORM_DIR_FROM_REFERENCE)
    )


def _display_view_space(config: ocio.Config, target: str) -> str | None:
    """The color space ``display / view``, or an output space ``display (view)``, encodes."""
    displays = list(config.getDisplays())
    for separator, suffix in ((" / ", ""), (" (", ")")):
        if not target.endswith(suffix):
            continue
        pieces = target[: len(target) - len(suffix)].split(separator)
        for i in range(1, len(pieces)):  # a view's name may hold the separator too
            display, view = separator.join(pieces[:i]), separator.join(pieces[i:])
            if display in displays and view in config.getViews(display):
                name = config.getDisplayViewColorSpaceName(display, view)
                return display if name == "<USE_DISPLAY_NAME>" else name
    return None


#: ACES files carry the unadapted AP0 / AP1 primaries and the ACES white (SMPTE ST 2065-1,
#: ST 2065-4 for the container; AMPAS S-2014-004 for AP1), whatever adaptation the config uses
#: to reach XYZ-D65; readers of ACES EXRs expect exactly these.
ACES_CHROMATICITIES: dict[str, tuple[float, ...]] = {
    "ACES2065-1": (0.7347, 0.2653, 0.0, 1.0, 0.0001, -0.077, 0.32168, 0.33767),
    "ACEScg": (0.713, 0.293, 0.165, 0.83, 0.128, 0.044, 0.32168, 0.33767),
    "ACEScct": (0.713, 0.293, 0.165, 0.83, 0.128, 0.044, 0.32168, 0.33767),
}


def chromaticities_for(config: ocio.Config, target: str) -> tuple[float, ...] | None:
    """EXR chromaticities (rx ry gx gy bx by wx wy) of ``target``, measured through ``config``.

    ``target`` is a color space or ``display / view``.  The chromaticities are read from the
    config itself (no colorimetry tables): a processor from the space to the config's
    ``cie_xyz_d65_interchange`` role gives, for each channel, the primary as
    XYZ(a, b, b) - XYZ(b, b, b) (so a per-channel curve cancels) and the white as XYZ(1, 1, 1).
    They describe RGB -> CIE XYZ-D65 of the pixel data *as the config interprets it*: a space
    whose to-reference includes a chromatic adaptation (ACES2065-1 and ACEScg through
    Bradford, the "... scene white, adapted to D65" input spaces through von Kries) reports the
    adapted primaries and the white its (1, 1, 1) maps to, so a reader that applies the
    chromaticities without adaptation sees what OCIO shows.  The exception is the ACES spaces,
    whose files carry their standard :data:`ACES_CHROMATICITIES`.

    A display/view output, and an output color space named ``display (view)``, carries its
    display color space's chromaticities.  ``None`` for data (Raw), for a config without the
    ``cie_xyz_d65_interchange`` role, when the way to the role passes a tone-mapping view
    transform, and for a space that is not a matrix with per-channel curves (the primaries
    would depend on the level probed).

    Examples
    --------
    >>> from sharprgb.ocio.convert import default_config
    >>> chromaticities_for(default_config(), "sRGB - Display / Un-tone-mapped")[:2]
    (0.64, 0.33)
    """
    space = config.getColorSpace(_display_view_space(config, target) or target)
    reference = config.getColorSpace(ocio.ROLE_INTERCHANGE_DISPLAY)
    if space is None or space.isData() or reference is None:
        return None
    if space.getName() in ACES_CHROMATICITIES:
        return ACES_CHROMATICITIES[space.getName()]
    if (space.getReferenceSpaceType() != reference.getReferenceSpaceType()
            and not _colorimetric_link(config)):
        return None
    try:
        processor = config.getProcessor(space.getName(), reference.getName())
    except ocio.Exception:
        return None
    cpu = processor.getOptimizedCPUProcessor(ocio.OPTIMIZATION_LOSSLESS)
    probes = []
    for a, b in PRIMARY_PROBES:
        rgb = np.full((4, 3), b, np.float32)
        rgb[np.arange(3), np.arange(3)] = a
        cpu.applyRGB(rgb)
        probes.append(_xy(rgb[:3].astype(np.float64) - rgb[3].astype(np.float64)))
    white = np.ones((1, 3), np.float32)
    cpu.applyRGB(white)
    values = np.concatenate([probes[0].ravel(), _xy(white.astype(np.float64)).ravel()])
    if not np.all(np.isfinite(values)) or np.abs(probes[0] - probes[1]).max() > PROBE_TOLERANCE:
        return None
    return tuple(round(float(v), 7) for v in values)  # float32 noise off; EXR holds float32
