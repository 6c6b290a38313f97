"""Which OCIO config Blender runs, and the exact way to start Blender with sharprgb's.

Blender reads ``$BLENDER_OCIO`` or ``$OCIO`` once, at start-up, and falls back to its own
config when the file is missing or lacks a role it needs.  This module reads the few
top-level facts the add-on needs (``name``, ``description``, ``roles``, ``active_views``,
``displays``) from the config text itself (``.ocio`` or ``.ocioz``), since Blender 4.2 ships no
OCIO Python bindings; Blender's own color-space list then tells whether it loaded that config.
Plain Python (no ``bpy``).
"""

from __future__ import annotations

import os
import sys
import zipfile

__all__ = ["CONFIG_NAME", "ENV_VARS", "ConfigInfo", "read_config", "config_in_use",
           "shipped_config", "start_commands", "start_command", "check_config"]

#: The ``name:`` of every config ``sharprgb ocio build`` writes (host builds add ``-<host>``).
CONFIG_NAME = "sharprgb"
#: The variables Blender reads the config from, in the order it looks.
ENV_VARS = ("BLENDER_OCIO", "OCIO")


def _value(text: str) -> str:
    text = text.strip()
    if len(text) >= 2 and text[0] == text[-1] and text[0] in "\"'":
        return text[1:-1]
    return text


def _list(text: str) -> list[str]:
    text = text.strip()
    if not (text.startswith("[") and text.endswith("]")):
        return []
    return [_value(part) for part in text[1:-1].split(",") if part.strip()]


class ConfigInfo:
    """The parts of an OCIO config the add-on reads.

    Attributes
    ----------
    path
        Where it was read from.
    name, description
        Its ``name:`` and the first line of its ``description:``.
    roles
        ``{role: color space name}``.
    active_views
        The ``active_views`` list (may be empty).
    display_views
        ``{display: [view names in order]}``.
    default_view_transform
        The ``default_view_transform`` (may be empty).
    """

    def __init__(self, path: str, text: str):
        self.path = path
        self.name = ""
        self.description = ""
        self.roles: dict[str, str] = {}
        self.active_views: list[str] = []
        self.display_views: dict[str, list[str]] = {}
        self.default_view_transform = ""
        self._matrices: dict[str, list[list[float]]] = {}
        section = None
        display = None
        space_names: list[str] = []
        for line in text.splitlines():
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            if not line[0].isspace():
                key, _, rest = line.partition(":")
                section = key.strip()
                display = None
                if section == "name":
                    self.name = _value(rest)
                elif section == "description" and rest.strip() not in ("|", ">", ""):
                    self.description = _value(rest)
                elif section == "active_views":
                    self.active_views = _list(rest)
                elif section == "default_view_transform":
                    self.default_view_transform = _value(rest)
                continue
            stripped = line.strip()
            if section == "description" and not self.description:
                self.description = stripped
            elif section == "roles" and ":" in stripped:
                role, _, space = stripped.partition(":")
                self.roles[role.strip()] = _value(space)
            elif section == "colorspaces":
                if stripped.startswith("- !<ColorSpace>"):
                    space_names = []
                elif stripped.startswith("name:"):
                    space_names = [_value(stripped[len("name:"):])]
                elif stripped.startswith("aliases:"):
                    space_names += _list(stripped[len("aliases:"):])
                elif stripped.startswith(("from_scene_reference:", "to_scene_reference:")):
                    matrix = _matrix_transform(stripped.partition(":")[2])
                    if matrix is not None and stripped.startswith("to_"):
                        matrix = _inverse(matrix)
                    for name in space_names if matrix is not None else ():
                        self._matrices[name] = matrix
            elif section == "displays":
                indent = len(line) - len(line.lstrip())
                if indent == 2 and stripped.endswith(":"):
                    display = _value(stripped[:-1])
                    self.display_views[display] = []
                elif display is not None and stripped.startswith("- !<View>"):
                    body = stripped[stripped.find("{") + 1:stripped.rfind("}")]
                    for item in body.split(","):
                        key, _, value = item.partition(":")
                        if key.strip() == "name":
                            self.display_views[display].append(_value(value))
                            break
                elif display is not None and stripped.startswith("- !<Views>"):
                    self.display_views[display].extend(_list(stripped[len("- !<Views>"):]))

    def matrix_from_reference(self, space: str) -> list[list[float]] | None:
        """3×3 matrix from the config's reference space to ``space``, when the config gives
        ``space`` as one plain matrix (else ``None``)."""
        return self._matrices.get(space)

    @property
    def scene_linear(self) -> str:
        """The color space of the ``scene_linear`` role ('' if none)."""
        return self.roles.get("scene_linear", "")

    def default_view(self, display: str) -> str:
        """The view OCIO makes the default of ``display``: the first active one it has."""
        views = self.display_views.get(display, [])
        for view in self.active_views:
            if view in views:
                return view
        if self.default_view_transform in views:
            return self.default_view_transform
        return views[0] if views else ""


def _matrix_transform(text: str) -> list[list[float]] | None:
    """The 3×3 part of a one-line ``!<MatrixTransform> {matrix: [...]}`` without offset."""
    text = text.strip()
    if not text.startswith("!<MatrixTransform>") or "offset" in text or "direction" in text:
        return None
    start, end = text.find("["), text.find("]")
    try:
        values = [float(v) for v in text[start + 1:end].split(",")]
    except ValueError:
        return None
    if len(values) != 16 or values[12:] != [0.0, 0.0, 0.0, 1.0]:
        return None
    return [values[0:3], values[4:7], values[8:11]]


def _inverse(m: list[list[float]]) -> list[list[float]] | None:
    (a, b, c), (d, e, f), (g, h, i) = m
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    if det == 0:
        return None
    return [[(e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det],
            [(f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det],
            [(d * h - e * g) / det, (b * g - a * h) / det, (a * e - b * d) / det]]


def read_config(path: str) -> ConfigInfo:
    """Read the config at ``path`` (``.ocio``, or ``.ocioz`` holding ``config.ocio``).

    Raises
    ------
    OSError, ValueError
        When the file cannot be read.
    """
    if zipfile.is_zipfile(path):
        with zipfile.ZipFile(path) as archive:
            text = archive.read("config.ocio").decode("utf-8")
    else:
        with open(path, encoding="utf-8") as handle:
            text = handle.read()
    return ConfigInfo(path, text)


def config_in_use(environ=None) -> list[tuple[str, str]]:
    """The config variables set, as ``(variable, path)`` in the order Blender looks.

    Measured: Blender 5.0 reads ``$BLENDER_OCIO`` first (even a bad one), 4.2 only ``$OCIO``;
    :func:`check_config` therefore accepts the first of them whose config Blender loaded.
    """
    environ = os.environ if environ is None else environ
    return [(variable, environ[variable]) for variable in ENV_VARS if environ.get(variable)]


def shipped_config() -> str:
    """The sharprgb config shipped inside this extension ('' when built without one)."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "config", "config.ocio")
    return path if os.path.isfile(path) else ""


def start_commands(config: str = "") -> dict[str, str]:
    """How to start Blender with ``config`` (default: the shipped one), per system."""
    config = config or shipped_config() or "/path/to/sharprgb/ocio/config.ocio"
    return {
        "Linux/macOS": f'OCIO="{config}" blender',
        "Windows (cmd)": f'set "OCIO={config}" && blender.exe',
        "Windows (PowerShell)": f'$env:OCIO="{config}"; blender.exe',
    }


def start_command(config: str = "", platform: str | None = None) -> str:
    """The one command of :func:`start_commands` for this system."""
    platform = sys.platform if platform is None else platform
    commands = start_commands(config)
    if platform.startswith("win"):
        return commands["Windows (cmd)"] + " (PowerShell: " + commands["Windows (PowerShell)"] + ")"
    return commands["Linux/macOS"]


def check_config(blender_spaces, environ=None) -> tuple[ConfigInfo | None, str]:
    """Whether Blender runs a sharprgb config: ``(info, '')`` if so, else ``(None, why)``.

    ``blender_spaces`` are the color space names Blender offers (its loaded config's); ``why``
    ends with the command that starts Blender with the config.
    """
    fix = f"quit Blender and start it with the sharprgb config: {start_command()}"
    found = config_in_use(environ)
    if not found:
        return None, f"Blender runs its own color management (no $OCIO set); {fix}"
    problems = []
    for variable, path in found:
        try:
            info = read_config(path)
        except (OSError, ValueError, KeyError, zipfile.BadZipFile) as error:
            problems.append(f"cannot read the config ${variable} names ({path}: {error})")
            continue
        if info.name != CONFIG_NAME and not info.name.startswith(f"{CONFIG_NAME}-"):
            problems.append(f"${variable} names {path}, whose name is \"{info.name}\", not "
                            f"\"{CONFIG_NAME}\"")
        elif not info.scene_linear or info.scene_linear not in set(blender_spaces):
            problems.append(f"Blender did not load {path} from ${variable} (no color space "
                            f"\"{info.scene_linear}\"; it fell back to its own config, see "
                            "its console)")
        else:
            return info, ""
    return None, f"{problems[0]}; {fix}"
