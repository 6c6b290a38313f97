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
range (-12..+3 or -14..+2 stops) nor a power-law shaper changed it, and cutting the range to
the un-tone-mapped views' +2 stops breaks over-exposed saturated colors.  The cause is the
matrix: with Sharp-to-display primaries applied before a display-linear log shaper (which a
.cube cannot hold), a 33³ LUT for sRGB or Display P3 Un-tone-mapped is within 1e-3 on every
color.  Greys and mild colors interpolate smoothly.  33³ is shipped (about 30 MB): 65³
quarters the grey error but makes the folder 150 MB (``--cube-size 65`` bakes it).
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

#: Edge length of the shipped 3D LUTs (33³ keeps luts/ near 30 MB; 65³ would be 150 MB).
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
        For ``matrix + 1D``: the files to apply before this one, in order.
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


def _spi1d_shaper(config: ocio.Config) -> str:
    low, high = shaper_range(config)
    ramp = np.linspace(low, high, SHAPER_SIZE)
    encoded = _apply(_cpu(config, d.SCENE_LINEAR, d.SHARP_LOG), np.repeat(ramp[:, None], 3, 1))
    lines = [
        "Version 1",
        f"From {low:.9g} {high:.9g}",
        f"Length {SHAPER_SIZE}",
        "Components 1",
        "{",
        *(f"    {value:.7f}" for value in encoded[:, 0]),
        "}",
        "",
    ]
    return "\n".join(lines)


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
    #: Files applied, each as its own FileTransform, before this one (matrix + 1D chains).
    chain: tuple[str, ...] = ()
    #: The config's transform a matrix or the display shaper is measured against.
    reference: ocio.Transform | None = None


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
        for view in display.views:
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
            split = matrix_and_curve(processor)
            if split is None:  # the ACES views: no matrix + per-channel curve exists
                continue
            matrix, curve = split
            stem = lut_stem(display.name, view)
            values = np.array(matrix.getMatrix()).reshape(4, 4)[:3, :3]
            texts.append(LutText(f"{stem}.spimtx", _spimtx(values), "matrix", d.SCENE_LINEAR,
                                 f"{display.name}, {DISPLAY_LINEAR}", reference=matrix))
            texts.append(LutText(f"{stem}.spi1d", _display_curve(config, curve, shaper),
                                 "matrix + 1D", d.SCENE_LINEAR, label, display.name, view,
                                 chain=(f"{stem}.spimtx", DISPLAY_SHAPER)))
    to_log = config.getProcessor(d.SCENE_LINEAR, d.SHARP_LOG)
    texts.append(LutText("sharp_log.spi1d", _spi1d_shaper(config), "shaper", d.SCENE_LINEAR,
                         d.SHARP_LOG))
    texts.append(LutText("sharp_log.clf", _exact_clf(config, to_log), "exact", d.SCENE_LINEAR,
                         d.SHARP_LOG))
    exponent = ocio.ExponentTransform([DISPLAY_SHAPER_POWER] * 3 + [1],
                                      direction=ocio.TRANSFORM_DIR_INVERSE)
    texts.append(LutText(DISPLAY_SHAPER, shaper_text, "shaper", DISPLAY_LINEAR, DISPLAY_SHAPED,
                         reference=exponent))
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
        display_ramp = np.linspace(1e-4, 1.0, 20001)
        self.display_ramp = np.repeat(display_ramp[:, None], 3, axis=1).astype(np.float32)
        axis = np.linspace(0.0, 4.0, 17)
        self.cube = np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), -1).reshape(-1, 3)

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
        if lut.display is not None:
            grid_ref, typical_ref, showable, interior = self._display_reference(
                lut.display, lut.view)
            log_input = lut.input == d.SHARP_LOG
            grid = self.inputs["grid_log" if log_input else "grid_linear"]
            typical = self.inputs["typical_log" if log_input else "typical_linear"]
            for step in before:
                grid, typical = _apply(step, grid), _apply(step, typical)
            grid_out = _apply(cpu, grid)
            max_error, p99 = _errors(grid_out, grid_ref, showable, clip=True)
            interior_error, interior_p99 = _errors(grid_out, grid_ref, interior, clip=True)
            typical_out = _apply(cpu, typical)
            typical_error, _ = _errors(typical_out, typical_ref, None, clip=True)
            greys = self.inputs["greys"]
            grey_error, _ = _errors(typical_out[greys], typical_ref[greys], None, clip=True)
            if lut.chain:  # no LUT cells: "interior" means nothing for 1D tables
                interior_error = interior_p99 = None
            return max_error, p99, typical_error, grey_error, interior_error, interior_p99
        if lut.reference is not None:
            values = self.cube if lut.kind == "matrix" else self.display_ramp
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
                                   chain=list(lut.chain) or None))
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
        "  can hold it; use the exact `*.ctf` (or the 3D LUTs).",
        "* OCIO 2.x, Flame and other CLF readers: `*.clf`, exact (one matrix and the display",
        "  curve); the ACES views, whose fixed functions CLF cannot express, as exact `*.ctf`.",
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
        "* *matrix + 1D*: the same grid and colors through the three files, each read by OCIO",
        "  as its own FileTransform (as host nodes apply them).",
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
        "using a power-law shaper did not help.  The matrix is the cause: applying the",
        "Sharp-to-display matrix first, then a display-linear log shaper (a .cube cannot hold",
        "a matrix), a 33³ LUT for sRGB or Display P3 Un-tone-mapped is within 1e-3 on every",
        "color; the *matrix + 1D* chains take that route to its end and need no 3D LUT at all.",
        "Greys are smooth: within about",
        f"{_format(max((r.grey_error or 0) for r in results))}"
        f" at {cube_size}³ (5e-4 to 1.6e-3 at 65³; `sharprgb luts build --cube-size 65` bakes",
        "those, about 150 MB in all).  Use the exact CLF/CTF wherever the host reads one.",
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
