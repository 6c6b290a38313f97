"""A fit file (``sharprgb basis fit --output FIT.json``) as a color space: ``fit:FIT.json``.

Only numpy, json and :mod:`sharprgb.spaces` are needed, so :func:`sharprgb.spaces.get_space`
can resolve ``fit:PATH`` for palette, texture and validate without loading the fitting code.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from sharprgb.errors import InputError
from sharprgb.spaces import WHITE_D65_XY, ColorSpace

__all__ = ["FIT_PREFIX", "FIT_FORMAT", "fitted_space", "read_fit_matrix"]

#: What a space name starts with to name a fit file.
FIT_PREFIX = "fit:"
#: The ``format`` field a fit file carries.
FIT_FORMAT = "sharprgb-basis-fit"


def read_fit_matrix(path: str | Path) -> tuple[np.ndarray, dict]:
    """The XYZ-D65 → RGB matrix of a fit file and the whole document; errors name the field."""
    path = Path(path)
    try:
        document = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError(path, "fit file not found (write one with `sharprgb basis fit`)") from None
    except (OSError, UnicodeDecodeError) as error:
        raise InputError(path, f"cannot read the fit file: {error}") from None
    except json.JSONDecodeError as error:
        raise InputError(path, f"not JSON: {error.msg}", line=error.lineno) from None
    if not isinstance(document, dict) or document.get("format") != FIT_FORMAT:
        raise InputError(path, f'not a basis fit: expected "format": "{FIT_FORMAT}"',
                         field="format")
    try:
        matrix = np.array(document["matrix_from_XYZ_D65"], dtype=np.float64)
    except (KeyError, TypeError, ValueError):
        raise InputError(path, "needs a 3×3 list of numbers", field="matrix_from_XYZ_D65") \
            from None
    if matrix.shape != (3, 3) or not np.all(np.isfinite(matrix)):
        raise InputError(path, "needs a finite 3×3 matrix", field="matrix_from_XYZ_D65")
    if np.linalg.cond(matrix) > 1e6:
        raise InputError(path, "the matrix is singular", field="matrix_from_XYZ_D65")
    return matrix, document


def fitted_space(path: str | Path, key: str | None = None) -> ColorSpace:
    """The fitted basis in ``path`` as a white-balanced rendering space (D65 → (1, 1, 1)).

    Examples
    --------
    >>> import tempfile, os
    >>> folder = tempfile.mkdtemp()
    >>> file = os.path.join(folder, "fit.json")
    >>> _ = open(file, "w").write(json.dumps({"format": FIT_FORMAT, "name": "demo",
    ...     "matrix_from_XYZ_D65": np.eye(3).tolist()}))
    >>> fitted_space(file).ocio_name
    'Linear demo (fitted basis)'
    """
    matrix, document = read_fit_matrix(path)
    name = str(document.get("name") or Path(path).stem)
    columns = np.linalg.inv(matrix).T
    primaries = columns[:, :2] / columns.sum(axis=1, keepdims=True)
    return ColorSpace(
        key=key or f"{FIT_PREFIX}{path}",
        ocio_name=f"Linear {name} (fitted basis)",
        description=f"Rendering basis fitted by `sharprgb basis fit` ({Path(path).name}).",
        primaries=primaries,
        white_xy=WHITE_D65_XY,
        matrix_from_XYZ_D65=matrix,
        aliases=(f"{FIT_PREFIX}{name}",),
        extra={"fit_file": str(path)},
    )
