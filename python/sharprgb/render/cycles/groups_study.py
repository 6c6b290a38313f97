"""The add-on's light groups measured: its compositor output against the spectral reference.

``sharprgb validate --backend cycles`` measures per-illuminant light groups by summing per-lamp
renders in numpy; this study measures what an artist gets from the extension instead.  For the
ward2002 scene under both lamps it writes one palette per lamp spectrum (A, FL2; each
swatch with its light-group values for the other lamp's dominance, as ``sharprgb palette
--secondary`` writes them), runs
:mod:`groups_job` in headless Blender (Load Palette, Apply Palette for the dominant A, Set Lamp
Colors, Set Up Light Groups; Physical Conductor metals where Blender has the Metallic BSDF,
F82 on 4.2), renders the compositor's output (seeds 0 and 1) and compares it with the pyrender
backend's exact spectral reference, and beside it the ``validate`` rows of the same settings.

White: the add-on colors the lamps for the dominant illuminant, so its sum is the spectral
image balanced from **A's white** (in Sharp, von Kries is diagonal); it is compared with the
reference balanced from A, as validate's "both, prefiltered, A dominant" row.  Validate's
groups row balances from the lamps' *combined* white instead; for an apples-to-apples
comparison each image is also taken to the other white (one exact 3×3 von Kries step,
:func:`rebalance`) and compared there.

``sharprgb artifacts --only cycles-light-groups`` writes ``docs/images/blender/light-groups/``
(``results.json``, ``groups.png``, ``inputs.sha256``) and the generated table of
docs/blender.md (the table and picture: :mod:`~sharprgb.render.cycles.groups_report`).
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import tempfile
import time
from importlib import metadata, resources
from pathlib import Path

import numpy as np

from sharprgb.errors import SharpRGBError
from sharprgb.io_utils import atomic_write, write_generated_section
from sharprgb.render.cycles.backend import _read_exr  # the backend's reader of Cycles EXRs
from sharprgb.render.cycles.groups_report import (
    BEGIN,
    END,
    FOLDER,
    PAGE,
    PICTURE,
    groups_table,
    picture,
)

__all__ = ["GROUPS_SETTINGS", "FOLDER", "PICTURE", "BEGIN", "END", "inputs_digest",
           "pixel_stats", "rebalance", "groups_table", "write_groups_doc"]

#: What the committed study is run with: per Blender version its metal model and spaces.
GROUPS_SETTINGS: dict = {
    "scene": "ward2002", "lighting": "both", "dominant": "A", "resolution": 64, "spp": 64,
    "seeds": [0, 1], "check_spp": 256, "display_white": "D65", "observer": "1931", "cat": "sharp",
    "blender": {"5.0.1": {"metal_model": "PHYSICAL_CONDUCTOR",
                          "spaces": ["sharp", "acescg", "rec2020"]},
                "4.2.23": {"metal_model": "F82", "spaces": ["sharp"]}},
}
#: The code the numbers depend on, relative to the sharprgb package.
_SOURCES = ("render/cycles/groups_job.py", "render/cycles/groups_study.py",
            "render/cycles/groups_report.py",
            "blender/light_groups.py", "blender/operators.py", "blender/scene_edits.py",
            "blender/colors.py", "blender/palette_file.py", "render/cycles/scene_job.py",
            "render/cycles/blender_job.py", "render/shading.py")
_JOB_SCRIPT = Path(__file__).with_name("groups_job.py")
_PREFIX = "SHARPRGB "
_VALIDATE_MODELS = {"F82": "f82", "PHYSICAL_CONDUCTOR": "physical-conductor"}


def inputs_digest(settings: dict = GROUPS_SETTINGS) -> str:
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
    for version in sorted(settings["blender"]):
        digest.update(f"bpy=={version}".encode())
    digest.update(f"numpy=={metadata.version('numpy')}".encode())
    return digest.hexdigest()


# -- pure helpers ---------------------------------------------------------------------------
def pixel_stats(de94: np.ndarray, masks: dict[str, np.ndarray]) -> dict[str, dict]:
    """ΔE94 50th / 98th percentile over each pixel set of ``masks`` (name → boolean mask).

    Examples
    --------
    >>> de = np.array([0.0, 1.0, 2.0, 10.0])
    >>> pixel_stats(de, {"all": de >= 0, "low": de < 5})["low"]
    {'pixels': 3, 'p50': 1.0, 'p98': 1.96}
    """
    stats = {}
    for name, mask in masks.items():
        p50, p98 = np.percentile(de94[mask], [50, 98])
        stats[name] = {"pixels": int(mask.sum()), "p50": round(float(p50), 6),
                       "p98": round(float(p98), 6)}
    return stats


def rebalance(source_white: np.ndarray, target_white: np.ndarray, cat: str = "sharp"
              ) -> np.ndarray:
    """The 3×3 taking a display-XYZ image balanced from ``source_white`` to ``target_white``.

    ``CAT(target → D) · CAT(source → D)⁻¹`` is von Kries from ``target`` to ``source``, for any
    display white D.

    Examples
    --------
    >>> from sharprgb.colorimetry import white_XYZ
    >>> M = rebalance(white_XYZ("A"), white_XYZ("A"))
    >>> bool(np.allclose(M, np.eye(3)))
    True
    """
    from sharprgb.prefilter import get_cat
    from sharprgb.spaces import matrix_adaptation

    source = np.asarray(source_white, dtype=np.float64)
    target = np.asarray(target_white, dtype=np.float64)
    return matrix_adaptation(target / target[1], source / source[1], get_cat(cat))


# -- the reference and the comparisons --------------------------------------------------------
class _Silent:
    def start(self, name: str, total: int) -> None:
        pass

    def advance(self, amount: int = 1) -> None:
        pass


class _Comparison:
    """The exact spectral reference of the lighting and the Lab comparisons against it."""

    def __init__(self, scene, settings: dict) -> None:
        from sharprgb.colorimetry import display_white_XYZ, white_XYZ
        from sharprgb.render.backends import PyrenderBackend
        from sharprgb.render.validate import LAB_WHITE_PERCENTILE, combined_white

        observer = settings["observer"]
        self.backend = PyrenderBackend(settings["resolution"], None, observer)
        frame = self.backend.prepare(scene, _Silent())
        self.size = (frame.width, frame.height)
        lighting = next(lit for lit in scene.lightings if lit.name == settings["lighting"])
        names = [light.name for light in scene.lights]
        self.indices = tuple(names.index(n) for n in lighting.lights)
        self.spectral = self.backend.references([self.indices], _Silent())[0]
        self.display = display_white_XYZ(settings["display_white"], observer)
        self.Y_n = float(np.percentile(self.spectral[:, 1], LAB_WHITE_PERCENTILE))
        self.whites = {"A": white_XYZ(settings["dominant"], observer),
                       "combined": combined_white(scene, self.indices, observer)}
        conductor = np.array([scene.materials[s.material].kind == "conductor"
                              for s in scene.surfaces] + [False])
        gold = conductor[frame.surface]
        self.masks = {"all": np.ones_like(gold), "non_metal": ~gold, "gold": gold}
        self.cat = settings["cat"]
        self._references = {name: self.lab(self._balanced(name)) for name in self.whites}

    def _balanced(self, white: str) -> np.ndarray:
        from sharprgb.prefilter import get_cat
        from sharprgb.spaces import matrix_adaptation

        source = self.whites[white]
        adaptation = matrix_adaptation(source / source[1], self.display, get_cat(self.cat))
        return self.spectral @ adaptation.T

    def lab(self, XYZ: np.ndarray) -> np.ndarray:
        """CIELAB at the display white scaled to the reference's ``Y_n``."""
        from sharprgb.render.validate import _lab

        return _lab(XYZ, self.Y_n, self.display)

    def to_white(self, XYZ_A: np.ndarray, white: str) -> np.ndarray:
        """A display-XYZ image balanced from A, taken to ``white``'s balance."""
        return XYZ_A @ rebalance(self.whites["A"], self.whites[white], self.cat).T

    def against_reference(self, XYZ_A: np.ndarray, white: str = "A") -> dict:
        """ΔE94 statistics of an image (display XYZ balanced from A) against the reference."""
        from sharprgb.render.validate import delta_e_maps

        de94, _ = delta_e_maps(self._references[white], self.lab(self.to_white(XYZ_A, white)))
        return pixel_stats(de94, self.masks)

    def between(self, first: np.ndarray, second: np.ndarray) -> dict:
        """ΔE94 statistics between two display-XYZ images (the noise of two seeds)."""
        from sharprgb.render.validate import delta_e_maps

        de94, _ = delta_e_maps(self.lab(first), self.lab(second))
        return pixel_stats(de94, self.masks)

    def de94_map(self, XYZ_A: np.ndarray) -> np.ndarray:
        """Per-pixel ΔE94 against the A-balanced reference (for the picture)."""
        from sharprgb.render.validate import delta_e_maps

        return delta_e_maps(self._references["A"], self.lab(XYZ_A))[0]

    def reference_A(self) -> np.ndarray:
        """The reference, display XYZ balanced from A."""
        return self._balanced("A")


def _to_display(rgb: np.ndarray, space: str) -> np.ndarray:
    """A prefiltered render (white-balanced before rendering) as display XYZ."""
    from sharprgb.prefilter import display_matrix

    return rgb @ display_matrix(space, "prefiltered", "D65").T


# -- Blender ---------------------------------------------------------------------------------
def _write_palettes(scene, space: str, model: str, folder: Path, settings: dict) -> Path:
    """One palette JSON per lamp spectrum, prefiltered for it in ``space`` (as validate's)."""
    from sharprgb.colorimetry import white_XYZ
    from sharprgb.render.cycles.scene_job import palette_document
    from sharprgb.render.shading import rgb_tables

    folder.mkdir(parents=True, exist_ok=True)
    conductor = model == "PHYSICAL_CONDUCTOR"
    spectra = list(dict.fromkeys(light.illuminant for light in scene.lights))
    for illuminant in spectra:
        tables = rgb_tables(scene, space, "prefiltered", illuminant, settings["display_white"],
                            settings["cat"], settings["observer"])
        document = palette_document(scene, tables, settings["display_white"],
                                    settings["observer"], conductor=conductor)
        # Each swatch's light-group values for every other dominant (what `sharprgb palette
        # --secondary` writes), from validate's own group colors: balanced from the
        # dominant's white, divided by this spectrum's lamp color.
        for dominant in spectra:
            if dominant.name == illuminant.name:
                continue
            group = palette_document(scene, rgb_tables(
                scene, space, "groups", illuminant, settings["display_white"], settings["cat"],
                settings["observer"], scene_white=white_XYZ(dominant, settings["observer"])),
                settings["display_white"], settings["observer"], conductor=conductor)
            for entry, values in zip(document["materials"], group["materials"], strict=True):
                entry.setdefault("groups", {})[dominant.name] = {
                    key: values.get(key) for key in ("rgb", "f82_tint", "conductor")}
        (folder / f"palette_{illuminant.name}.json").write_text(json.dumps(document),
                                                               encoding="utf-8")
    return folder


def _blender(version: str, job: dict, folder: Path, addon: Path, config: Path) -> dict:
    """Run :mod:`groups_job` in the ``bpy`` venv of ``version``; its reply."""
    from sharprgb.render.cycles.backend import bpy_python

    _, python = bpy_python(version)
    (folder / "job.json").write_text(json.dumps(job), encoding="utf-8")
    environment = {k: v for k, v in os.environ.items() if k not in ("OCIO", "BLENDER_OCIO")}
    environment.update(OCIO=str(config), BLENDER_USER_RESOURCES=str(folder / "user"))
    with open(folder / "blender.log", "wb") as log:
        done = subprocess.run([str(python), str(_JOB_SCRIPT), str(addon), str(folder / "job.json")],
                              stdout=subprocess.PIPE, stderr=log, text=True, env=environment,
                              cwd=folder, timeout=600, check=False)
    replies = [json.loads(line[len(_PREFIX):]) for line in done.stdout.splitlines()
               if line.startswith(_PREFIX)]
    if not replies or "error" in replies[-1]:
        why = replies[-1]["error"] if replies else f"exit {done.returncode}, no reply"
        raise SharpRGBError(f"light-groups study: Blender {version}: {why} "
                            f"(log: {folder / 'blender.log'})")
    return replies[-1]


def _addon_run(scene, version: str, space: str, model: str, folder: Path, addon: Path,
               config: Path, settings: dict) -> tuple[dict, list[np.ndarray]]:
    """Palettes, the add-on's set-up and compositor renders in Blender; (reply, RGB images)."""
    from sharprgb.render.cycles.backend import CyclesSettings
    from sharprgb.render.cycles.scene_job import scene_description
    from sharprgb.spaces import get_space

    folder.mkdir(parents=True, exist_ok=True)
    cycles = CyclesSettings(resolution=settings["resolution"], spp=settings["spp"]).cycles()
    width, height = scene.camera.size(settings["resolution"])
    description = scene_description(scene, width, height, cycles, folder)
    palettes = _write_palettes(scene, space, model, folder / "palettes", settings)
    renders = [[seed, settings["spp"], str(folder / f"compositor_seed{seed}.exr")]
               for seed in settings["seeds"]]
    # Once more at check_spp: does the difference to the reference shrink with the samples?
    renders.append([settings["seeds"][0], settings["check_spp"],
                    str(folder / f"compositor_{settings['check_spp']}spp.exr")])
    # 4.x has no per-file working space (the job sets none): the config's scene_linear, Sharp.
    working = [get_space(space).ocio_name, *get_space(space).aliases]
    job = {"scene": str(description), "palettes": str(palettes), "working_space": working,
           "dominant": settings["dominant"], "metal_model": model, "renders": renders}
    start = time.perf_counter()
    reply = _blender(version, job, folder, addon, config)
    reply["job_s"] = time.perf_counter() - start
    images = [_read_exr(Path(output), (width, height)) for *_, output in renders]
    return reply, images


def _validate(version: str, space: str, model: str, folder: Path, settings: dict
              ) -> tuple[dict, dict[str, np.ndarray], float]:
    """``sharprgb validate --backend cycles`` of the same settings; (results.json, the two
    rows' renders as display XYZ, seconds)."""
    from sharprgb.cli import main
    from sharprgb.spaces import get_space

    start = time.perf_counter()
    status = main(["validate", "--backend", "cycles", "--scene", settings["scene"],
                   "--resolution", str(settings["resolution"]), "--spp", str(settings["spp"]),
                   "--blender-version", version, "--spaces", space, "--metal-model",
                   _VALIDATE_MODELS[model], "--quiet", "--out", str(folder)])
    seconds = time.perf_counter() - start
    if status not in (0, 1):
        raise SharpRGBError(f"light-groups study: validate --blender-version {version} failed "
                            f"(exit {status})")
    results = json.loads((folder / "results.json").read_text(encoding="utf-8"))
    Y_n = results["lab_white"]["Y_n"][settings["lighting"]]
    size = tuple(results["resolution"])
    to_XYZ = np.asarray(get_space(space).matrix_to_XYZ_D65)
    images = {}
    for row, key in (("dominant", f"both_prefiltered_{settings['dominant']}_{space}"),
                     ("groups", f"both_groups_{space}")):
        # The report's EXR holds display XYZ / Y_n in the space (half floats).
        images[row] = _read_exr(folder / "images" / f"{key}.exr", size) * Y_n @ to_XYZ.T
    return results, images, seconds


def _row(results: dict, method: str, dominant: str | None, space: str) -> dict:
    row = next(r for r in results["rows"] if r["lighting"] == "both" and r["method"] == method
               and r["dominant"] == dominant and r["space"] == space and r["adapt_in"] == "sharp")
    return {"p50": row["de94_p50"], "p98": row["de94_p98"]}


def _validate_noise(results: dict, white: str) -> dict:
    return next(n for n in results["noise_floor"]["cases"]
                if n["lighting"] == "both" and n["white"] == white)


def _measure(comparison: _Comparison, space: str, addon: list[np.ndarray], validate: dict,
             images: dict[str, np.ndarray], settings: dict) -> dict:
    """Every comparison of one Blender run and space (see :func:`groups_table`)."""
    first, second, more = (_to_display(image, space) for image in addon)
    # validate's groups EXR is balanced from the combined white: bring it to A's.
    numpy_sum_A = images["groups"] @ rebalance(comparison.whites["combined"],
                                               comparison.whites["A"], comparison.cat).T
    measured = {
        "addon": comparison.against_reference(first, "A"),
        "addon_combined_white": comparison.against_reference(first, "combined"),
        "addon_check_spp": comparison.against_reference(more, "A"),
        "noise": comparison.between(first, second),
        "validate_dominant": comparison.against_reference(images["dominant"], "A"),
        "validate_groups_A_white": comparison.against_reference(numpy_sum_A, "A"),
        "validate_groups": comparison.against_reference(numpy_sum_A, "combined"),
        "addon_vs_numpy": comparison.between(first, numpy_sum_A),
    }
    noise = _validate_noise(validate, settings["dominant"])
    # validate reports its noise floor over all pixels only.
    measured["validate_noise"] = {"all": {"p50": noise["de94_p50"], "p98": noise["de94_p98"]}}
    measured["validate_rows"] = {
        "dominant": _row(validate, "prefiltered", settings["dominant"], space),
        "groups": _row(validate, "groups", None, space)}
    # The report's EXRs are half floats: how far their all-pixel statistics are from the rows.
    measured["exr_roundoff"] = max(
        abs(measured[mine]["all"][p] - measured["validate_rows"][row][p])
        for mine, row in (("validate_dominant", "dominant"), ("validate_groups", "groups"))
        for p in ("p50", "p98"))
    return measured


def _one_run(scene, comparison: _Comparison, version: str, space: str, model: str,
             folder: Path, addon: Path, config: Path, settings: dict
             ) -> tuple[dict, np.ndarray]:
    """The add-on's compositor and validate's rows for one Blender and space; (entry, the
    compositor image as display XYZ)."""
    from sharprgb.spaces import get_space

    reply, addon_images = _addon_run(scene, version, space, model, folder / "addon", addon,
                                     config, settings)
    validate, images, validate_s = _validate(version, space, model, folder / "validate",
                                             settings)
    measured = _measure(comparison, space, addon_images, validate, images, settings)
    entry = {
        "blender": reply["blender"], "ocio": reply["ocio"], "space": space,
        "space_name": get_space(space).ocio_name, "working_space": reply["working_space"],
        "metal_model": model, **measured,
        "addon_scene": {key: reply[key] for key in ("view_layers", "lightgroups",
                                                     "lamp_colors", "surfaces", "metal_model")},
        "validate_settings": {key: validate.get(key) for key in (
            "blender", "spp", "transport", "filter", "filter_width", "metal_model")},
        "timings": {"addon_blender_job_s": reply["job_s"],
                    "addon_compositor_render_s": reply["seconds"],
                    "validate_s": validate_s,
                    "validate_cycles_render_s": validate["timings"].get("cycles_render_s")},
    }
    return entry, _to_display(addon_images[0], space)


def _write_results(path: Path, results: dict) -> dict:
    """Write ``results.json`` and return it as read back (the page is made from that)."""
    with atomic_write(path) as handle:
        json.dump(results, handle, indent=1)
        handle.write("\n")
    return json.loads(path.read_text(encoding="utf-8"))


def write_groups_doc(docs: str | Path = "docs", settings: dict = GROUPS_SETTINGS) -> list[Path]:
    """Run the study and write ``results.json``, the picture, the digest and the page table."""
    from sharprgb.commands.blender import default_config, package_extension
    from sharprgb.render.cycles.scene_job import check_renderable
    from sharprgb.render.scene import load_scene

    start = time.perf_counter()
    folder = Path(docs) / FOLDER
    folder.mkdir(parents=True, exist_ok=True)
    config = default_config()
    if config is None:
        raise SharpRGBError("no OCIO config to start Blender with: build it with "
                            "sharprgb ocio build (ocio/blender/config.ocio)")
    scene = load_scene(settings["scene"])
    check_renderable(scene)
    comparison = _Comparison(scene, settings)
    runs, shown = [], None
    with tempfile.TemporaryDirectory(prefix="sharprgb-groups-") as temp:
        addon = package_extension(Path(temp) / "sharprgb-blender.zip", config)
        for version, entry in settings["blender"].items():
            for space in entry["spaces"]:
                run, image = _one_run(scene, comparison, version, space, entry["metal_model"],
                                      Path(temp) / f"{version}-{space}", addon, config, settings)
                runs.append(run)
                shown = (image, run) if shown is None else shown
    results = {
        "scene": settings["scene"], "settings": settings,
        "white": ("the add-on balances every group to the dominant's (A) white; rows marked "
                  "'A white' compare with the reference balanced from A (Sharp von Kries), "
                  "rows marked 'combined white' with the reference balanced from the lamps' "
                  "lumen-weighted white, as validate's groups row; images are moved between "
                  "the two by one exact von Kries step"),
        "reference": {"backend": "pyrender", "exact": True, "Y_n": comparison.Y_n,
                      "display_white": settings["display_white"]},
        "pixels": {name: int(mask.sum()) for name, mask in comparison.masks.items()},
        "runs": runs,
        "timings": {"total_s": time.perf_counter() - start},
    }
    results = _write_results(folder / "results.json", results)
    picture(folder / PICTURE, comparison, *shown)
    with atomic_write(folder / "inputs.sha256") as handle:
        handle.write(inputs_digest(settings) + "\n")
    written = [folder / "results.json", folder / PICTURE, folder / "inputs.sha256"]
    if write_generated_section(Path(docs) / PAGE, BEGIN, END, groups_table(results)):
        written.append(Path(docs) / PAGE)
    return written
