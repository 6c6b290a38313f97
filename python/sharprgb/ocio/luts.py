"""LUTs and CLFs for hosts without OCIO v2, baked from the config and measured against it.

For every display/view seen from Linear Sharp RGB, :func:`build_luts` writes

* ``<display>_<view>.cube`` - Resolve .cube: a 1D Sharp Log shaper, then a 33³ 3D LUT;
* ``<display>_<view>.spi3d`` - a 33³ 3D LUT whose input is Sharp Log (apply
  ``sharp_log.spi1d`` first);
* ``<display>_<view>.clf`` - exact (one matrix + the display curve); the ACES views, whose
  fixed functions CLF cannot hold, get an exact ``.ctf`` (OCIO's CLF superset) instead;

and, for every view that is a matrix followed by a per-channel curve (the Un-tone-mapped
views), a near-exact chain for OCIO v1 hosts and other file chainers:

* ``<display>_<view>.spimtx`` - Linear Sharp RGB to the display's linear primaries (the
  config's own matrix), then the shared ``display_shaper.spi1d`` (display-linear x^(1/8)),
  then ``<display>_<view>.spi1d`` - the display curve, baked against the shaper's own
  piecewise-linear table so that the two 1D lookups together follow the curve within 1e-4
  down to display-linear 1e-10 (a single table uniform in display-linear cannot: Gamma 2.2
  and Rec.1886 are powers whose slope is infinite at 0);

and, for the ACES views (whose tone scale mixes channels, so no 1D route exists), a
matrix-first 3D LUT: Linear Sharp RGB to ACEScg (``<display>_<view>.spimtx``), the ACEScg
Log shaper (``acescg_log.spi1d``), a 3D LUT to *display-linear* values
(``<display>_<view>_acescg_log.spi3d``), then the display's own curve files
(``display_shaper.spi1d``, ``<display>_un_tone_mapped.spi1d``); and the same as one pure CLF
v3 file, ``<display>_<view>.clf`` (Matrix, Log, LUT3D, Exponent: no OCIO-only element).

plus the shaper (``sharp_log.spi1d``, exact ``sharp_log.clf``) and each adaptation's matrix
(``<illuminant>_to_d65.spimtx`` and ``.clf``, on Linear Sharp RGB values).  Every file is
evaluated by OCIO itself (a FileTransform) on a dense grid and compared with the config's
processor; the errors go into ``manifest.json`` and ``README.md`` beside the files.

Where the 3D LUT error comes from: a display channel is a small difference of large Linear
Sharp RGB values wherever a color nears the display's gamut edge, and the display curve (a
power with infinite slope at 0 for Gamma 2.2 / Rec.1886) and the clamp at 0 and 1 bend
sharply there, in a place no per-channel shaper can line up with the grid.  The error of such
a cell shrinks only like 1 / size (measured: p99 over unclipped cells 0.025, 0.0096, 0.0052,
0.0025 at 17³, 33³, 65³, 129³ on Rec.1886), not like 1 / size²; neither a per-view shaper
range (-12..+3 or -14..+2 stops) nor a power-law shaper changed it.  The cause is the matrix,
which a .cube cannot hold.  Where a matrix may come first, the ACES views' 3D LUTs are lined
up with ACEScg (where the ACES transforms clamp and tone-map) and stop before the display
curve (applied exactly afterwards), which leaves the LUT smooth: at 33³ p99 0.014-0.019
instead of 0.041-0.13, and the ColorChecker 0.012-0.016 instead of 0.027-0.16 (the
Un-tone-mapped views need no 3D LUT there: their matrix + 1D chains are near-exact).  33³ is
shipped (about 50 MB in all); ``--cube-size 65`` bakes the larger ones (see the README).
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import PyOpenColorIO as ocio

from sharprgb import __version__
from sharprgb.io_utils import ensure_writable_dir
from sharprgb.ocio import definitions as d
from sharprgb.ocio.adaptation import standard_adaptations
from sharprgb.ocio.config import build_config, matrix_transform
from sharprgb.ocio.files import sha256_of, slug, write_text

__all__ = [
    "CUBE_SIZE",
    "SHAPER_SIZE",
    "MEASURE_STEPS",
    "CURVE_SIZE",
    "DISPLAY_SHAPER_POWER",
    "DISPLAY_SHAPER",
    "ACES_SHAPER",
    "acescg_log",
    "matrix_and_curve",
    "LutFile",
    "lut_stem",
    "shaper_range",
    "measurement_inputs",
    "bake_display_view",
    "LutText",
    "lut_texts",
    "build_luts",
    "read_manifest",
]

#: Edge length of the shipped 3D LUTs (33³ keeps luts/ near 50 MB; 65³ would be 250 MB).
CUBE_SIZE = 33
#: Entries of the 1D shaper tables (the most the .cube specification allows): the tables are
#: uniform in *linear* input, so they need this many to follow the log curve near black.
SHAPER_SIZE = 65536
#: Entries of the display-linear shaper and of each display curve (the matrix + 1D chains).
CURVE_SIZE = 65536
#: The display shaper is display-linear ** (1 / DISPLAY_SHAPER_POWER) on [0, 1].
DISPLAY_SHAPER_POWER = 8
#: Points per axis of the measurement grid (in Sharp Log, between the LUT nodes).
MEASURE_STEPS = 97
#: Exposures (stops) at which the ColorChecker is measured, and the grey ramp's range.
TYPICAL_STOPS = tuple(range(-8, 3))
GREY_STOPS = (-9.0, 5.0)

#: The ACES views' matrix-first 3D LUTs take ACEScg (AP1) values through "ACEScg Log": log2
#: mapping 2**ACES_SHAPER_MAX_STOPS to 1, slope-matched linear below 2**ACES_SHAPER_BREAK_STOPS
#: down to 0 at 0 (tuned on the build grid: 5 / -7 beat ACEScct's own range by 30-50 %).
ACES_SHAPER_MAX_STOPS = 5.0
ACES_SHAPER_BREAK_STOPS = -7.0
#: File name and label of that shaper; the ACEScg space the chains start with.
ACES_SHAPER = "acescg_log.spi1d"
ACESCG_LOG = "ACEScg Log"
ACESCG = "ACEScg"

CLF = "Academy/ASC Common LUT Format"
CTF = "Color Transform Format"
#: File name of the shaper shared by the matrix + 1D chains.
DISPLAY_SHAPER = "display_shaper.spi1d"
#: What the display shaper takes and produces (the manifest's input / output).
DISPLAY_LINEAR = "display-linear"
DISPLAY_SHAPED = f"display-linear ^ (1/{DISPLAY_SHAPER_POWER})"
#: Per-channel transforms a display curve may be made of (no 3D mixing, no fixed functions).
_PER_CHANNEL = (ocio.ExponentTransform, ocio.ExponentWithLinearTransform, ocio.RangeTransform,
                ocio.LogTransform, ocio.LogAffineTransform, ocio.LogCameraTransform)


@dataclass(frozen=True)
class LutFile:
    """One written file and how far it is from the OCIO processor it was baked from.

    Attributes
    ----------
    name
        File name inside the LUT folder.
    kind
        ``3D LUT + shaper``, ``3D LUT``, ``exact``, ``matrix + 1D`` (a display curve, measured
        as the chain ``<stem>.spimtx``, ``display_shaper.spi1d``, ``<stem>.spi1d``),
        ``matrix + 3D LUT`` (an ACES view: Linear Sharp RGB to ACEScg, ACEScg Log, a 3D LUT
        to display-linear, then the display curve; one pure-CLF file, or a chain of files),
        ``shaper`` or ``matrix``.
    input
        What the file expects: ``Linear Sharp RGB`` or ``Sharp Log``.
    output
        What it produces (``sRGB - Display / Un-tone-mapped``, ``Sharp Log``, ...).
    sha256
        Hash of the file's text.
    max_error
        Largest absolute difference from the processor in the output's encoding, over the
        dense grid (for display outputs: the grid points the display can show).
    p99_error
        99th percentile of the same.
    typical_error
        Largest difference on the ColorChecker (prefiltered for D65) at -8 ... +2 stops and a
        grey ramp over -9 ... +5 stops (``None`` for matrices and shapers).
    grey_error
        Largest difference on the grey ramp alone (``None`` for matrices and shapers).
    interior_error
        Largest difference over the grid points inside a LUT cell none of whose 8 nodes the
        display clips (no clamp kink inside the cell; ``None`` for non-display files).
    interior_p99
        99th percentile of the same.
    chain
        For chains: the files to apply before this one, in order.
    then
        For chains: the files to apply after this one, in order.
    """

    name: str
    kind: str
    input: str
    output: str
    sha256: str
    max_error: float
    p99_error: float
    typical_error: float | None
    grey_error: float | None = None
    interior_error: float | None = None
    interior_p99: float | None = None
    chain: list[str] | None = None
    then: list[str] | None = None


def lut_stem(display: str, view: str) -> str:
    """File stem of a display/view LUT.

    Examples
    --------
    >>> lut_stem("sRGB - Display", "ACES 1.0 - SDR Video")
    'srgb_display_aces_1_0_sdr_video'
    """
    return f"{slug(display)}_{slug(view)}"


def _cpu(config: ocio.Config, *args) -> ocio.CPUProcessor:
    return config.getProcessor(*args).getDefaultCPUProcessor()


def _apply(cpu: ocio.CPUProcessor, values: np.ndarray) -> np.ndarray:
    out = np.ascontiguousarray(values, dtype=np.float32).copy()
    cpu.applyRGB(out)
    return out


def shaper_range(config: ocio.Config) -> tuple[float, float]:
    """Linear values that Sharp Log encodes to 0 and to 1."""
    ends = _apply(_cpu(config, d.SHARP_LOG, d.SCENE_LINEAR), np.array([[0, 0, 0], [1, 1, 1]]))
    return float(ends[0, 0]), float(ends[1, 0])


def measurement_inputs(config: ocio.Config, steps: int = MEASURE_STEPS) -> dict[str, np.ndarray]:
    """The measurement points, in Linear Sharp RGB and Sharp Log.

    ``grid``: ``steps``³ points at cell centres ``(i + 0.5) / steps`` of the Sharp Log cube
    (so never on a 65³ node).  ``typical``: the ColorChecker N Ohta prefiltered for D65 at
    :data:`TYPICAL_STOPS`, and a grey ramp over :data:`GREY_STOPS`.
    """
    from sharprgb.datasets import load_materials
    from sharprgb.prefilter import prefilter_reflectances

    axis = (np.arange(steps) + 0.5) / steps
    grid_log = np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), -1).reshape(-1, 3)
    grid_log = grid_log.astype(np.float32)
    chart = load_materials("colorchecker")
    patches = prefilter_reflectances(chart.values, chart.wavelengths, "D65")
    exposures = 2.0 ** np.array(TYPICAL_STOPS, dtype=np.float64)
    greys = 2.0 ** np.linspace(*GREY_STOPS, 8 * int(GREY_STOPS[1] - GREY_STOPS[0]) + 1)
    typical = np.concatenate(
        [(patches[None] * exposures[:, None, None]).reshape(-1, 3), greys[:, None] * np.ones(3)]
    ).astype(np.float32)
    to_log = _cpu(config, d.SCENE_LINEAR, d.SHARP_LOG)
    to_linear = _cpu(config, d.SHARP_LOG, d.SCENE_LINEAR)
    return {
        "grid_log": grid_log,
        "grid_linear": _apply(to_linear, grid_log),
        "typical_linear": typical,
        "greys": np.arange(len(typical)) >= len(typical) - len(greys),
        "typical_log": _apply(to_log, typical),
    }


def _file_cpu(path: Path) -> ocio.CPUProcessor:
    transform = ocio.FileTransform(str(path), interpolation=ocio.INTERP_BEST)
    return ocio.Config.CreateRaw().getProcessor(transform).getDefaultCPUProcessor()


def _errors(
    result: np.ndarray, reference: np.ndarray, mask: np.ndarray | None, clip: bool
) -> tuple[float | None, float | None]:
    if clip:
        result, reference = np.clip(result, 0, 1), np.clip(reference, 0, 1)
    error = np.abs(result.astype(np.float64) - reference).max(axis=-1)
    if mask is not None:
        error = error[mask]
    if error.size == 0:  # e.g. no unclipped cell on a tiny test cube
        return None, None
    return float(error.max()), float(np.quantile(error, 0.99))


def _round(value: float | None) -> float | None:
    return None if value is None else float(f"{value:.3g}")


def _bake(config: ocio.Config, format_name: str, input_space: str, display: str, view: str,
          shaper: bool, cube_size: int) -> str:
    baker = ocio.Baker()
    baker.setConfig(config)
    baker.setFormat(format_name)
    baker.setInputSpace(input_space)
    if shaper:
        baker.setShaperSpace(d.SHARP_LOG)
        baker.setShaperSize(SHAPER_SIZE)
    baker.setDisplayView(display, view)
    baker.setCubeSize(cube_size)
    return baker.bake()


def _exact_clf(config: ocio.Config, processor: ocio.Processor, format_name: str = CLF) -> str:
    optimized = processor.getOptimizedProcessor(ocio.OPTIMIZATION_DEFAULT)
    return optimized.createGroupTransform().write(formatName=format_name, config=config)


def bake_display_view(
    config: ocio.Config, display: str, view: str, cube_size: int = CUBE_SIZE
) -> dict[str, str]:
    """Bake one display/view into LUT texts, keyed by file name (nothing is written).

    Examples
    --------
    >>> texts = bake_display_view(build_config(), "sRGB - Display", "Un-tone-mapped", 9)
    >>> sorted(texts)[0], texts["srgb_display_un_tone_mapped.cube"].splitlines()[2]
    ('srgb_display_un_tone_mapped.clf', 'LUT_3D_SIZE 9')
    """
    stem = lut_stem(display, view)
    texts = {
        f"{stem}.cube": _bake(config, "resolve_cube", d.SCENE_LINEAR, display, view, True,
                              cube_size),
        f"{stem}.spi3d": _bake(config, "spi3d", d.SHARP_LOG, display, view, False, cube_size),
    }
    processor = config.getProcessor(ocio.DisplayViewTransform(d.SCENE_LINEAR, display, view))
    try:
        texts[f"{stem}.clf"] = _exact_clf(config, processor)
    except ocio.Exception:
        # CLF cannot hold the ACES fixed functions; CTF (OCIO's CLF superset) can.
        texts[f"{stem}.ctf"] = _exact_clf(config, processor, CTF)
    return texts


def matrix_and_curve(
    processor: ocio.Processor,
) -> tuple[ocio.MatrixTransform, ocio.GroupTransform] | None:
    """Split an optimized processor into its leading matrix and a per-channel curve.

    ``None`` when the processor is not a matrix followed by per-channel transforms only (the
    ACES views: their tone scale mixes channels), or when the curve does not take
    display-linear 0 and 1 to code values 0 and 1 (the 1D tables cover [0, 1] and clamp).

    Examples
    --------
    >>> config = build_config()
    >>> view = ocio.DisplayViewTransform("Linear Sharp RGB", "sRGB - Display", "Un-tone-mapped")
    >>> matrix, curve = matrix_and_curve(config.getProcessor(view))
    >>> type(list(curve)[0]).__name__
    'ExponentWithLinearTransform'
    """
    group = processor.getOptimizedProcessor(ocio.OPTIMIZATION_DEFAULT).createGroupTransform()
    transforms = list(group)
    if len(transforms) < 2 or not isinstance(transforms[0], ocio.MatrixTransform):
        return None
    if any(transforms[0].getOffset()) or not all(
            isinstance(t, _PER_CHANNEL) for t in transforms[1:]):
        return None
    curve = ocio.GroupTransform(transforms[1:])
    ends = _apply(ocio.Config.CreateRaw().getProcessor(curve).getDefaultCPUProcessor(),
                  np.array([[0.0] * 3, [1.0] * 3]))
    if np.abs(ends - [[0.0], [1.0]]).max() > 1e-4:
        return None
    return transforms[0], curve


def _spi1d(values: np.ndarray) -> tuple[str, np.ndarray]:
    """A .spi1d over [0, 1] holding ``values`` ((n,) or (n, 3)) and the values as written."""
    values = np.atleast_2d(np.asarray(values, dtype=np.float64).T).T
    if np.all(values == values[:, :1]):
        values = values[:, :1]
    rows = [" ".join(f"{v:.7f}" for v in row) for row in values]
    lines = ["Version 1", "From 0 1", f"Length {len(rows)}", f"Components {values.shape[1]}",
             "{", *(f"    {row}" for row in rows), "}", ""]
    written = np.array([[float(v) for v in row.split()] for row in rows])
    return "\n".join(lines), written


def _display_shaper() -> tuple[str, np.ndarray]:
    """``display_shaper.spi1d`` and its node values as written."""
    nodes = np.linspace(0.0, 1.0, CURVE_SIZE) ** (1.0 / DISPLAY_SHAPER_POWER)
    text, written = _spi1d(nodes)
    return text, written[:, 0]


def _display_curve(config: ocio.Config, curve: ocio.GroupTransform, shaper: np.ndarray) -> str:
    """The display curve as a .spi1d on the display shaper's output.

    Node ``j`` holds the curve at the display-linear value the shaper's *interpolated* table
    maps to ``j / (n - 1)``, so shaper lookup followed by this lookup is the curve up to this
    table's interpolation alone (smooth: the shaper straightens the power's toe).
    """
    linear_nodes = np.linspace(0.0, 1.0, len(shaper))
    shaped = np.linspace(0.0, 1.0, CURVE_SIZE)
    linear = np.interp(shaped, shaper, linear_nodes)
    encoded = _apply(_cpu(config, curve), np.repeat(linear[:, None], 3, axis=1))
    # The table's ends are the display's code range (OCIO's float pow gives 1 + 7e-6 at 1).
    return _spi1d(np.clip(encoded.astype(np.float64), 0.0, 1.0))[0]


def acescg_log() -> ocio.LogCameraTransform:
    """The ACEScg Log shaper of the ACES views' matrix-first 3D LUTs (ACEScg in, 0-1 out).

    log2, scaled so that 2 ** :data:`ACES_SHAPER_MAX_STOPS` encodes to 1; below 2 **
    :data:`ACES_SHAPER_BREAK_STOPS` a straight line of the same slope that reaches 0 at 0.

    Examples
    --------
    >>> cpu = ocio.Config.CreateRaw().getProcessor(acescg_log()).getDefaultCPUProcessor()
    >>> [round(v, 4) for v in cpu.applyRGB([0.0, 2.0 ** ACES_SHAPER_MAX_STOPS, 0.18])]
    [0.0, 1.0, 0.444]
    """
    toe = ACES_SHAPER_BREAK_STOPS - 1.0 / np.log(2.0)  # where the straight toe meets 0
    span = ACES_SHAPER_MAX_STOPS - toe
    return ocio.LogCameraTransform(
        linSideBreak=[2.0**ACES_SHAPER_BREAK_STOPS] * 3, base=2.0,
        logSideSlope=[1.0 / span] * 3, logSideOffset=[-toe / span] * 3,
    )


def _matrix_between(config: ocio.Config, source: str, target: str) -> ocio.MatrixTransform:
    group = config.getProcessor(source, target).getOptimizedProcessor(
        ocio.OPTIMIZATION_DEFAULT).createGroupTransform()
    transforms = list(group)
    if len(transforms) != 1 or not isinstance(transforms[0], ocio.MatrixTransform):
        raise ValueError(f"{source} -> {target} is not one matrix")
    return transforms[0]


def _spi3d(values: np.ndarray, size: int) -> str:
    """A .spi3d holding ``values`` (size³ x 3, blue fastest, as OCIO's Lut3DTransform)."""
    index = np.stack(np.meshgrid(*[np.arange(size)] * 3, indexing="ij"), -1).reshape(-1, 3)
    rows = [f"{i} {j} {k} {r:.7f} {g:.7f} {b:.7f}"
            for (i, j, k), (r, g, b) in zip(index.tolist(), values.tolist(), strict=True)]
    return "\n".join(["SPILUT 1.0", "3 3", f"{size} {size} {size}", *rows, ""])


def _aces_chain(
    config: ocio.Config, display: str, view: str, curve: ocio.GroupTransform, cube_size: int
) -> tuple[ocio.MatrixTransform, str, str]:
    """An ACES view as matrix, ACEScg Log, 3D LUT (to display-linear) and the display curve.

    The 3D LUT holds the view *before* its display curve: the curve (an sRGB piece or a
    power, steep near black) is applied exactly afterwards, so the LUT only interpolates the
    tone scale and gamut mapping, and the grid is aligned with ACEScg, where the ACES
    transforms clamp and tone-map.  Returns the matrix, the .spi3d and the pure-CLF file.
    """
    matrix = _matrix_between(config, d.SCENE_LINEAR, ACESCG)
    shaper = acescg_log()
    to_nodes = ocio.GroupTransform([
        ocio.GroupTransform([matrix, shaper], direction=ocio.TRANSFORM_DIR_INVERSE),
        ocio.DisplayViewTransform(d.SCENE_LINEAR, display, view),
    ])
    axis = np.linspace(0.0, 1.0, cube_size)
    nodes = np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), -1).reshape(-1, 3)
    encoded = _apply(_cpu(config, to_nodes), nodes)
    inverse_curve = ocio.Config.CreateRaw().getProcessor(curve, ocio.TRANSFORM_DIR_INVERSE)
    display_linear = _apply(inverse_curve.getDefaultCPUProcessor(), encoded)
    lut = ocio.Lut3DTransform(cube_size)
    lut.setData(np.ascontiguousarray(display_linear.reshape(-1)))
    lut.setInterpolation(ocio.INTERP_TETRAHEDRAL)
    clf = ocio.GroupTransform([matrix, shaper, lut, *curve]).write(formatName=CLF, config=config)
    return matrix, _spi3d(display_linear, cube_size), clf


def _spi1d_of(cpu: ocio.CPUProcessor, low: float, high: float, size: int) -> str:
    """A one-component .spi1d of ``cpu`` on ``size`` points uniform over [low, high]."""
    ramp = np.linspace(low, high, size)
    encoded = _apply(cpu, np.repeat(ramp[:, None], 3, 1))
    lines = ["Version 1", f"From {low:.9g} {high:.9g}", f"Length {size}", "Components 1", "{",
             *(f"    {value:.7f}" for value in encoded[:, 0]), "}", ""]
    return "\n".join(lines)


def _spimtx(matrix: np.ndarray) -> str:
    rows = [" ".join(f"{v:.12g}" for v in (*row, 0.0)) for row in np.asarray(matrix)]
    return "\n".join(rows) + "\n"


@dataclass(frozen=True)
class LutText:
    """A file :func:`lut_texts` bakes, before it is written and measured."""

    name: str
    text: str
    kind: str
    input: str
    output: str
    display: str | None = None
    view: str | None = None
    look: str | None = None
    #: Files applied, each as its own FileTransform, before this one (the chains).
    chain: tuple[str, ...] = ()
    #: Files applied after this one (a matrix + 3D LUT chain's display curve).
    then: tuple[str, ...] = ()
    #: The config's transform a matrix or a shaper is measured against.
    reference: ocio.Transform | None = None
    #: The input range a shaper is measured over.
    domain: tuple[float, float] = (1e-4, 1.0)


def lut_texts(config: ocio.Config | None = None, cube_size: int = CUBE_SIZE) -> list[LutText]:
    """Bake every file of the LUT folder in memory, in README order (nothing is written).

    Examples
    --------
    >>> texts = lut_texts(cube_size=5)
    >>> [t.name for t in texts][:3]
    ['srgb_display_un_tone_mapped.cube', 'srgb_display_un_tone_mapped.spi3d', \
'srgb_display_un_tone_mapped.clf']
    """
    config = config or build_config()
    texts: list[LutText] = []
    shaper_text, shaper = _display_shaper()
    for display in d.DISPLAYS:
        curve_file = f"{lut_stem(display.name, 'Un-tone-mapped')}.spi1d"
        _, display_curve = matrix_and_curve(config.getProcessor(
            ocio.DisplayViewTransform(d.SCENE_LINEAR, display.name, "Un-tone-mapped")))
        for view in d.display_views(display):
            label = f"{display.name} / {view}"
            for name, text in bake_display_view(config, display.name, view, cube_size).items():
                if name.endswith(".cube"):
                    kind, input_ = "3D LUT + shaper", d.SCENE_LINEAR
                elif name.endswith(".spi3d"):
                    kind, input_ = "3D LUT", d.SHARP_LOG
                else:
                    kind, input_ = "exact", d.SCENE_LINEAR
                texts.append(LutText(name, text, kind, input_, label, display.name, view))
            processor = config.getProcessor(
                ocio.DisplayViewTransform(d.SCENE_LINEAR, display.name, view))
            stem = lut_stem(display.name, view)
            split = matrix_and_curve(processor)
            if split is None:  # the ACES views: no per-channel curve; a matrix-first 3D LUT
                matrix, spi3d, clf = _aces_chain(config, display.name, view, display_curve,
                                                 cube_size)
                values = np.array(matrix.getMatrix()).reshape(4, 4)[:3, :3]
                texts.append(LutText(f"{stem}.spimtx", _spimtx(values), "matrix",
                                     d.SCENE_LINEAR, ACESCG, reference=matrix))
                texts.append(LutText(f"{stem}_acescg_log.spi3d", spi3d, "matrix + 3D LUT",
                                     d.SCENE_LINEAR, label, display.name, view,
                                     chain=(f"{stem}.spimtx", ACES_SHAPER),
                                     then=(DISPLAY_SHAPER, curve_file)))
                texts.append(LutText(f"{stem}.clf", clf, "matrix + 3D LUT", d.SCENE_LINEAR,
                                     label, display.name, view))
                continue
            matrix, curve = split
            values = np.array(matrix.getMatrix()).reshape(4, 4)[:3, :3]
            texts.append(LutText(f"{stem}.spimtx", _spimtx(values), "matrix", d.SCENE_LINEAR,
                                 f"{display.name}, {DISPLAY_LINEAR}", reference=matrix))
            texts.append(LutText(f"{stem}.spi1d", _display_curve(config, curve, shaper),
                                 "matrix + 1D", d.SCENE_LINEAR, label, display.name, view,
                                 chain=(f"{stem}.spimtx", DISPLAY_SHAPER)))
    to_log = config.getProcessor(d.SCENE_LINEAR, d.SHARP_LOG)
    sharp_log = _spi1d_of(to_log.getDefaultCPUProcessor(), *shaper_range(config), SHAPER_SIZE)
    texts.append(LutText("sharp_log.spi1d", sharp_log, "shaper", d.SCENE_LINEAR,
                         d.SHARP_LOG))
    texts.append(LutText("sharp_log.clf", _exact_clf(config, to_log), "exact", d.SCENE_LINEAR,
                         d.SHARP_LOG))
    exponent = ocio.ExponentTransform([DISPLAY_SHAPER_POWER] * 3 + [1],
                                      direction=ocio.TRANSFORM_DIR_INVERSE)
    texts.append(LutText(DISPLAY_SHAPER, shaper_text, "shaper", DISPLAY_LINEAR, DISPLAY_SHAPED,
                         reference=exponent))
    top = 2.0**ACES_SHAPER_MAX_STOPS
    aces_cpu = ocio.Config.CreateRaw().getProcessor(acescg_log()).getDefaultCPUProcessor()
    texts.append(LutText(ACES_SHAPER, _spi1d_of(aces_cpu, 0.0, top, SHAPER_SIZE), "shaper",
                         ACESCG, ACESCG_LOG, reference=acescg_log(), domain=(0.0, top)))
    for adaptation in standard_adaptations():
        stem = f"{adaptation.slug}_to_d65"
        output = f"{d.SCENE_LINEAR}, {adaptation.look_name}"
        clf = _exact_clf(config, config.getProcessor(matrix_transform(adaptation.matrix_sharp)))
        for name, text in ((f"{stem}.spimtx", _spimtx(adaptation.matrix_sharp)),
                           (f"{stem}.clf", clf)):
            texts.append(LutText(name, text, "matrix", d.SCENE_LINEAR, output,
                                 look=adaptation.look_name))
    return texts


def _progress(enabled: bool):
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    return Progress(
        TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
        disable=not enabled, transient=False,
    )


class _Measurer:
    """Compares a written file, read back by OCIO, with the config's own processor."""

    def __init__(self, config: ocio.Config, steps: int, cube_size: int = CUBE_SIZE) -> None:
        self.config = config
        self.cube_size = cube_size
        self.inputs = measurement_inputs(config, steps)
        self.references: dict[tuple, tuple] = {}
        low, high = shaper_range(config)
        ramp = np.concatenate([np.linspace(low, 1e-4, 1001), np.geomspace(1e-4, high, 20001)])
        self.ramp = np.repeat(ramp[:, None], 3, axis=1).astype(np.float32)
        # The display shaper follows x^(1/8) above 1e-4; below, its table is straight and the
        # curve files, baked against that table, compensate (the chains are measured whole).
        self.ramps: dict[tuple[float, float], np.ndarray] = {}
        axis = np.linspace(0.0, 4.0, 17)
        self.cube = np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), -1).reshape(-1, 3)

    def _ramp(self, domain: tuple[float, float]) -> np.ndarray:
        if domain not in self.ramps:
            ramp = np.linspace(*domain, 20001)
            self.ramps[domain] = np.repeat(ramp[:, None], 3, axis=1).astype(np.float32)
        return self.ramps[domain]

    def _display_reference(self, display: str, view: str) -> tuple:
        key = (display, view)
        if key not in self.references:
            cpu = _cpu(self.config, ocio.DisplayViewTransform(d.SCENE_LINEAR, display, view))
            grid = _apply(cpu, self.inputs["grid_linear"])
            typical = _apply(cpu, self.inputs["typical_linear"])
            showable = np.all((grid >= 0) & (grid <= 1), axis=-1)
            self.references[key] = (grid, typical, showable, self._unclipped_cells(cpu))
        return self.references[key]

    def _unclipped_cells(self, cpu: ocio.CPUProcessor) -> np.ndarray:
        """Grid points whose LUT cell has all 8 nodes strictly inside (0, 1) on output."""
        last = self.cube_size - 1
        low = np.clip(np.floor(self.inputs["grid_log"] * last), 0, last - 1)
        to_linear = _cpu(self.config, d.SHARP_LOG, d.SCENE_LINEAR)
        inside = np.ones(len(low), dtype=bool)
        for corner in np.ndindex(2, 2, 2):
            node = _apply(cpu, _apply(to_linear, (low + np.array(corner)) / last))
            inside &= np.all((node > 1e-6) & (node < 1 - 1e-6), axis=-1)
        return inside

    def __call__(self, lut: LutText, path: Path) -> tuple[float | None, ...]:
        cpu = _file_cpu(path)
        # Each file of a chain is its own processor, as in a host's node chain (one OCIO
        # processor would resample the two 1D LUTs into one).
        before = [_file_cpu(path.parent / name) for name in lut.chain]
        after = [_file_cpu(path.parent / name) for name in lut.then]
        if lut.display is not None:
            grid_ref, typical_ref, showable, interior = self._display_reference(
                lut.display, lut.view)
            log_input = lut.input == d.SHARP_LOG
            grid = self.inputs["grid_log" if log_input else "grid_linear"]
            typical = self.inputs["typical_log" if log_input else "typical_linear"]
            for step in before:
                grid, typical = _apply(step, grid), _apply(step, typical)
            grid_out, typical_out = _apply(cpu, grid), _apply(cpu, typical)
            for step in after:
                grid_out, typical_out = _apply(step, grid_out), _apply(step, typical_out)
            max_error, p99 = _errors(grid_out, grid_ref, showable, clip=True)
            interior_error, interior_p99 = _errors(grid_out, grid_ref, interior, clip=True)
            typical_error, _ = _errors(typical_out, typical_ref, None, clip=True)
            greys = self.inputs["greys"]
            grey_error, _ = _errors(typical_out[greys], typical_ref[greys], None, clip=True)
            if lut.chain or lut.kind == "matrix + 3D LUT":
                interior_error = interior_p99 = None  # no Sharp Log cells to speak of
            return max_error, p99, typical_error, grey_error, interior_error, interior_p99
        if lut.reference is not None:
            values = self.cube if lut.kind == "matrix" else self._ramp(lut.domain)
            reference = _apply(_cpu(self.config, lut.reference), values)
            max_error, p99 = _errors(_apply(cpu, values), reference, None, clip=False)
            return max_error, p99, None, None, None, None
        if lut.look is not None:
            look = ocio.LookTransform(d.SCENE_LINEAR, d.SCENE_LINEAR, lut.look)
            reference = _apply(_cpu(self.config, look), self.cube)
            max_error, p99 = _errors(_apply(cpu, self.cube), reference, None, clip=False)
            return max_error, p99, None, None, None, None
        reference = _apply(_cpu(self.config, d.SCENE_LINEAR, d.SHARP_LOG), self.ramp)
        max_error, p99 = _errors(_apply(cpu, self.ramp), reference, None, clip=False)
        return max_error, p99, None, None, None, None


def build_luts(
    output: str | Path = "luts", cube_size: int = CUBE_SIZE, progress: bool = True,
    steps: int = MEASURE_STEPS,
) -> list[LutFile]:
    """Bake every LUT into ``output``, measure each one, and write the manifest and README.

    Parameters
    ----------
    output
        The LUT folder (created if needed).
    cube_size
        Edge of the 3D LUTs (:data:`CUBE_SIZE` for the shipped ones).
    progress
        Show a rich progress bar.
    steps
        Points per axis of the measurement grid.

    Returns
    -------
    list of LutFile
        In the order the README lists them.
    """
    folder = ensure_writable_dir(output)
    try:
        previous = {f["name"] for f in read_manifest(folder)["files"]}
    except (OSError, ValueError, KeyError, TypeError):
        previous = set()
    config = build_config()
    ocio.ClearAllCaches()  # FileTransforms are cached by path: never measure an older file
    results: list[LutFile] = []
    with _progress(progress) as bar:
        task = bar.add_task("baking LUTs", total=None)
        texts = lut_texts(config, cube_size)
        measure = _Measurer(config, steps, cube_size)
        bar.update(task, total=len(texts), completed=0)
        paths = [write_text(folder / lut.name, lut.text) for lut in texts]  # chains need all
        for lut, path in zip(texts, paths, strict=True):
            bar.update(task, description=lut.name)
            errors = [_round(value) for value in measure(lut, path)]
            results.append(LutFile(lut.name, lut.kind, lut.input, lut.output,
                                   sha256_of(lut.text), *errors,
                                   chain=list(lut.chain) or None,
                                   then=list(lut.then) or None))
            bar.advance(task)
    _write_manifest(folder, results, cube_size, steps)
    for name in previous - {r.name for r in results}:  # files an older build wrote
        (folder / name).unlink(missing_ok=True)
    return results


def _write_manifest(folder: Path, results: list[LutFile], cube_size: int, steps: int) -> None:
    manifest = {
        "generator": f"sharprgb {__version__} (sharprgb luts build)",
        "cube_size": cube_size,
        "shaper_size": SHAPER_SIZE,
        "measurement": {
            "grid": f"{steps}^3 cell centres of the Sharp Log cube (never on a node)",
            "display_errors": "max |LUT - processor| after clamping both to [0, 1], over the "
                              "grid points whose processor output the display can show",
            "typical": "ColorChecker N Ohta prefiltered for D65 at -8..+2 stops, greys at "
                       "-9..+5 stops",
            "interior": "the grid points inside a LUT cell none of whose 8 nodes the display "
                        "clips (no clamp kink inside the cell)",
        },
        "files": [asdict(result) for result in results],
    }
    write_text(folder / "manifest.json", json.dumps(manifest, indent=1) + "\n")
    write_text(folder / "README.md", _readme(results, cube_size, steps))


def _format(value: float | None) -> str:
    return "-" if value is None else f"{value:.2g}"


def _readme(results: list[LutFile], cube_size: int, steps: int) -> str:
    lines = [
        "# Baked LUTs for hosts without OCIO v2",
        "",
        "Generated by `sharprgb luts build` from the sharprgb OCIO config: do not edit.  Every",
        "file was read back by OCIO and compared with the config's own processor; errors are in",
        "the output's encoding (display code values 0-1 for displays).",
        "",
        "## Which file",
        "",
        "* Resolve, Fusion, Premiere, Affinity Photo: `*.cube` - input Linear Sharp RGB, a",
        f"  {SHAPER_SIZE}-entry Sharp Log shaper, then a {cube_size}³ 3D LUT.",
        "* OCIO v1 hosts (older Nuke, Katana, Mari; Unreal 4.27): `sharp_log.spi1d` then",
        "  `*.spi3d` (the 3D LUT takes Sharp Log: (log2 x + 9) / 15, linear toe below 2^-7).",
        "* OCIO v1 hosts and others that chain files, Un-tone-mapped views, near-exact:",
        "  `<display>_<view>.spimtx` (Linear Sharp RGB to the display's linear primaries),",
        f"  then `{DISPLAY_SHAPER}` (display-linear x^(1/{DISPLAY_SHAPER_POWER}) on [0, 1]), then",
        "  `<display>_<view>.spi1d` (the display curve, baked against the shaper's table), each",
        "  its own file node (kind *matrix + 1D*; the row of the `.spi1d` measures all three;",
        "  the tests hold them within 1e-4 of the view down to display-linear 1e-10, where a",
        "  single 65536-entry table uniform in display-linear errs by 2e-3 to 3e-3 on the",
        "  Gamma 2.2 and Rec.1886 powers, whose slope is infinite at 0).",
        "  The 1D tables clamp to [0, 1] where the view mirrors negatives and passes values",
        "  over 1: the same once the display clips.  Apply them as three nodes: OCIO 2 folds",
        "  two 1D tables in one processor into one resampled table (error up to 3e-3; OCIO 2",
        "  hosts should read the `.clf` anyway).  The ACES views have no such route: their",
        "  tone scale (the RRT/ODT) mixes the channels, so no per-channel curve after a matrix",
        "  can hold it; they get the matrix-first 3D route below.",
        "* OCIO v1 hosts and others that chain files, ACES views (kind *matrix + 3D LUT*):",
        "  `<display>_<view>.spimtx` (Linear Sharp RGB to ACEScg), `acescg_log.spi1d`",
        f"  (log2, 1 at 2^{ACES_SHAPER_MAX_STOPS:g}, straight below"
        f" 2^{ACES_SHAPER_BREAK_STOPS:g} down to 0 at 0),",
        "  `<display>_<view>_acescg_log.spi3d` (to display-linear), then the display's",
        f"  `{DISPLAY_SHAPER}` and `<display>_un_tone_mapped.spi1d`: five nodes, three to",
        "  six times closer than the Sharp Log 3D LUTs on saturated colors and the",
        "  ColorChecker.",
        "* OCIO 2.x, Flame and other CLF readers: `*.clf`.  Un-tone-mapped views: exact (one",
        "  matrix and the display curve).  ACES views: the matrix-first 3D route in one pure",
        "  CLF v3 file (Matrix, Log, LUT3D, Exponent), for CLF readers that are not OCIO;",
        "  OCIO itself should read the exact `*.ctf` (OCIO's CLF superset, which holds the",
        "  ACES fixed functions).",
        "* White balance to D65 (the config's looks): `*_to_d65.spimtx` or `.clf`, applied to",
        "  Linear Sharp RGB values.",
        "",
        "## How the errors were measured",
        "",
        f"* **max**, **p99**: {steps}³ cell centres of the Sharp Log cube (never on a LUT node),",
        "  over the colors the display can show; both outputs clamped to [0, 1].",
        "* **typical**: the ColorChecker N Ohta prefiltered for D65 at -8 to +2 stops, and",
        "  greys from -9 to +5 stops; **greys**: the greys alone.",
        f"* **interior**, **interior p99**: the grid points inside a {cube_size}³ cell none of",
        "  whose 8 nodes the display clips (no clamp kink inside the cell).",
        "* *matrix + 1D*, *matrix + 3D LUT* chains: the same grid and colors through the",
        "  files, each read by OCIO as its own FileTransform (as host nodes apply them).",
        "* Matrices: a 17³ grid over [0, 4] against the config's matrix; `sharp_log.spi1d`: a",
        f"  ramp over its whole range; `{DISPLAY_SHAPER}`: against x^(1/{DISPLAY_SHAPER_POWER})"
        " over",
        "  display-linear [1e-4, 1] (below, its table is straight by design).",
        "",
        "## Where the error comes from",
        "",
        "Linear Sharp RGB is much wider than the displays, so near a display's gamut edge a",
        "display channel is a small difference of large Sharp values.  There the display curve",
        "(a power whose slope is infinite at 0 for Gamma 2.2 and Rec.1886) and the clamp at 0",
        "and 1 bend sharply along a surface that no per-channel shaper can line up with the",
        "grid, so those cells err by up to a third of the code range, and the error falls only",
        "like 1 / size (on Rec.1886, p99 over unclipped cells: 0.025, 0.0096, 0.0052, 0.0025",
        "at 17³, 33³, 65³, 129³).  Changing the shaper's range (-12..+3 or -14..+2 stops) or",
        "using a power-law shaper did not help.  The matrix is the cause, and a `.cube` cannot",
        "hold one: use the `.cube` only where nothing else is read.",
        "",
        "Where a matrix may come first, the error drops.  The Un-tone-mapped views then need",
        "no 3D LUT at all (the *matrix + 1D* chains).  The ACES views' *matrix + 3D LUT* files",
        "line the grid up with ACEScg, where the ACES transforms clamp and tone-map, and stop",
        "before the display curve, which is applied exactly afterwards; the LUT is then smooth",
        "except where the output transform clips to the display gamut.  Measured with",
        "`sharprgb luts build --cube-size 65` (files about 8 MB each, so not shipped): p99",
        "0.0036-0.0054, ColorChecker 0.0043-0.012, max 0.016-0.097, greys 9e-4 to 4.9e-3 (the",
        "straight toe under 2^-7 costs the Gamma 2.2 and Rec.1886 powers their darkest greys);",
        "the Sharp Log `.cube` of the same ACES views at 65³: p99 0.014-0.072, ColorChecker",
        "0.0038-0.029, greys 6e-4 to 1.6e-3.",
        "",
        "No 3D LUT of an ACES view reached 2e-3 on every color the display shows, in any",
        "input space tried (Linear Sharp RGB, ACES2065-1, ACEScg, ACEScct, display-linear):",
        "the ACES output transforms clamp to the display gamut after a tone",
        "scale run in ACEScg, and no single grid lines up with both.  Greys:",
        f"within {_format(max((r.grey_error or 0) for r in results if r.kind.startswith('3D')))}"
        f" at {cube_size}³ for the Sharp Log LUTs.  Use the exact CLF/CTF wherever the host",
        "reads one.",
        "",
        "| file | kind | input | output | max | p99 | typical | greys | interior "
        "| interior p99 |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        lines.append(
            f"| `{r.name}` | {r.kind} | {r.input} | {r.output} | {_format(r.max_error)} | "
            f"{_format(r.p99_error)} | {_format(r.typical_error)} | {_format(r.grey_error)} | "
            f"{_format(r.interior_error)} | {_format(r.interior_p99)} |"
        )
    return "\n".join(lines) + "\n"


def read_manifest(folder: str | Path = "luts") -> dict:
    """The manifest :func:`build_luts` wrote in ``folder``."""
    return json.loads((Path(folder) / "manifest.json").read_text(encoding="utf-8"))
