"""Check OCIO configs with whatever PyOpenColorIO this interpreter has (standalone: stdlib only).

For each config: load it with OCIO's log captured, ``validate()``, build a CPU processor for
every color space to and from the reference, every display/view, look and named transform,
then run ``ociocheck`` from the same ``bin`` folder when the wheel ships it (2.3 and later).
Any exception, any logged warning or error, or an ociocheck failure is a problem.

    .venv-ocio/2.2.1/bin/python tests/ocio_versions/check_config.py ocio/config.ocio ...

Prints one JSON object (library version, per-config problems) and exits 1 on any problem.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import PyOpenColorIO as ocio


def check_processors(config: ocio.Config) -> list[str]:
    problems = []
    reference = config.getColorSpace("cie_xyz_d65_interchange")
    spaces = config.getColorSpaceNames(ocio.SEARCH_REFERENCE_SPACE_ALL, ocio.COLORSPACE_ALL)
    scene = config.getColorSpace("aces_interchange").getName()
    for name in spaces:
        other = scene
        if config.getColorSpace(name).getReferenceSpaceType() == ocio.REFERENCE_SPACE_DISPLAY:
            other = reference.getName()
        for source, target in ((name, other), (other, name)):
            try:
                cpu = config.getProcessor(source, target).getDefaultCPUProcessor()
                cpu.applyRGB([0.18, 0.5, 0.9])
            except Exception as error:  # noqa: BLE001 - report every failure
                problems.append(f"processor {source} -> {target}: {error}")
    displays = config.getActiveDisplays()  # a string before 2.5, an iterator from 2.5
    displays = displays.split(", ") if isinstance(displays, str) else list(displays)
    for display in displays:
        for view in config.getViews(display):
            try:
                transform = ocio.DisplayViewTransform("scene_linear", display, view)
                config.getProcessor(transform).getDefaultCPUProcessor().applyRGB([0.18] * 3)
            except Exception as error:  # noqa: BLE001
                problems.append(f"view {display} / {view}: {error}")
    for look in config.getLookNames():
        try:
            transform = ocio.LookTransform("scene_linear", "scene_linear", look)
            config.getProcessor(transform).getDefaultCPUProcessor().applyRGB([0.18] * 3)
        except Exception as error:  # noqa: BLE001
            problems.append(f"look {look}: {error}")
    for name in config.getNamedTransformNames():
        try:
            transform = config.getNamedTransform(name).getTransform(ocio.TRANSFORM_DIR_FORWARD)
            config.getProcessor(transform).getDefaultCPUProcessor().applyRGB([0.18] * 3)
        except Exception as error:  # noqa: BLE001
            problems.append(f"named transform {name}: {error}")
    return problems


def check_config(path: str) -> dict:
    messages: list[str] = []
    ocio.SetLoggingFunction(lambda message: messages.append(message.strip()))
    problems: list[str] = []
    version = None
    try:
        config = ocio.Config.CreateFromFile(path)
        version = f"{config.getMajorVersion()}.{config.getMinorVersion()}"
        config.validate()
        problems += check_processors(config)
    except Exception as error:  # noqa: BLE001
        problems.append(f"{type(error).__name__}: {error}")
    finally:
        ocio.ResetToDefaultLoggingFunction()
    problems += [f"OCIO log: {m}" for m in messages if m]

    ociocheck = os.path.join(os.path.dirname(sys.executable), "ociocheck")
    status = "absent"
    if os.path.exists(ociocheck):
        run = subprocess.run(
            [ociocheck, "--iconfig", path], capture_output=True, text=True, timeout=120
        )
        output = run.stdout + run.stderr
        bad = [
            line.strip() for line in output.splitlines()
            if "error" in line.lower() or "warning" in line.lower()
        ]
        status = "passed"
        if run.returncode != 0 or bad or "passed" not in output:
            status = "failed"
            problems.append(f"ociocheck rc={run.returncode}: " + "; ".join(bad[:5]))
    return {"config": path, "profile": version, "ociocheck": status, "problems": problems}


def main(paths: list[str]) -> int:
    results = [check_config(path) for path in paths]
    print(json.dumps({"opencolorio": ocio.__version__, "results": results}, indent=1))
    return 1 if any(r["problems"] for r in results) else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
