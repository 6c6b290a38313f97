"""The Cycles pictures of docs/blender.md: ward2002 rendered in Blender, naive and prefiltered.

One command, ``sharprgb artifacts --only cycles-figures``, runs ``sharprgb validate --backend
cycles`` at :data:`CYCLES_DOC_SETTINGS` (every color set by the extension's operators, Cycles
CPU, direct light) and writes under ``docs/images/blender/``:

* ``tungsten.png``: the spectral reference, the naive and the prefiltered Cycles render under
  tungsten light, and the ΔE94 maps of the two renders (one picture, side by side);
* ``results.json`` and ``table.md`` of that run;
* ``inputs.sha256``: the digest of what the pictures depend on (settings, scene file, the
  Cycles backend and the extension's code, the Blender build of the config, the bpy
  version).  The test suite recomputes it, so a change without a regeneration is caught
  without starting Blender.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import tempfile
from importlib import metadata, resources
from pathlib import Path

from sharprgb.io_utils import atomic_write

__all__ = ["CYCLES_DOC_SETTINGS", "FOLDER", "PICTURE", "inputs_digest", "write_cycles_doc"]

#: What the committed pictures are rendered with.
CYCLES_DOC_SETTINGS = {"scene": "ward2002", "resolution": 128, "spp": 64,
                       "blender_version": "5.0.1", "spaces": ["sharp"]}
FOLDER = Path("images") / "blender"
PICTURE = "tungsten.png"

#: The code the pictures depend on, relative to the sharprgb package.
_SOURCES = ("render/cycles/backend.py", "render/cycles/scene_job.py",
            "render/cycles/blender_job.py", "render/shading.py", "render/scene_model.py",
            "render/scene_shapes.py", "blender/operators.py", "blender/scene_edits.py",
            "blender/colors.py", "blender/palette_file.py")


def inputs_digest(settings: dict = CYCLES_DOC_SETTINGS) -> str:
    """SHA-256 over the settings, the scene file, the deciding modules, config and bpy."""
    package = resources.files("sharprgb")
    digest = hashlib.sha256(json.dumps(settings, sort_keys=True).encode())
    digest.update((package / "data" / "scenes" / f"{settings['scene']}.toml").read_bytes())
    for name in _SOURCES:
        digest.update(name.encode())
        digest.update((package / name).read_bytes())
    from sharprgb.commands.blender import default_config

    config = default_config()
    digest.update(config.read_bytes() if config is not None else b"no config")
    digest.update(f"bpy=={settings['blender_version']}".encode())
    digest.update(f"numpy=={metadata.version('numpy')}".encode())
    return digest.hexdigest()


def _panel(temp: Path, path: Path) -> None:
    """Reference, naive, prefiltered and the two ΔE94 maps of the tungsten rows, in a row."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    images = temp / "images"
    shown = [("spectral reference", images / "reference_tungsten_A-white.png"),
             ("Cycles, naive", images / "tungsten_naive_sharp.png"),
             ("Cycles, prefiltered for A", images / "tungsten_prefiltered_sharp.png")]
    with plt.style.context("default"):
        figure, axes = plt.subplots(1, 4, figsize=(12, 3.4), constrained_layout=True)
        for axis, (title, source) in zip(axes[:3], shown, strict=True):
            axis.imshow(plt.imread(source), interpolation="nearest")
            axis.set_title(title, fontsize=9)
            axis.set_axis_off()
        axes[3].imshow(plt.imread(temp / "figures" / "de94_tungsten.png"))
        axes[3].set_title("ΔE94 per method and space", fontsize=9)
        axes[3].set_axis_off()
        figure.suptitle("ward2002 under tungsten light (CIE A) in Blender's Cycles, every color "
                        "set by the sharprgb extension", fontsize=10)
        with atomic_write(path, "wb") as handle:
            figure.savefig(handle, format="png", dpi=90, metadata={"Software": None})
        plt.close(figure)


def write_cycles_doc(docs: str | Path = "docs",
                     settings: dict = CYCLES_DOC_SETTINGS) -> list[Path]:
    """Run the Cycles validation and write its pictures and numbers into ``docs``."""
    from sharprgb.cli import main
    from sharprgb.errors import SharpRGBError

    folder = Path(docs) / FOLDER
    folder.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    with tempfile.TemporaryDirectory() as temp:
        status = main(["validate", "--backend", "cycles", "--scene", settings["scene"],
                       "--resolution", str(settings["resolution"]), "--spp",
                       str(settings["spp"]), "--blender-version", settings["blender_version"],
                       "--spaces", ",".join(settings["spaces"]), "--quiet", "--out", temp])
        if status not in (0, 1):
            raise SharpRGBError(f"the Cycles validation failed (exit {status})")
        _panel(Path(temp), folder / PICTURE)
        written.append(folder / PICTURE)
        for name in ("results.json", "table.md"):
            with atomic_write(folder / name, "wb") as handle, open(Path(temp) / name, "rb") as data:
                shutil.copyfileobj(data, handle)
            written.append(folder / name)
    with atomic_write(folder / "inputs.sha256") as handle:
        handle.write(inputs_digest(settings) + "\n")
    written.append(folder / "inputs.sha256")
    return written
