"""Cycles (headless Blender) as a validation backend, its colors set by the sharprgb add-on.

Blender runs :mod:`blender_job` in a ``bpy`` venv as one long-lived subprocess: it installs
the extension zip ``sharprgb blender package`` builds, builds the scene from the same
triangles, shading normals, camera and lamps the other backends use, and renders on request.
Every color goes in as a palette JSON document (:func:`~.scene_job.palette_document`, from
the same :class:`~sharprgb.render.shading.RGBTables` the other backends render) through the
add-on's operators, in the working space of the rendering space (Blender 5.x; 4.x renders in
the config's scene_linear only).  Cycles renders on the CPU to float EXR with a fixed sample
count and seed, no denoising, no adaptive sampling, no clamping.

Transport (:attr:`CyclesSettings.max_depth`): by default direct light plus one specular bounce
(``max_bounces`` 1, diffuse 0, glossy 1), the transport of the pyrender backend, whose exact
spectral reference it is compared with; the pixel filter is then a Gaussian 0.01 pixel wide,
so every sample goes through the pixel centre pyrender shades (measured: Cycles' box filter
spreads samples over the whole pixel at any width).  Noise: per lighting and white, one
compared image is rendered again with another seed, and the ΔE between the two is the noise
floor (:meth:`CyclesBackend.second_render`).  With interreflections (``max_depth`` > 2) the
reference is the Mitsuba backend's spectral path tracing of the same depth and one-pixel box
filter, and the noise floor that reference's own (two seeds), as in the Mitsuba backend.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import tempfile
import time
import weakref
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sharprgb.errors import SharpRGBError
from sharprgb.render.backends import Frame
from sharprgb.render.cycles.scene_job import (
    check_renderable,
    palette_document,
    palette_label,
    scene_description,
)
from sharprgb.render.scene import Scene
from sharprgb.render.shading import RGBTables
from sharprgb.spaces import get_space

__all__ = ["QUALITY", "CyclesSettings", "CyclesBackend", "bpy_versions", "bpy_python"]

#: Samples per pixel of ``--quality``.
QUALITY: dict[str, int] = {"test": 16, "preview": 64, "final": 1024}

#: How the add-on builds a metal (:attr:`CyclesSettings.metal_model`): the Principled BSDF
#: with F0 and the F82 tint, or the Metallic BSDF's Physical Conductor with a per-channel
#: n, k fitted to the prefiltered Fresnel curve (Blender 4.3 and later).
METAL_MODELS = ("F82", "PHYSICAL_CONDUCTOR")

#: What the backend prints before a protocol line (see :mod:`blender_job`).
PREFIX = "SHARPRGB "

_JOB_SCRIPT = Path(__file__).with_name("blender_job.py")
_MAKE_VENVS = "make bpy-venvs (or: python tests/bpy_venvs.py)"


def _venv_roots() -> list[Path]:
    roots = []
    if os.environ.get("SHARPRGB_BPY_VENVS"):
        roots.append(Path(os.environ["SHARPRGB_BPY_VENVS"]))
    roots.append(Path(__file__).resolve().parents[4] / ".venv-bpy")  # a source checkout
    roots.append(Path.cwd() / ".venv-bpy")
    return list(dict.fromkeys(roots))


def _version_key(version: str) -> tuple:
    return tuple(int(part) if part.isdigit() else 0 for part in re.split(r"[.+-]", version))


def bpy_versions() -> dict[str, Path]:
    """The ``bpy`` venvs found: version → interpreter, oldest first.

    Looked for in ``$SHARPRGB_BPY_VENVS``, the checkout's ``.venv-bpy/`` and ``./.venv-bpy/``
    (``<root>/<version>/bin/python``).
    """
    found: dict[str, Path] = {}
    for root in _venv_roots():
        if root.is_dir():
            for venv in root.iterdir():
                python = venv / "bin" / "python"
                if python.exists() and venv.name not in found:
                    found[venv.name] = python
    return dict(sorted(found.items(), key=lambda item: _version_key(item[0])))


def bpy_python(version: str | None = None) -> tuple[str, Path]:
    """(version, interpreter) of the ``bpy`` venv of ``version`` (``None``: the newest)."""
    found = bpy_versions()
    if not found:
        roots = ", ".join(str(r) for r in _venv_roots())
        raise SharpRGBError(f"no bpy venv found (looked in {roots}); make them with "
                            f"{_MAKE_VENVS}, or point $SHARPRGB_BPY_VENVS at a folder of them")
    if version is None:
        version = next(reversed(found))
    if version not in found:
        raise SharpRGBError(f"--blender-version {version}: no bpy venv of that version (found: "
                            f"{', '.join(found)}); make it with {_MAKE_VENVS}")
    return version, found[version]


@dataclass(frozen=True)
class CyclesSettings:
    """How the Cycles backend renders.

    Attributes
    ----------
    resolution
        Image width in pixels.
    spp
        Cycles samples per pixel of every render.
    blender_version
        The ``bpy`` venv to run (``None``: the newest found).
    filter_width
        Width in pixels of Cycles' Gaussian pixel filter (0.01: the pixel centre, as pyrender),
        direct light only.
    max_depth
        Path depth as Mitsuba counts it: 2 (default) is direct light plus one mirror bounce,
        the pyrender backend's transport; more is global illumination with ``max_depth - 1``
        bounces of every kind and a one-pixel box filter, the Mitsuba backend's.
    threads
        Render threads (0: Blender's choice, every core).
    display_white
        The display white of the palettes (as the tables were made).
    metal_model
        How metals are built (:data:`METAL_MODELS`): ``F82`` (Principled BSDF, Base Color F0
        and Specular Tint) or ``PHYSICAL_CONDUCTOR`` (Metallic BSDF, per-channel IOR and
        Extinction fitted without scale; Blender 4.3+).
    """

    resolution: int = 128
    spp: int = 64
    blender_version: str | None = None
    filter_width: float = 0.01
    max_depth: int = 2
    threads: int = 0
    display_white: str = "D65"
    metal_model: str = "F82"

    def __post_init__(self) -> None:
        if self.metal_model not in METAL_MODELS:
            raise SharpRGBError(f'Cycles metal model "{self.metal_model}" is not one of '
                                f"{', '.join(METAL_MODELS)}")

    @property
    def direct(self) -> bool:
        """Whether the transport is direct light and one mirror bounce (pyrender's)."""
        return self.max_depth <= 2

    @property
    def transport(self) -> str:
        """The transport, in words, for ``results.json``."""
        if self.direct:
            return "direct light and one specular bounce"
        return f"global illumination, {self.max_depth - 1} bounces"

    def cycles(self) -> dict:
        """The Cycles settings ``blender_job`` applies (see :attr:`max_depth`)."""
        if self.direct:
            return {"spp": self.spp, "filter": "GAUSSIAN", "filter_width": self.filter_width,
                    "max_bounces": 1, "diffuse_bounces": 0, "glossy_bounces": 1,
                    "threads": self.threads}
        bounces = self.max_depth - 1
        return {"spp": self.spp, "filter": "BOX", "filter_width": 1.0, "max_bounces": bounces,
                "diffuse_bounces": bounces, "glossy_bounces": bounces, "threads": self.threads}


class _Blender:
    """The Blender subprocess: one JSON job per line in, one protocol line per job out."""

    def __init__(self, python: Path, addon_zip: Path, config: Path, folder: Path) -> None:
        self.log = folder / "blender.log"
        environment = {key: value for key, value in os.environ.items()
                       if key not in ("OCIO", "BLENDER_OCIO")}
        environment["OCIO"] = str(config)
        environment["BLENDER_USER_RESOURCES"] = str(folder / "user")
        with open(self.log, "wb") as log:
            self.process = subprocess.Popen(
                [str(python), str(_JOB_SCRIPT), str(addon_zip)], stdin=subprocess.PIPE,
                stdout=subprocess.PIPE, stderr=log, text=True, env=environment, cwd=folder)

    def read(self) -> dict:
        """The next protocol line (Blender's own output is skipped, kept in the log)."""
        with open(self.log, "a", encoding="utf-8") as log:
            for line in self.process.stdout:
                if line.startswith(PREFIX):
                    answer = json.loads(line[len(PREFIX):])
                    if "error" in answer:
                        why = _one_line(answer["error"])
                        raise SharpRGBError(f"Cycles backend: Blender: {why}")
                    return answer
                log.write(line)
        self.process.wait()
        tail = self.log.read_text(encoding="utf-8", errors="replace").splitlines()[-3:]
        raise SharpRGBError(f"Cycles backend: Blender exited {self.process.returncode}: "
                            f"{_one_line(chr(10).join(tail))}")

    def ask(self, job: dict) -> dict:
        """Send one job and wait for its answer."""
        try:
            self.process.stdin.write(json.dumps(job) + "\n")
            self.process.stdin.flush()
        except BrokenPipeError:
            pass  # read() says why Blender stopped
        return self.read()


def _one_line(text: str) -> str:
    return " | ".join(line.strip() for line in str(text).splitlines() if line.strip())


def _shutdown(process: subprocess.Popen, folder: Path) -> None:
    if process.poll() is None:
        process.stdin.close()
        try:
            process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
    shutil.rmtree(folder, ignore_errors=True)


class CyclesBackend:
    """Cycles renders against another backend's spectral reference (see the module docstring).

    Parameters
    ----------
    settings
        Resolution, samples, Blender version.
    reference
        The backend whose spectral reference (and pixel surfaces and light classes) the
        renders are compared with, at the same resolution: a
        :class:`~sharprgb.render.backends.PyrenderBackend` for direct light, a
        :class:`~sharprgb.render.mitsuba.backend.MitsubaBackend` of the same depth for
        interreflections.
    addon_zip
        The extension zip (``sharprgb blender package``) Blender installs.
    config
        The OCIO config Blender starts with (the Blender build of the sharprgb config).
    """

    name = "cycles"
    noise_method = ("every compared Cycles render of the first space of each lighting and white "
                    "rendered again with another seed; ΔE between the two (the reference is "
                    "exact); differences between table cells below the worst of these are ties")

    def __init__(self, settings: CyclesSettings, reference, addon_zip: str | Path,
                 config: str | Path) -> None:
        self.settings = settings
        self.reference = reference
        self.version, python = bpy_python(settings.blender_version)
        for label, path in (("extension zip", addon_zip), ("OCIO config", config)):
            if not Path(path).is_file():
                raise SharpRGBError(f"Cycles backend: {label} {path} does not exist")
        self.folder = Path(tempfile.mkdtemp(prefix="sharprgb-cycles-"))
        start = time.perf_counter()
        self.blender = _Blender(python, Path(addon_zip).resolve(), Path(config).resolve(),
                                self.folder)
        self._finalizer = weakref.finalize(self, _shutdown, self.blender.process, self.folder)
        self.info = self.blender.read()
        if self.info["config_error"]:
            self.close()
            raise SharpRGBError(f"Cycles backend: Blender did not load the sharprgb config "
                                f"{config}: {self.info['config_error']}")
        self.working_spaces = self._working_spaces()
        self.scene: Scene | None = None
        self._renders: dict[tuple, tuple[np.ndarray, float]] = {}
        self._palettes: dict[tuple, Path] = {}
        self.conductor_fits: dict[tuple, dict] = {}
        self.timings: dict[str, float] = {"blender_start_s": time.perf_counter() - start,
                                          "cycles_render_s": 0.0, "cycles_job_s": 0.0}

    def _working_spaces(self) -> dict[str, str]:
        """Rendering space key → the Blender working space it renders in."""
        offered = self.info["working_spaces"] or [self.info["scene_linear"]]
        spaces = {}
        for key in ("srgb", "sharp", "acescg", "rec2020"):  # the report's order
            space = get_space(key)
            name = next((n for n in (space.ocio_name, *space.aliases) if n in offered), None)
            if name is not None:
                spaces[space.key] = name
        return spaces

    @property
    def spaces(self) -> tuple[str, ...]:
        """Rendering space keys this Blender renders in (its working spaces)."""
        return tuple(self.working_spaces)

    def check_spaces(self, spaces) -> None:
        """Raise :class:`SharpRGBError` for a rendering space this Blender cannot work in."""
        for name in spaces:
            key = get_space(name).key
            if key not in self.working_spaces:
                raise SharpRGBError(
                    f"--spaces {name}: Blender {self.info['blender']} renders in "
                    f"{', '.join(self.spaces)} only (its working spaces with this config)")

    def close(self) -> None:
        """Stop Blender and remove the work folder."""
        self._finalizer()

    # -- set-up -------------------------------------------------------------------------
    def prepare(self, scene: Scene, progress) -> Frame:
        """The reference's view (surfaces, light classes) and the scene built in Blender."""
        check_renderable(scene)
        frame = self.reference.prepare(scene, progress)
        self.scene = scene
        width, height = scene.camera.size(self.settings.resolution)
        if (width, height) != (frame.width, frame.height):
            raise SharpRGBError("Cycles backend: the reference renders another image size")
        path = scene_description(scene, width, height, self.settings.cycles(), self.folder)
        self.blender.ask({"scene": str(path)})
        settings = {"backend": self.name, "spp": self.settings.spp,
                    "reference": self.reference.name, "blender": self.info["blender"],
                    "ocio": self.info["ocio"], "transport": self.settings.transport,
                    **{k: v for k, v in self.settings.cycles().items() if k != "spp"},
                    "working_spaces": self.working_spaces, "denoising": False,
                    "seeds": {"render": 0, "noise floor": 1},
                    "metal_model": self.settings.metal_model}
        return Frame(frame.width, frame.height, frame.surface, frame.pixel_lights,
                     frame.geometry, frame.spectral, settings)

    def references(self, light_sets, progress) -> list[np.ndarray]:
        """The reference backend's spectral XYZ."""
        start = time.perf_counter()
        references = self.reference.references(light_sets, progress)
        self.timings["reference_s"] = time.perf_counter() - start
        return references

    def second_references(self, light_sets):
        """The reference backend's second reference (``None`` for pyrender's exact one)."""
        return self.reference.second_references(light_sets)

    # -- rendering ----------------------------------------------------------------------
    def has_conductor_node(self) -> bool:
        """Whether this Blender has the Metallic BSDF (its Physical Conductor): 4.3 and later."""
        return _version_key(self.info["blender"]) >= (4, 3)

    def _palette(self, tables: RGBTables, model: str) -> Path:
        physical = model == "PHYSICAL_CONDUCTOR"
        key = (tables.key, physical)
        if key not in self._palettes:
            path = self.folder / f"palette_{len(self._palettes):03d}.json"
            fits: dict = {}
            document = palette_document(self.scene, tables, self.settings.display_white,
                                        conductor=physical, fits=fits)
            for name, fit in fits.items():
                self.conductor_fits[(*tables.key, name)] = {
                    "material": name, "space": tables.space, "method": tables.method,
                    "dominant": tables.dominant, "adapt_in": tables.cat, "scale": False,
                    **fit.to_json()}
            path.write_text(json.dumps(document), encoding="utf-8")
            self._palettes[key] = path
        return self._palettes[key]

    def _lamp_render(self, tables: RGBTables, light: int, seed: int, model: str | None = None
                     ) -> tuple[np.ndarray, float]:
        """One lamp on, colored by the add-on from the palette of ``tables``."""
        model = model or self.settings.metal_model
        if model == "PHYSICAL_CONDUCTOR" and not self.has_conductor_node():
            raise SharpRGBError(f"Cycles backend: Blender {self.info['blender']} has no Metallic "
                                "BSDF (Physical Conductor needs 4.3 or later); use the F82 "
                                "metal model")
        key = (tables.key, light, seed, model)
        if key not in self._renders:
            if tables.space not in self.working_spaces:
                self.check_spaces([tables.space])
            output = self.folder / f"render_{len(self._renders):04d}.exr"
            start = time.perf_counter()
            answer = self.blender.ask({
                "palette": str(self._palette(tables, model)),
                "illuminant": palette_label(tables), "metal_model": model,
                "working_space": self.working_spaces[tables.space] if self.info[
                    "working_spaces"] else "",
                "lights": [self.scene.lights[light].name], "seed": seed,
                "output": str(output)})
            image = _read_exr(output, self.scene.camera.size(self.settings.resolution))
            output.unlink()
            self.timings["cycles_job_s"] += time.perf_counter() - start
            self.timings["cycles_render_s"] += answer["seconds"]
            self._renders[key] = (image, answer["seconds"])
        return self._renders[key]

    def render(self, tables: RGBTables, lights: tuple[int, ...], metal_model: str | None = None
               ) -> np.ndarray:
        """A Cycles image (P, 3) in ``tables.space`` with the lamps ``lights`` on.

        Light transport is linear in the lamps, so the image is the sum of one render per
        lamp (each lamp colored by the add-on): the same image as one render with all of
        them on, without Cycles' random choice of a lamp per sample, and one lamp's render
        serves every lighting that includes it.  ``metal_model``: how metals are built
        (``None``: :attr:`CyclesSettings.metal_model`).
        """
        return sum(self._lamp_render(tables, i, 0, metal_model)[0] for i in lights)

    def second_render(self, tables: RGBTables, lights: tuple[int, ...],
                      metal_model: str | None = None) -> np.ndarray:
        """The same image from renders with another seed: the noise floor's second image."""
        return sum(self._lamp_render(tables, i, 1, metal_model)[0] for i in lights)

    def render_seconds(self, tables: RGBTables, lights: tuple[int, ...]) -> float:
        """Seconds Cycles reported for the (shared) renders :meth:`render` summed."""
        return sum(self._lamp_render(tables, i, 0)[1] for i in lights)


def _read_exr(path: Path, size: tuple[int, int]) -> np.ndarray:
    """The EXR's RGB as (P, 3) float64, row 0 at the top."""
    import OpenImageIO as oiio

    image = oiio.ImageInput.open(str(path))
    if image is None:
        raise SharpRGBError(f"Cycles backend: cannot read {path}: {oiio.geterror()}")
    try:
        pixels = image.read_image(format="float")
    finally:
        image.close()
    width, height = size
    if pixels is None or pixels.shape[:2] != (height, width):
        raise SharpRGBError(f"Cycles backend: {path} is not a {width}x{height} image")
    return np.asarray(pixels[..., :3], dtype=np.float64).reshape(-1, 3)
