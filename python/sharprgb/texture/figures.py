"""The picture docs/textures.md shows: a spectral texture under A and FL2, naive vs prefiltered.

The texture is the ColorChecker mosaic with per-texel noise above an orange → purplish-blue
gradient (:mod:`~sharprgb.texture.samples`), written as a spectral OpenEXR and converted by
:func:`~sharprgb.texture.convert.convert_texture` itself; the naive render (materials as under
equal-energy light, white-balanced after rendering) and the ΔE2000 between the two come from
:mod:`sharprgb.prefilter`.  Both renders are shown through the OCIO config's sRGB display
view.  ``sharprgb artifacts`` regenerates it; a test fails when the committed one is stale.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from sharprgb.illuminants import get_illuminant
from sharprgb.io_utils import atomic_path
from sharprgb.prefilter import (
    delta_E_naive,
    display_matrix,
    naive_light_color,
    naive_reflectance_colors,
)
from sharprgb.spaces import get_space

__all__ = ["DOC_FIGURE", "ILLUMINANTS", "doc_texture", "write_texture_figure"]

#: The committed picture, relative to the repository's docs/ folder.
DOC_FIGURE = Path("images/textures/colorchecker_gradient_A_FL2.png")
#: The two lights of the picture's rows.
ILLUMINANTS = ("A", "FL2")
_WAVELENGTHS = np.arange(380.0, 731.0, 5.0)
_SPACE = "sharp"


def doc_texture(patch: int = 20) -> tuple[np.ndarray, np.ndarray]:
    """``(wavelengths, texels)``: the mosaic (4·patch rows) above a gradient (patch rows)."""
    from sharprgb.texture.samples import colorchecker_mosaic, paint_gradient

    mosaic = colorchecker_mosaic(_WAVELENGTHS, patch=patch, noise=0.03)
    gradient = paint_gradient(_WAVELENGTHS, mosaic.shape[1], patch)
    return _WAVELENGTHS, np.concatenate([mosaic, gradient], axis=0)


def _renders(texels: np.ndarray, wavelengths: np.ndarray, illuminant: str, folder: Path):
    import OpenImageIO as oiio

    from sharprgb.texture.convert import Options, Target, convert_texture, open_texture
    from sharprgb.texture.samples import write_spectral_exr

    space = get_space(_SPACE)
    source_path = folder / "texture.exr"
    if not source_path.exists():
        write_spectral_exr(source_path, texels, wavelengths)
    target = Target(get_illuminant(illuminant), space, folder / f"texture_{illuminant}.exr")
    convert_texture(open_texture(source_path), [target], Options(pixel_type="float"))
    image = oiio.ImageInput.open(str(target.path))
    prefiltered = np.asarray(image.read_image(0, 0, 0, 3, oiio.FLOAT), dtype=np.float64)
    image.close()
    naive = naive_reflectance_colors(texels, wavelengths, _SPACE) * naive_light_color(
        illuminant, _SPACE
    )
    # a naive render is white-balanced after rendering: to XYZ at the display white, then back
    naive_xyz = naive @ display_matrix(_SPACE, "naive", illuminant).T
    naive = space.from_XYZ(naive_xyz)
    delta_e = delta_E_naive(texels, wavelengths, illuminant, _SPACE)
    return naive, prefiltered, delta_e


def write_texture_figure(path: str | Path) -> Path:
    """Draw the 2 × 3 panel picture (naive, prefiltered, ΔE map per illuminant) into ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from sharprgb.palette.display import DisplayEncoder

    wavelengths, texels = doc_texture()
    encoder = DisplayEncoder()
    ocio_name = get_space(_SPACE).ocio_name
    with tempfile.TemporaryDirectory() as temp:
        rows = [_renders(texels, wavelengths, name, Path(temp)) for name in ILLUMINANTS]
    top = float(np.ceil(max(r[2].max() for r in rows)))
    figure, axes = plt.subplots(2, 3, figsize=(11.0, 5.6), constrained_layout=True)
    for (naive, prefiltered, delta_e), name, ax in zip(rows, ILLUMINANTS, axes, strict=True):
        for image, label, a in ((naive, "naive", ax[0]), (prefiltered, "prefiltered", ax[1])):
            a.imshow(np.clip(encoder.encode(image, ocio_name), 0, 1), interpolation="nearest")
            a.set_title(f"under {name}: {label}", fontsize=10)
        shown = ax[2].imshow(delta_e, cmap="magma", vmin=0, vmax=top, interpolation="nearest")
        ax[2].set_title(
            f"ΔE2000 naive vs prefiltered: median {np.median(delta_e):.1f}, "
            f"max {delta_e.max():.1f}",
            fontsize=10,
        )
        figure.colorbar(shown, ax=ax[2], shrink=0.9)
        for a in ax:
            a.set_xticks([])
            a.set_yticks([])
    figure.suptitle(
        "ColorChecker mosaic (per-texel noise) over an orange → purplish-blue gradient, "
        "5 nm spectral EXR, Linear Sharp RGB, shown through sRGB - Display",
        fontsize=10,
    )
    with atomic_path(path, suffix=".png") as temp:
        figure.savefig(temp, dpi=80, format="png", metadata={"Software": None})
    plt.close(figure)
    return Path(path)


if __name__ == "__main__":
    print(write_texture_figure(Path("docs") / DOC_FIGURE))
