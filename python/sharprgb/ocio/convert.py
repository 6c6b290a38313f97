"""Converting images between the config's color spaces: OCIO's CPU processor, OpenImageIO files.

:func:`convert_image` reads every subimage with OpenImageIO, runs the R, G, B channels through
a PyOpenColorIO CPU processor (in row chunks on all cores; OCIO releases the GIL), leaves any
other channel (alpha, depth, AOVs) as it was, stamps the EXR ``chromaticities`` of the output
space and writes through a temporary file in the output's folder (the file side lives in
:mod:`sharprgb.ocio.images`).
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import OpenImageIO as oiio
import PyOpenColorIO as ocio

from sharprgb.errors import InputError, SharpRGBError, UnknownNameError, closest_names
from sharprgb.memory import require
from sharprgb.ocio.chromaticities import chromaticities_for, is_linear
from sharprgb.ocio.images import _native_stderr, read_image, rgb_indices, write_image

__all__ = [
    "Conversion",
    "default_config",
    "load_config",
    "resolve_color_space",
    "build_processor",
    "chromaticities_for",
    "cpu_processor",
    "apply_processor",
    "convert_image",
]



@dataclass(frozen=True)
class Conversion:
    """What :func:`convert_image` did.

    Attributes
    ----------
    input, output
        The files.
    source
        The input color space.
    target
        The output: a color space, or ``display / view``.
    looks
        Looks applied, in order.
    size
        (width, height) of the first subimage.
    channels
        Per subimage, the names of the channels converted (empty: copied unchanged).
    chromaticities
        The EXR chromaticities written (rx ry gx gy bx by wx wy), or ``None`` when removed.
    dropped
        Channels the output format could not hold (PNG, JPEG... take R, G, B and alpha only).
    """

    input: Path
    output: Path
    source: str
    target: str
    looks: tuple[str, ...]
    size: tuple[int, int]
    channels: tuple[tuple[str, ...], ...]
    chromaticities: tuple[float, ...] | None
    dropped: tuple[str, ...] = ()


@lru_cache(maxsize=1)
def default_config() -> ocio.Config:
    """The sharprgb config (``ocio/config.ocio``; see :mod:`sharprgb.ocio.locate`)."""
    from sharprgb.ocio.locate import load_config

    return load_config()


def load_config(path: str | Path | None = None) -> ocio.Config:
    """The config at ``path`` (``.ocio``, ``.ocioz`` or ``ocio://`` name), or the default."""
    if path is None:
        return default_config()
    text = str(path)
    if not text.startswith("ocio://") and not Path(text).is_file():
        raise InputError(text, "OCIO config not found")
    try:
        return ocio.Config.CreateFromFile(text)
    except ocio.Exception as error:
        raise InputError(text, f"cannot load the OCIO config: {error}") from None


def _names(config: ocio.Config) -> list[str]:
    names = list(config.getColorSpaceNames(ocio.SEARCH_REFERENCE_SPACE_ALL, ocio.COLORSPACE_ALL))
    for name in list(names):
        space = config.getColorSpace(name)
        names += list(space.getAliases())
    return names


def resolve_color_space(config: ocio.Config, name: str) -> str:
    """The canonical name of color space ``name`` (a name, alias or role) in ``config``.

    Raises
    ------
    UnknownNameError
        With the closest names, when the config has no such color space.

    Examples
    --------
    >>> resolve_color_space(default_config(), "lin_ap1")
    'ACEScg'
    """
    space = config.getColorSpace(name)
    if space is None:
        raise UnknownNameError("color space", name, closest_names(name, _names(config)))
    return space.getName()


def _check_display_view(config: ocio.Config, display: str, view: str | None, source: str):
    displays = list(config.getDisplays())
    if display not in displays:
        raise UnknownNameError("display", display, closest_names(display, displays))
    views = list(config.getViews(display))
    if view is None:
        return config.getDefaultView(display, source)
    if view not in views:
        raise UnknownNameError("view", view, closest_names(view, views) or views)
    return view


def _check_looks(config: ocio.Config, looks: Sequence[str]) -> tuple[str, ...]:
    names = list(config.getLookNames())
    for look in looks:
        if config.getLook(look) is None:
            raise UnknownNameError("look", look, closest_names(look, names))
    return tuple(looks)


def build_processor(
    config: ocio.Config,
    source: str,
    target: str | None = None,
    display: str | None = None,
    view: str | None = None,
    looks: Sequence[str] = (),
) -> tuple[ocio.Processor, str]:
    """The processor from ``source`` to ``target`` (or to ``display``/``view``), with ``looks``.

    Returns
    -------
    (Processor, str)
        The processor and a description of the target (``"ACEScg"``, ``"sRGB - Display /
        Un-tone-mapped"``).

    Examples
    --------
    >>> processor, what = build_processor(default_config(), "ACEScg", "Linear Sharp RGB")
    >>> what
    'Linear Sharp RGB'
    """
    source = resolve_color_space(config, source)
    looks = _check_looks(config, looks)
    if (target is None) == (display is None):
        raise SharpRGBError("give either a target color space (--to) or a display (--display)")
    if display is not None:
        view = _check_display_view(config, display, view, source)
        transform = ocio.DisplayViewTransform(source, display, view)
        if looks:
            pipeline = ocio.LegacyViewingPipeline()
            pipeline.setDisplayViewTransform(transform)
            pipeline.setLooksOverrideEnabled(True)
            pipeline.setLooksOverride(", ".join(looks))
            return pipeline.getProcessor(config), f"{display} / {view}"
        return config.getProcessor(transform), f"{display} / {view}"
    target = resolve_color_space(config, target)
    if looks:
        transform = ocio.LookTransform(source, target, ", ".join(looks))
        return config.getProcessor(transform), target
    return config.getProcessor(source, target), target




#: numpy element types OCIO's CPU processor takes directly, with their OCIO bit depth.
BIT_DEPTHS = {np.dtype(np.float32): ocio.BIT_DEPTH_F32, np.dtype(np.float16): ocio.BIT_DEPTH_F16}


def cpu_processor(processor: ocio.Processor, dtype: np.dtype = np.float32) -> ocio.CPUProcessor:
    """The optimized CPU processor that reads and writes ``dtype`` (float32 or float16) pixels.

    OCIO computes in float32 either way; a float16 processor only converts on the way in and
    out (exactly as reading half pixels into float32 and rounding back would), so a half
    image needs no float32 copy.

    Examples
    --------
    >>> processor = default_config().getProcessor("ACEScg", "Linear Sharp RGB")
    >>> cpu_processor(processor, np.float16).getInputBitDepth() == ocio.BIT_DEPTH_F16
    True
    """
    depth = BIT_DEPTHS[np.dtype(dtype)]
    return processor.getOptimizedCPUProcessor(depth, depth, ocio.OPTIMIZATION_DEFAULT)


def apply_processor(
    cpu: ocio.CPUProcessor, pixels: np.ndarray, threads: int | None = None
) -> np.ndarray:
    """Run ``cpu`` in place over a C-contiguous (..., 3) or (..., 4) array.

    The array's element type must be the processor's bit depth (float32, or float16 for a
    processor from :func:`cpu_processor` with ``np.float16``).  The pixels are split into
    chunks run on ``threads`` threads (default: all cores); OCIO releases the GIL while it
    works.  A fourth channel is alpha: OCIO passes it through unchanged.

    Examples
    --------
    >>> config = default_config()
    >>> cpu = config.getProcessor("ACEScg", "ACES2065-1").getDefaultCPUProcessor()
    >>> apply_processor(cpu, np.ones((2, 2, 3), np.float32)).round(5)[0, 0]
    array([ 1.,  1.,  1.], dtype=float32)
    """
    width = pixels.shape[-1]
    depth = BIT_DEPTHS.get(pixels.dtype)
    if depth is None or not pixels.flags["C_CONTIGUOUS"] or width not in (3, 4):
        raise ValueError(
            "apply_processor needs a C-contiguous float32 or float16 (..., 3 or 4) array"
        )
    if depth != cpu.getInputBitDepth() or depth != cpu.getOutputBitDepth():
        raise ValueError(f"the processor does not take {pixels.dtype} pixels")
    flat = pixels.reshape(-1, width)
    item = pixels.itemsize

    def apply(chunk: np.ndarray) -> None:
        count = chunk.shape[0]
        cpu.apply(ocio.PackedImageDesc(
            chunk, count, 1, width, depth, item, item * width, item * width * count
        ))

    threads = threads or os.cpu_count() or 1
    rows = max(4096, -(-flat.shape[0] // (threads * 8)))
    chunks = [flat[i : i + rows] for i in range(0, flat.shape[0], rows)]
    if threads == 1 or len(chunks) <= 1:
        for chunk in chunks:
            apply(chunk)
    else:
        with ThreadPoolExecutor(threads) as pool:
            list(pool.map(apply, chunks))
    return pixels


def _convert_pixels(
    pixels: np.ndarray, spec: oiio.ImageSpec, processor: ocio.Processor, unpremultiply: bool,
    threads: int | None,
) -> tuple[str, ...]:
    indices = rgb_indices(spec)
    if indices is None:
        return ()
    alpha = spec.alpha_channel
    has_alpha = 0 <= alpha < pixels.shape[-1] and alpha not in indices
    # Divide by alpha, convert, multiply back (alpha 0 keeps its color, as OIIO's repremult).
    unpremultiply = unpremultiply and has_alpha
    cpu = cpu_processor(processor, pixels.dtype)
    # RGB or RGBA in that order: OCIO runs on the buffer itself and passes alpha through.
    in_place = indices == [0, 1, 2] and (
        pixels.shape[-1] == 3 or (pixels.shape[-1] == 4 and alpha == 3)
    )
    if unpremultiply:
        weight = pixels[..., alpha : alpha + 1].copy()
        weight[weight <= 0] = 1.0
        pixels[..., indices] /= weight
    if in_place:
        apply_processor(cpu, pixels, threads)
    else:
        rgb = np.ascontiguousarray(pixels[..., indices])
        apply_processor(cpu, rgb, threads)
        pixels[..., indices] = rgb
    if unpremultiply:
        pixels[..., indices] *= weight
    return tuple(spec.channelnames[i] for i in indices)


def image_bytes(path: Path, unpremultiply: bool = False) -> int:
    """Peak bytes :func:`convert_image` allocates for the image ``path``, from its header.

    Twice each subimage's pixels as read (the array, OpenImageIO's codec buffers), plus an RGB
    copy past 4 channels.  Measured (``ru_maxrss`` rise over a 16×16 conversion): 2048² RGBA
    half 42.5 MiB against 64 (0.66), float 74.6 against 128 (0.58), 5-channel half 58.4
    against 110 (0.53), 4096² RGBA half 138 against 256 (0.54).  Unopenable images count 0.
    """
    with warnings.catch_warnings(), _native_stderr(path):
        warnings.simplefilter("ignore")  # read_image reports the same text
        image = oiio.ImageInput.open(str(path))
        if image is None:
            oiio.geterror()  # clear it: read_image raises its own
            return 0
        total, subimage = 0, 0
        try:
            while image.seek_subimage(subimage, 0):
                spec = image.spec()
                formats = spec.channelformats or (spec.format,)
                half = not unpremultiply and all(f == oiio.TypeHalf for f in formats)
                texels = spec.width * spec.height * max(1, spec.depth) * (2 if half else 4)
                total += texels * (2 * spec.nchannels + (3 if spec.nchannels > 4 else 0))
                subimage += 1
        finally:
            image.close()
    return total


def convert_image(
    input_path: str | Path,
    output_path: str | Path,
    source: str | None = None,
    target: str | None = None,
    display: str | None = None,
    view: str | None = None,
    looks: Sequence[str] = (),
    config: ocio.Config | str | Path | None = None,
    threads: int | None = None,
    unpremultiply: bool = False,
) -> Conversion:
    """Convert an image file from ``source`` to ``target`` (or a display/view) through OCIO.

    Parameters
    ----------
    input_path, output_path
        Image files (any format OpenImageIO reads/writes; the output's from its extension).
    source
        The input's color space; default: the config's file rules for ``input_path``
        (EXR → Linear Sharp RGB, 8-bit formats → sRGB Encoded Rec.709 (sRGB)).
    target
        The output color space; or give ``display`` (and ``view``, default the display's
        default for ``source``) for a display-referred output.
    looks
        Looks (e.g. ``"FL2 to D65"``) applied in order before the output.
    config
        An ``ocio.Config``, a path, or ``None`` for the sharprgb config.
    threads
        Worker threads (default: all cores).
    unpremultiply
        Convert color divided by alpha and multiply back (matters only for non-linear
        transforms; off by default, as in ``oiiotool --colorconvert`` and ``ocioconvert``).

    Raises
    ------
    InputError
        Missing or unreadable image, no R/G/B channels, deep data.
    UnknownNameError
        Unknown color space, display, view or look (with the closest names).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> spec = oiio.ImageSpec(4, 2, 4, "half")
    >>> buf = oiio.ImageBuf(spec)
    >>> oiio.ImageBufAlgo.fill(buf, (0.18, 0.18, 0.18, 1.0))
    True
    >>> buf.write(str(folder / "in.exr"))
    True
    >>> done = convert_image(folder / "in.exr", folder / "out.exr", "ACEScg", "Linear Sharp RGB")
    >>> done.channels, done.chromaticities[-2:]
    ((('R', 'G', 'B'),), (0.3127, 0.329))
    """
    input_path, output_path = Path(input_path), Path(output_path)
    config = config if isinstance(config, ocio.Config) else load_config(config)
    if source is None:
        found = config.getColorSpaceFromFilepath(str(input_path))
        source = found[0] if isinstance(found, tuple) else found  # (name, rule index)
    processor, what = build_processor(config, source, target, display, view, looks)
    unpremultiply = unpremultiply and not is_linear(processor)  # a matrix commutes with alpha
    if input_path.is_file():
        require(image_bytes(input_path, unpremultiply), "converting the image", input_path,
                "convert a smaller image or split it into tiles")
    specs, pixels = read_image(input_path, unpremultiply)
    converted = tuple(
        _convert_pixels(data, spec, processor, unpremultiply, threads)
        for spec, data in zip(specs, pixels, strict=True)
    )
    if not any(converted):
        names = ", ".join(specs[0].channelnames) or "none"
        raise InputError(input_path, f"no R, G and B channels to convert (channels: {names})")
    chromaticities = chromaticities_for(config, what)
    for spec in specs:
        spec.attribute("oiio:ColorSpace", what if display is None else display)
        if chromaticities is None:
            spec.erase_attribute("chromaticities")
        else:
            spec.attribute("chromaticities", oiio.TypeDesc("float[8]"), chromaticities)
    dropped = write_image(output_path, specs, pixels)
    return Conversion(
        input_path, output_path, resolve_color_space(config, source), what, tuple(looks),
        (specs[0].width, specs[0].height), converted, chromaticities, dropped,
    )
