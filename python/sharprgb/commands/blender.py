"""``sharprgb blender package``: build the Blender extension zip (the add-on and the config)."""

from __future__ import annotations

import argparse
import stat
import zipfile
from pathlib import Path

__all__ = ["register", "ADDON_DIR", "addon_files", "default_config", "package_extension"]

#: The add-on's sources (``python/sharprgb/blender``); they run inside Blender only.
ADDON_DIR = Path(__file__).resolve().parents[1] / "blender"

#: Files of :data:`ADDON_DIR` that belong to the project, not to the extension.
_NOT_SHIPPED = {"conftest.py"}

DESCRIPTION = """\
Write the sharprgb Blender extension (Blender 4.2 or later): the add-on from
python/sharprgb/blender and, as config/config.ocio inside it, the sharprgb OCIO config
Blender should be started with.  Install it with Edit > Preferences > Get Extensions >
Install from Disk; docs/blender.md says how to start Blender with the config.  The zip is
written atomically and is byte-identical for the same sources.
"""


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``blender`` sub-command."""
    parser = subparsers.add_parser(
        "blender", help="build the Blender extension", description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    actions = parser.add_subparsers(dest="blender_action", metavar="ACTION", required=True)
    package = actions.add_parser("package", help="write the extension zip",
                                 description=DESCRIPTION,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    package.add_argument("--output", "-o", default="sharprgb-blender.zip",
                         help="zip to write (default: sharprgb-blender.zip)")
    package.add_argument("--config", metavar="FILE",
                         help="OCIO config (.ocio) to ship (default: ocio/blender/config.ocio "
                              "if built, else ocio/config.ocio)")
    package.add_argument("--no-config", action="store_true",
                         help="ship no config (users then point $OCIO at their own copy)")
    package.set_defaults(func=run_package)


def addon_files() -> list[Path]:
    """The add-on's files, sorted: the manifest and its Python modules."""
    files = [ADDON_DIR / "blender_manifest.toml"]
    files += sorted(p for p in ADDON_DIR.glob("*.py") if p.name not in _NOT_SHIPPED)
    return files


def default_config() -> Path | None:
    """The config to ship: the Blender-names build if there is one, else the generic one."""
    from sharprgb.ocio.locate import repository_config

    generic = repository_config()
    for candidate in (generic.parent / "blender" / "config.ocio", generic):
        if candidate.is_file():
            return candidate
    return None


def _entry(name: str) -> zipfile.ZipInfo:
    from sharprgb.io_utils import FIXED_ZIP_TIME

    entry = zipfile.ZipInfo(name, date_time=FIXED_ZIP_TIME)
    entry.create_system = 3  # Unix, so the mode below is read
    entry.external_attr = (stat.S_IFREG | 0o644) << 16
    entry.compress_type = zipfile.ZIP_DEFLATED
    return entry


def package_extension(output: str | Path, config: str | Path | None = None) -> Path:
    """Write the extension zip to ``output`` atomically; return its path.

    ``config`` (an ``.ocio`` file) goes in as ``config/config.ocio``, with the LUT files of
    its ``search_path`` (the Blender build's ``luts/``) beside it; ``None`` ships none.
    Entries are sorted and stamped with a fixed time, so the same sources give the same bytes.

    Examples
    --------
    >>> import tempfile, zipfile, pathlib
    >>> zip_path = package_extension(pathlib.Path(tempfile.mkdtemp()) / "x.zip")
    >>> sorted(zipfile.ZipFile(zip_path).namelist())[:2]
    ['__init__.py', 'blender_manifest.toml']
    """
    from sharprgb.errors import InputError, SharpRGBError
    from sharprgb.io_utils import atomic_path

    members: list[tuple[str, bytes]] = []
    for path in addon_files():
        if not path.is_file():
            raise SharpRGBError(f"the add-on sources are incomplete: {path} is missing")
        members.append((path.name, path.read_bytes()))
    if config is not None:
        config = Path(config)
        if not config.is_file():
            raise InputError(config, "OCIO config not found")
        data = config.read_bytes()
        if zipfile.is_zipfile(config) or b"ocio_profile_version" not in data[:4096]:
            raise InputError(config, "not an OCIO config text (.ocio); give the .ocio file")
        members.append(("config/config.ocio", data))
        members += [(f"config/{lut.relative_to(config.parent).as_posix()}", lut.read_bytes())
                    for lut in _search_path_files(config)]
    with atomic_path(output, suffix=".zip") as temp:
        with zipfile.ZipFile(temp, "w") as archive:
            for name, data in sorted(members):
                archive.writestr(_entry(name), data)
    return Path(output)


def _search_path_files(config: Path) -> list[Path]:
    """The LUT files the config finds on its ``search_path`` (the Blender build's ``luts/``)."""
    import PyOpenColorIO as ocio

    files: list[Path] = []
    for folder in ocio.Config.CreateFromFile(str(config)).getSearchPaths():
        where = (config.parent / folder).resolve()
        if not where.is_relative_to(config.parent.resolve()):
            continue  # only folders beside the config travel with it
        files += sorted(path for path in where.iterdir() if path.is_file())
    return files


def run_package(args: argparse.Namespace) -> int:
    """Write the zip; say what went in."""
    from sharprgb.errors import SharpRGBError

    if args.no_config and args.config:
        raise SharpRGBError("--config and --no-config exclude each other; give one")
    config = None if args.no_config else (args.config or default_config())
    if config is None and not args.no_config:
        raise SharpRGBError("no OCIO config to ship: run sharprgb ocio build, give --config "
                            "FILE, or --no-config")
    path = package_extension(args.output, config)
    shipped = f" with config {config}" if config else " without a config"
    print(f"wrote {path}{shipped}")
    return 0
