"""The files a build of the config is written to: one ``.ocio`` per profile and an ``.ocioz``.

:func:`write_configs` builds a host's config at each of its profiles
(:attr:`sharprgb.ocio.hosts.Host.profiles`), writes the first as ``config.ocio`` and the
others as ``config-v<profile>.ocio`` beside it, and archives the first as ``config.ocioz``.
Every file goes through a temporary file in the same folder, and a re-run leaves every one
byte-identical.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from sharprgb.errors import SharpRGBError
from sharprgb.io_utils import ensure_writable_dir
from sharprgb.ocio import config as generator
from sharprgb.ocio.adaptation import Adaptation
from sharprgb.ocio.config_blender import LUT_FOLDER, lut_texts
from sharprgb.ocio.files import write_archive, write_text
from sharprgb.ocio.hosts import GENERIC, PROFILES, Host, profile_label
from sharprgb.spaces import ColorSpace

__all__ = ["output_paths", "write_configs", "default_output"]


def default_output(host: Host, folder: str | Path = "ocio") -> Path:
    """Where ``sharprgb ocio build --host`` writes by default: ``ocio/[<host>/]config.ocio``.

    Examples
    --------
    >>> from sharprgb.ocio.hosts import BLENDER
    >>> default_output(BLENDER).as_posix()
    'ocio/blender/config.ocio'
    """
    return Path(folder, host.folder, "config.ocio") if host.folder else Path(folder,
                                                                             "config.ocio")


def output_paths(output: str | Path, host: Host = GENERIC,
                 profiles: Sequence[tuple[int, int]] | None = None) -> dict[str, Path]:
    """Paths :func:`write_configs` writes for ``output`` (``config.ocio``), by profile label.

    Keys: ``"config"`` (the first profile), ``"v<profile>"`` for each other one, ``"archive"``.

    Examples
    --------
    >>> sorted(p.name for p in output_paths("ocio/config.ocio").values())
    ['config-v2.0.ocio', 'config-v2.4.ocio', 'config-v2.5.ocio', 'config.ocio', 'config.ocioz']
    """
    output = Path(output)
    if output.suffix != ".ocio":
        raise SharpRGBError(f"output {output} must end in .ocio")
    profiles = list(profiles or host.profiles)
    unknown = [p for p in profiles if p not in PROFILES]
    if unknown:
        raise SharpRGBError(
            f"--profile {profile_label(unknown[0])} is not one the generator writes; choose "
            f"from {', '.join(profile_label(p) for p in PROFILES)}")
    paths = {"config": output}
    for profile in profiles[1:]:
        label = profile_label(profile)
        paths[f"v{label}"] = output.with_name(f"{output.stem}-v{label}.ocio")
    paths["archive"] = output.with_suffix(".ocioz")
    return paths


def write_configs(
    output: str | Path = "ocio/config.ocio", extra_adaptations: Sequence[Adaptation] = (),
    host: Host = GENERIC, profiles: Sequence[tuple[int, int]] | None = None,
    bases: Sequence[ColorSpace] = (), basis_scene_linear: bool = False,
) -> dict[str, Path]:
    """Build the config of ``host`` at each profile and write them and the ``.ocioz``.

    The archive holds ``config.ocio`` and, for a build with LUT views (Blender's), its
    ``luts/`` files, each stamped with a fixed time and mode 0644
    (:func:`~sharprgb.ocio.files.write_archive`); the generic build refers to no files.
    Everything is built (and validated) before the first file is written.

    Returns
    -------
    dict
        :func:`output_paths`: ``{"config": path, "v2.0": path, ..., "archive": path}``.
    """
    profiles = list(profiles or host.profiles)
    paths = output_paths(output, host, profiles)
    texts = [generator.serialize(generator.build_config(extra_adaptations, profile, host,
                                                        bases, basis_scene_linear))
             for profile in profiles]
    luts = lut_texts() if host.lut_views else {}
    if not luts and any("FileTransform" in text for text in texts):
        raise SharpRGBError("the config refers to LUT files, which the .ocioz would lack")
    paths["config"].parent.mkdir(parents=True, exist_ok=True)
    for name, text in luts.items():
        write_text(ensure_writable_dir(paths["config"].parent / LUT_FOLDER) / name, text)
    for key, text in zip([k for k in paths if k != "archive"], texts, strict=True):
        write_text(paths[key], text)
    write_archive(paths["archive"], texts[0],
                  {f"{LUT_FOLDER}/{name}": text for name, text in luts.items()})
    return paths
