"""Which OCIO config sharprgb's own images and swatches go through, found in one place.

In order: ``explicit`` (a command's ``--ocio`` / ``--config``); the ``SHARPRGB_OCIO``
environment variable (a path, or an ``ocio://`` built-in name); the repository's
``ocio/config.ocio`` (what ``sharprgb ocio build`` writes); else the same config built in
memory by :func:`sharprgb.ocio.config.build_config`.  ``$OCIO`` is deliberately not read: it
names the config of a user's hosts, which need not have sharprgb's spaces.
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path

import PyOpenColorIO as ocio

from sharprgb.errors import InputError, SharpRGBError

__all__ = ["ENV_VAR", "GENERATED", "repository_config", "config_location", "load_config"]

#: Environment variable naming the config to use instead of the project's.
ENV_VAR = "SHARPRGB_OCIO"
#: How :func:`config_location` names the in-memory config.
GENERATED = "sharprgb.ocio.config.build_config()"


def repository_config() -> Path:
    """``ocio/config.ocio`` of the source tree this package runs from."""
    return Path(__file__).resolve().parents[3] / "ocio" / "config.ocio"


def config_location(explicit: str | os.PathLike | None = None) -> str:
    """Say which config :func:`load_config` uses: a path, an ``ocio://`` name or
    :data:`GENERATED`."""
    if explicit:
        return str(explicit)
    if os.environ.get(ENV_VAR):
        return os.environ[ENV_VAR]
    path = repository_config()
    return str(path) if path.is_file() else GENERATED


@lru_cache(maxsize=8)
def _load(where: str) -> ocio.Config:
    if where == GENERATED:
        from sharprgb.ocio.config import build_config

        return build_config()
    try:
        if where.startswith("ocio://"):
            return ocio.Config.CreateFromBuiltinConfig(where)
        if not Path(where).is_file():
            raise InputError(where, "OCIO config not found")
        return ocio.Config.CreateFromFile(where)
    except ocio.Exception as error:
        raise SharpRGBError(f"cannot load the OCIO config {where}: {error}") from None


def load_config(explicit: str | os.PathLike | None = None) -> ocio.Config:
    """The OCIO config sharprgb uses (see the module docstring for the order)."""
    return _load(config_location(explicit))
