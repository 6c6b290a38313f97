"""Float32 round trips of every invertible space and display/view, on every OCIO release.

``tests/ocio_versions/round_trips.py`` runs in each ``.venv-ocio/<version>`` venv (made by
:func:`test_ocio_versions.venv_python`, side by side) on the committed config and its 2.0
twin: every color space to and from scene_linear and every display/view to and from it,
each way its own processor, with OCIO's default CPU optimisation, with lossless
optimisation and with the default less fast pow (the flags the config tells hosts to use).

The bounds are the ones the config states: :data:`~sharprgb.ocio.definitions.ROUND_TRIP_GOAL`
for every space without a :class:`~sharprgb.ocio.definitions.RoundTrip`, that entry's
numbers (written into the space's description) for the others, and
:data:`~sharprgb.ocio.definitions.FAST_POW_ROUND_TRIP` for OCIO's default optimisation.  A
stated number more than twice the measured one is stale and fails too.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import PyOpenColorIO as ocio
import pytest

from sharprgb.ocio import definitions as d
from sharprgb.ocio.descriptions import HOST_OPTIMIZATION_FLAGS, round_trip_sentence
from test_ocio_versions import VERSIONS, venv_python

REPO = Path(__file__).resolve().parents[1]
MEASURE = Path(__file__).with_name("ocio_versions") / "round_trips.py"
CONFIGS = [REPO / "ocio" / name for name in ("config.ocio", "config-v2.0.ocio")]
UN_TONE_MAPPED = d.VIEW_TRANSFORMS[0].name

#: Stated round trips by measured name: scene spaces, displays and their Un-tone-mapped view.
STATED: dict[str, d.RoundTrip] = {
    **{s.ocio_name: s.round_trip for s in d.SCENE_SPACES if s.round_trip},
    **{display.name: display.round_trip for display in (*d.DISPLAYS, *d.HDR_DISPLAYS)
       if display.round_trip},
    **{f"{display.name} / {view}": display.round_trip
       for display in (*d.DISPLAYS, *d.HDR_DISPLAYS) if display.round_trip
       for view in (UN_TONE_MAPPED, "Un-tone-mapped (203 nits)") if view in display.views},
}


@pytest.fixture(scope="module")
def reports() -> dict[str, dict]:
    """The measurement of each OCIO release, by version."""
    pythons = {version: venv_python(version) for version in VERSIONS}
    environment = {k: v for k, v in os.environ.items() if k != "OCIO_OPTIMIZATION_FLAGS"}
    runs = {
        version: subprocess.Popen(
            [str(python), str(MEASURE), *map(str, CONFIGS)], stdout=subprocess.PIPE,
            stderr=subprocess.PIPE, text=True, env=environment,
        )
        for version, python in pythons.items()
    }
    measured = {}
    for version, run in runs.items():
        stdout, stderr = run.communicate(timeout=600)
        if run.returncode != 0:
            pytest.fail(f"round_trips.py on OCIO {version} failed: {stderr[-800:]}")
        measured[version] = json.loads(stdout)
        assert measured[version]["opencolorio"] == version
    return measured


def _expected_names(config: ocio.Config) -> tuple[set[str], set[str], set[str]]:
    """(spaces, views, skipped) the measurement must cover for ``config``."""
    spaces, skipped = set(), set()
    for name in config.getColorSpaceNames(ocio.SEARCH_REFERENCE_SPACE_ALL, ocio.COLORSPACE_ALL):
        space = config.getColorSpace(name)
        if space.getFamily() == "Output":  # an ACES output transform baked in
            skipped.add(name)
        elif not space.isData():
            spaces.add(name)
    aces_views = {view.name for view in d.VIEW_TRANSFORMS if view.aces_output}
    views = set()
    for display in config.getDisplays():
        for view in config.getViews(display):
            if view in aces_views:
                skipped.add(f"{display} / {view}")
            elif view != d.RAW:
                views.add(f"{display} / {view}")
    return spaces, views, skipped


def _limits(name: str) -> tuple[float, float, float]:
    """(lossless, default, lossless above black) bounds of ``name``."""
    stated = STATED.get(name)
    if stated is None:
        return d.ROUND_TRIP_GOAL, d.FAST_POW_ROUND_TRIP, d.ROUND_TRIP_GOAL
    above = stated.above_black if stated.above_black is not None else stated.lossless
    return stated.lossless, stated.default, above


@pytest.mark.parametrize("version", VERSIONS)
def test_round_trips_meet_the_stated_bounds(reports: dict, version: str) -> None:
    for result in reports[version]["results"]:
        config = ocio.Config.CreateFromFile(result["config"])
        spaces, views, skipped = _expected_names(config)
        assert set(result["spaces"]) == spaces
        assert set(result["views"]) == views
        assert set(result["skipped"]) == skipped  # nothing else is left out as approximate
        assert {"Rec.1886 Rec.709 - Display", "ACEScct", "Sharp Log"} <= spaces
        missed = []
        for name, errors in {**result["spaces"], **result["views"]}.items():
            lossless, default, above = _limits(name)
            checks = [("lossless", lossless), ("no_fast_pow", lossless), ("default", default)]
            if "lossless_above_black" in errors:
                checks.append(("lossless_above_black", above))
            missed += [
                f"{name}: {key} {errors[key]:.3g} > {bound:.3g}"
                for key, bound in checks if errors[key] > bound
            ]
        assert not missed, f"OCIO {version}, {Path(result['config']).name}: {missed}"


def test_stated_numbers_are_the_measured_ones(reports: dict) -> None:
    """Every stated number is within a factor of two of the worst measured one."""
    worst: dict[tuple[str, str], float] = {}
    for report in reports.values():
        for result in report["results"]:
            for name, errors in {**result["spaces"], **result["views"]}.items():
                for key, error in errors.items():
                    worst[name, key] = max(worst.get((name, key), 0.0), error)
    for name, stated in STATED.items():
        numbers = {"lossless": stated.lossless, "default": stated.default}
        if stated.above_black is not None:
            numbers["lossless_above_black"] = stated.above_black
        # a display states one RoundTrip for itself and its un-tone-mapped views: the worst
        # of them sets the number
        peers = [other for other, same in STATED.items() if same is stated]
        for key, number in numbers.items():
            measured = max(worst[peer, key] for peer in peers)
            assert worst[name, key] <= number <= 2 * measured, (
                f"{name}: stated {key} {number:g}, measured {measured:.3g}: update "
                "its RoundTrip in sharprgb/ocio/definitions.py"
            )
    fast = max(error for (name, key), error in worst.items()
               if key == "default" and name not in STATED)
    assert fast <= d.FAST_POW_ROUND_TRIP <= 2 * fast


def test_descriptions_state_the_round_trips() -> None:
    config = ocio.Config.CreateFromFile(str(CONFIGS[0]))
    for name, stated in STATED.items():
        if " / " not in name:
            assert round_trip_sentence(stated) in config.getColorSpace(name).getDescription()
    flags = f"0x{HOST_OPTIMIZATION_FLAGS:X}"
    assert flags == "0xBBC3FC3"  # the same in OCIO 2.2 ... 2.6 (the venvs' enums agree)
    description = " ".join(config.getDescription().split())
    assert f"OCIO_OPTIMIZATION_FLAGS={flags}" in description
    assert "OPTIMIZATION_LOSSLESS" in description


def test_the_stated_flags_make_default_processors_exact(tmp_path: Path) -> None:
    """``OCIO_OPTIMIZATION_FLAGS`` as the config states it turns the fast pow off."""
    script = tmp_path / "probe.py"
    script.write_text(
        "import sys, numpy as np, PyOpenColorIO as ocio\n"
        "c = ocio.Config.CreateFromFile(sys.argv[1])\n"
        "v = np.linspace(0, 1, 1025, dtype=np.float32)[:, None].repeat(3, 1).copy()\n"
        "out = v.copy()\n"
        "name = 'sRGB Encoded Rec.709 (sRGB)'\n"
        "c.getProcessor(name, 'scene_linear').getDefaultCPUProcessor().applyRGB(out)\n"
        "c.getProcessor('scene_linear', name).getDefaultCPUProcessor().applyRGB(out)\n"
        "print(float(np.abs(out - v).max()))\n"
    )
    errors = {}
    for flags in (None, f"0x{HOST_OPTIMIZATION_FLAGS:X}"):
        environment = {k: v for k, v in os.environ.items() if k != "OCIO_OPTIMIZATION_FLAGS"}
        if flags:
            environment["OCIO_OPTIMIZATION_FLAGS"] = flags
        run = subprocess.run([sys.executable, str(script), str(CONFIGS[0])], env=environment,
                             capture_output=True, text=True, timeout=120, check=True)
        errors[flags] = float(run.stdout)
    assert errors[None] > d.ROUND_TRIP_GOAL  # OCIO's fast pow, as stated
    np.testing.assert_array_less(errors[f"0x{HOST_OPTIMIZATION_FLAGS:X}"], 1e-6)
