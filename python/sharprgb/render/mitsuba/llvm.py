"""Finding the libLLVM that Dr.Jit's LLVM backend needs, and importing Mitsuba with it.

Mitsuba's ``llvm_ad_*`` variants JIT-compile their kernels through a shared libLLVM loaded at
run time.  Debian's default LLVM (14) and LLVM 15 abort in the JIT (``Cannot select ...
fminimum``: Dr.Jit emits ``llvm.minimum``); Debian's ``libllvm19`` works.  The library is
located here and handed to Dr.Jit through ``DRJIT_LIBLLVM_PATH`` before Mitsuba is imported,
so nobody has to set the variable.
"""

from __future__ import annotations

import glob
import os
import re
from pathlib import Path

from sharprgb.errors import SharpRGBError

__all__ = [
    "DEBIAN_PACKAGE",
    "MINIMUM_LLVM",
    "BackendUnavailableError",
    "find_libllvm",
    "import_mitsuba",
]

#: The Debian package that provides a libLLVM Dr.Jit can use.
DEBIAN_PACKAGE = "libllvm19"

#: Oldest LLVM major version seen to work with Dr.Jit 1.5 (14 and 15 fail).
MINIMUM_LLVM = 19

_SEARCH_FOLDERS = ("/usr/lib/x86_64-linux-gnu", "/usr/lib/aarch64-linux-gnu", "/usr/lib64",
                   "/usr/lib", "/usr/local/lib")


class BackendUnavailableError(SharpRGBError):
    """A rendering backend cannot run on this machine (a library is missing or unusable)."""


def _major(path: str) -> int | None:
    found = re.search(r"libLLVM[-.]?(?:so\.)?(\d+)", Path(path).name)
    return int(found.group(1)) if found else None


def find_libllvm(folders: tuple[str, ...] = _SEARCH_FOLDERS) -> Path:
    """The newest usable shared libLLVM (major version >= :data:`MINIMUM_LLVM`).

    ``DRJIT_LIBLLVM_PATH``, when set, is taken as given (and checked to exist).

    Raises
    ------
    BackendUnavailableError
        When none is installed, naming the Debian package to install.
    """
    given = os.environ.get("DRJIT_LIBLLVM_PATH")
    if given:
        if not Path(given).is_file():
            raise BackendUnavailableError(
                f"DRJIT_LIBLLVM_PATH={given} does not exist; unset it or install "
                f"{DEBIAN_PACKAGE} (apt-get install {DEBIAN_PACKAGE})"
            )
        return Path(given)
    candidates: list[tuple[int, str]] = []
    for folder in folders:
        for path in glob.glob(os.path.join(folder, "libLLVM*.so*")):
            major = _major(path)
            if major is not None and major >= MINIMUM_LLVM and os.path.isfile(path):
                candidates.append((major, path))
    if not candidates:
        older = sorted({m for f in folders for p in glob.glob(os.path.join(f, "libLLVM*.so*"))
                        if (m := _major(p)) is not None})
        seen = f" (found only LLVM {', '.join(map(str, older))}, too old)" if older else ""
        raise BackendUnavailableError(
            f"the Mitsuba backend needs libLLVM {MINIMUM_LLVM} or newer{seen}: "
            f"apt-get install {DEBIAN_PACKAGE}"
        )
    return Path(max(candidates)[1])


def import_mitsuba():
    """Import :mod:`mitsuba` with a usable libLLVM; raise :class:`BackendUnavailableError`."""
    library = find_libllvm()
    os.environ["DRJIT_LIBLLVM_PATH"] = str(library)
    try:
        import mitsuba
    except ImportError as error:
        raise BackendUnavailableError(
            f"the Mitsuba backend needs the mitsuba package ({error}); run make setup"
        ) from None
    if "llvm_ad_rgb" not in mitsuba.variants():
        raise BackendUnavailableError("this mitsuba build has no llvm_ad_rgb variant")
    return mitsuba
