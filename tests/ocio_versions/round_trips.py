"""Measure float32 round trips of every color space and display/view of OCIO configs.

Standalone (PyOpenColorIO and numpy only), so it runs in each ``.venv-ocio/<version>`` venv.
For every color space that is not data: its values → ``scene_linear`` → its values (for the
scene_linear space itself, → ACES2065-1 and back); for every display/view whose view is not
Raw: display code values → the inverse display/view → ``scene_linear`` → the display/view.
Each direction is its own processor (so OCIO cannot cancel the pair), float32 in and out,
with each optimisation of :data:`OPTIMISATIONS`.  ``OCIO_OPTIMIZATION_FLAGS`` is removed
first: it would override them.  Spaces and views built on an ACES 1.x output transform are
listed as skipped: OCIO inverts those only approximately.

Samples: encoded spaces (encodings ``sdr-video``, ``log``, ``hdr-video``) and display code
values take a grid over [0, 1] whose axis adds steps near black, where float32 errors are
amplified by steep curves, plus a 4096-step grey ramp; linear spaces a grid over [-0.25, 2].

    .venv-ocio/2.2.1/bin/python tests/ocio_versions/round_trips.py ocio/config.ocio ...

Prints one JSON object: the library version and, per config, the max absolute round-trip
error per color space and per ``display / view``, for each optimisation and (encoded
spaces) with lossless optimisation over the samples whose channels are all at least
:data:`ABOVE_BLACK`.
"""

from __future__ import annotations

import json
import os
import sys

os.environ.pop("OCIO_OPTIMIZATION_FLAGS", None)

import numpy as np  # noqa: E402
import PyOpenColorIO as ocio  # noqa: E402 - after the environment is cleaned

#: Encodings whose values are code values in [0, 1].
ENCODED = ("sdr-video", "log", "hdr-video")
NEAR_BLACK = (1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2)
#: Code value from which the ``lossless_above_black`` figure counts samples.
ABOVE_BLACK = 0.03
#: Optimisations measured: OCIO's default, lossless, and the default without fast pow/log/exp.
OPTIMISATIONS = {
    "default": ocio.OPTIMIZATION_DEFAULT,
    "lossless": ocio.OPTIMIZATION_LOSSLESS,
    "no_fast_pow": ocio.OptimizationFlags(
        int(ocio.OPTIMIZATION_DEFAULT) & ~int(ocio.OPTIMIZATION_FAST_LOG_EXP_POW)
    ),
}


def _grid(axis: np.ndarray) -> np.ndarray:
    return np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), -1).reshape(-1, 3)


def encoded_samples(steps: int = 25) -> np.ndarray:
    """A grid over [0, 1] with extra steps near black, and a dense grey ramp (float32)."""
    axis = np.union1d(np.linspace(0.0, 1.0, steps), NEAR_BLACK)
    greys = np.repeat(np.linspace(0.0, 1.0, 4096)[:, None], 3, axis=1)
    return np.concatenate([_grid(axis), greys]).astype(np.float32)


def linear_samples(steps: int = 19) -> np.ndarray:
    """A grid over [-0.25, 2] (float32)."""
    return _grid(np.linspace(-0.25, 2.0, steps)).astype(np.float32)


def _cpu(processor: ocio.Processor, optimisation: str) -> ocio.CPUProcessor:
    if optimisation == "default":
        return processor.getDefaultCPUProcessor()
    return processor.getOptimizedCPUProcessor(
        ocio.BIT_DEPTH_F32, ocio.BIT_DEPTH_F32, OPTIMISATIONS[optimisation]
    )


_MEASURED: dict[tuple, dict[str, float]] = {}


def round_trip_errors(forward: ocio.Processor, inverse: ocio.Processor, values: np.ndarray,
                      encoded: bool) -> dict[str, float]:
    """Max |inverse(forward(values)) - values| per optimisation, each step its own processor.

    Pairs whose processors hold the same ops (OCIO's cache IDs: a display and its
    Un-tone-mapped view, a space in both configs) are measured once.
    """
    key = (forward.getCacheID(), inverse.getCacheID(), id(values), encoded)
    if key not in _MEASURED:
        _MEASURED[key] = _measure_pair(forward, inverse, values, encoded)
    return dict(_MEASURED[key])


def _measure_pair(forward: ocio.Processor, inverse: ocio.Processor, values: np.ndarray,
                  encoded: bool) -> dict[str, float]:
    errors = {}
    for optimisation in OPTIMISATIONS:
        out = values.copy()
        _cpu(forward, optimisation).applyRGB(out)
        _cpu(inverse, optimisation).applyRGB(out)
        error = np.max(np.abs(out - values), axis=1)  # float32 differences of close values
        errors[optimisation] = float(error.max())
        if encoded and optimisation == "lossless":
            errors["lossless_above_black"] = float(error[_above_black(values)].max())
    return errors


_ABOVE_BLACK_MASKS: dict[int, np.ndarray] = {}


def _above_black(values: np.ndarray) -> np.ndarray:
    if id(values) not in _ABOVE_BLACK_MASKS:
        _ABOVE_BLACK_MASKS[id(values)] = values.min(axis=1) >= ABOVE_BLACK
    return _ABOVE_BLACK_MASKS[id(values)]


def _approximate_inverse(text: str) -> bool:
    """True for transforms OCIO inverts only approximately (the ACES 1.x output transforms)."""
    return "ACES-OUTPUT" in text


ENCODED_SAMPLES = encoded_samples()
LINEAR_SAMPLES = linear_samples()


def measure(config: ocio.Config) -> dict:
    encoded, linear = ENCODED_SAMPLES, LINEAR_SAMPLES
    spaces, views, skipped = {}, {}, []
    scene_linear = config.getColorSpace("scene_linear").getName()
    scene_reference = config.getColorSpace("aces_interchange")  # any scene space will do
    for name in config.getColorSpaceNames(ocio.SEARCH_REFERENCE_SPACE_ALL, ocio.COLORSPACE_ALL):
        space = config.getColorSpace(name)
        if space.isData():
            continue
        if _approximate_inverse(str(space)):
            skipped.append(name)
            continue
        hub = scene_linear
        if name == scene_linear:
            hub = scene_reference.getName()
        is_encoded = space.getEncoding() in ENCODED
        spaces[name] = round_trip_errors(
            config.getProcessor(name, hub), config.getProcessor(hub, name),
            encoded if is_encoded else linear, is_encoded,
        )
    for display in config.getDisplays():
        for view in config.getViews(display):
            target = config.getDisplayViewColorSpaceName(display, view)
            if target == ocio.OCIO_VIEW_USE_DISPLAY_NAME:
                target = display
            if config.getColorSpace(target).isData():
                continue
            view_transform = config.getDisplayViewTransformName(display, view)
            if view_transform and _approximate_inverse(
                str(config.getViewTransform(view_transform))
            ):
                skipped.append(f"{display} / {view}")
                continue
            forward = ocio.DisplayViewTransform(scene_linear, display, view)
            inverse = ocio.DisplayViewTransform(scene_linear, display, view,
                                                direction=ocio.TRANSFORM_DIR_INVERSE)
            views[f"{display} / {view}"] = round_trip_errors(
                config.getProcessor(inverse), config.getProcessor(forward), encoded, True
            )
    return {"spaces": spaces, "views": views, "skipped": skipped}


def main(paths: list[str]) -> int:
    results = []
    for path in paths:
        config = ocio.Config.CreateFromFile(path)
        results.append({"config": path, **measure(config)})
    print(json.dumps({"opencolorio": ocio.__version__, "results": results}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
