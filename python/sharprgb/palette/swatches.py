"""Display-referred swatch files: Adobe ASE, GIMP/Inkscape GPL, Krita KPL and CSS custom properties.

These hosts expect encoded sRGB, so every value comes through the OCIO config's ``sRGB -
Display`` view (:class:`sharprgb.palette.display.DisplayEncoder`) from the palette's rendering
space.  A swatch outside [0, 1] after encoding cannot be stored there: it is clipped, and
flagged — ``(out of gamut)`` after its name, and the unclipped value in a comment where the
format has comments.

Layouts followed:

* ASE 1.0: ``ASEF``, version 1.0, block count, then blocks (``0xC001`` group start,
  ``0x0001`` color, ``0xC002`` group end), big-endian, names UTF-16BE with a NUL, colors as
  ``RGB `` + three float32 + color type (2 = normal).
* GPL: ``GIMP Palette``, ``Name:``, ``Columns:``, ``#`` comments, then ``R G B<TAB>name``.
* KPL (Krita 4+): a zip whose first entry is an uncompressed ``mimetype``
  (``krita/x-colorset``), with ``colorset.xml`` (``ColorSet`` / ``ColorSetEntry`` / ``RGB`` on
  Krita's built-in ``sRGB-elle-V2-srgbtrc.icc`` / ``Position``) and ``profiles.xml``.
* CSS: ``:root { --name: #rrggbb; }``.
"""

from __future__ import annotations

import re
import struct
import zipfile
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from sharprgb.io_utils import FIXED_ZIP_TIME, atomic_write
from sharprgb.palette.compute import Palette
from sharprgb.palette.display import DisplayEncoder, clip_flags
from sharprgb.palette.names import identifiers, unique

__all__ = [
    "OUT_OF_GAMUT",
    "SwatchSet",
    "swatch_set",
    "write_ase",
    "write_gpl",
    "write_kpl",
    "write_css",
    "css_names",
]

#: Appended to the name of a swatch that had to be clipped.
OUT_OF_GAMUT = " (out of gamut)"
#: Krita's built-in sRGB profile, so a KPL needs no embedded ICC file.
KRITA_SRGB_PROFILE = "sRGB-elle-V2-srgbtrc.icc"
KPL_MIMETYPE = "krita/x-colorset"
#: Swatches per row in GPL, KPL (and the ColorChecker's layout).
COLUMNS = 6


@dataclass(frozen=True)
class SwatchSet:
    """Display-encoded swatches ready for a display-referred format.

    Attributes
    ----------
    title
        Palette name shown by hosts.
    names
        Swatch names (without the out-of-gamut flag).
    encoded
        (n, 3) display-encoded values, unclipped.
    clipped
        (n,) True where ``encoded`` leaves [0, 1].
    comment
        One line of provenance.
    """

    title: str
    names: tuple[str, ...]
    encoded: np.ndarray
    clipped: np.ndarray
    comment: str

    @property
    def stored(self) -> np.ndarray:
        """The values a 0-1 format stores: ``encoded`` clipped to [0, 1]."""
        return np.clip(self.encoded, 0.0, 1.0)

    @property
    def bytes8(self) -> np.ndarray:
        """8-bit values (round half to even of ``stored`` × 255)."""
        return np.rint(self.stored * 255.0).astype(int)

    def label(self, i: int) -> str:
        """The name as written, flagged when clipped."""
        return self.names[i] + (OUT_OF_GAMUT if self.clipped[i] else "")


def swatch_set(palette: Palette, encoder: DisplayEncoder) -> SwatchSet:
    """Encode ``palette``'s prefiltered colors for display (lit by the dominant light alone).

    The exact colors are taken to XYZ at the display white, expressed in the rendering space
    and passed through ``encoder`` from the config's name for that space.
    """
    rendered = palette.space.from_XYZ(palette.rendered_XYZ("prefiltered"))
    encoded = encoder.encode(rendered, palette.space.ocio_name)
    title = f"{palette.illuminant.name} - {palette.space.ocio_name}"
    comment = (
        f"sharprgb palette prefiltered for {palette.illuminant.name} "
        f"(display white {palette.display_white}, CAT {palette.cat}) in "
        f"{palette.space.ocio_name}; encoded by {encoder.describe()}"
    )
    return SwatchSet(title, palette.names, encoded, clip_flags(encoded), comment)


def _ase_string(text: str) -> bytes:
    encoded = (text + "\0").encode("utf-16-be")
    return struct.pack(">H", len(encoded) // 2) + encoded


def ase_bytes(swatches: SwatchSet) -> bytes:
    """The ASE file's bytes: one group named after the palette holding every swatch."""
    blocks = []
    blocks.append(struct.pack(">H", 0xC001) + _block(_ase_string(swatches.title)))
    for i in range(len(swatches.names)):
        body = (
            _ase_string(swatches.label(i))
            + b"RGB "
            + struct.pack(">3f", *(float(v) for v in swatches.stored[i]))
            + struct.pack(">H", 2)
        )
        blocks.append(struct.pack(">H", 0x0001) + _block(body))
    blocks.append(struct.pack(">H", 0xC002) + _block(b""))
    return b"ASEF" + struct.pack(">HHI", 1, 0, len(blocks)) + b"".join(blocks)


def _block(body: bytes) -> bytes:
    return struct.pack(">I", len(body)) + body


def write_ase(swatches: SwatchSet, path: str | Path) -> Path:
    """Write an Adobe Swatch Exchange file atomically; return the path."""
    with atomic_write(path, "wb") as handle:
        handle.write(ase_bytes(swatches))
    return Path(path)


def _one_line(text: str) -> str:
    return re.sub(r"[\r\n\t]+", " ", text).strip()


def write_gpl(swatches: SwatchSet, path: str | Path) -> Path:
    """Write a GIMP palette (8-bit sRGB) atomically; return the path."""
    lines = [
        "GIMP Palette",
        f"Name: {_one_line(swatches.title)}",
        f"Columns: {COLUMNS}",
        "#",
        f"# {_one_line(swatches.comment)}",
    ]
    if np.any(swatches.clipped):
        lines.append(f"# swatches marked{OUT_OF_GAMUT} were clipped to the sRGB gamut")
    lines.append("#")
    for i in range(len(swatches.names)):
        r, g, b = swatches.bytes8[i]
        if swatches.clipped[i]:
            lines.append(
                "# "
                + _one_line(swatches.names[i])
                + " unclipped: "
                + " ".join(f"{v:.4f}" for v in swatches.encoded[i])
            )
        lines.append(f"{r:3d} {g:3d} {b:3d}\t{_one_line(swatches.label(i))}")
    with atomic_write(path) as handle:
        handle.write("\n".join(lines) + "\n")
    return Path(path)


def _colorset_xml(swatches: SwatchSet) -> str:
    count = len(swatches.names)
    rows = max(1, -(-count // COLUMNS))
    ids = identifiers(swatches.names)
    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<ColorSet version="2.0" name={quoteattr(swatches.title)} '
        f'comment={quoteattr(_one_line(swatches.comment))} columns="{COLUMNS}" '
        f'rows="{rows}" readonly="false">',
    ]
    for i in range(count):
        r, g, b = swatches.stored[i]
        out += [
            f"  <ColorSetEntry name={quoteattr(swatches.label(i))} id={quoteattr(ids[i])} "
            'spot="false" bitdepth="U16">',
            f'    <RGB space="{KRITA_SRGB_PROFILE}" r="{r:.9g}" g="{g:.9g}" b="{b:.9g}"/>',
            f'    <Position row="{i // COLUMNS}" column="{i % COLUMNS}"/>',
            "  </ColorSetEntry>",
        ]
    out.append("</ColorSet>")
    return "\n".join(out) + "\n"


def _zip_entry(name: str) -> zipfile.ZipInfo:
    """A zip entry stamped :data:`~sharprgb.io_utils.FIXED_ZIP_TIME`, not the write time."""
    entry = zipfile.ZipInfo(name, date_time=FIXED_ZIP_TIME)
    entry.external_attr = 0o644 << 16
    return entry


def write_kpl(swatches: SwatchSet, path: str | Path) -> Path:
    """Write a Krita palette (zip: mimetype, colorset.xml, profiles.xml) atomically."""
    with atomic_write(path, "wb") as handle:
        with zipfile.ZipFile(handle, "w") as archive:
            archive.writestr(_zip_entry("mimetype"), KPL_MIMETYPE,
                             compress_type=zipfile.ZIP_STORED)
            archive.writestr(_zip_entry("colorset.xml"), _colorset_xml(swatches),
                             compress_type=zipfile.ZIP_DEFLATED)
            # Krita's built-in sRGB profile needs no ICC file; the manifest lists none.
            archive.writestr(
                _zip_entry("profiles.xml"),
                '<?xml version="1.0" encoding="UTF-8"?>\n<Profiles/>\n',
                compress_type=zipfile.ZIP_DEFLATED,
            )
    return Path(path)


def css_names(names: tuple[str, ...] | list[str]) -> list[str]:
    """Unique CSS custom-property names (``--dark-skin``) for ``names``.

    Examples
    --------
    >>> css_names(["dark skin", "white 9.5 (.05 D)", "Dark Skin"])
    ['--dark-skin', '--white-9-5-05-d', '--dark-skin-2']
    """
    bases = []
    for name in names:
        base = re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-") or "swatch"
        bases.append("c-" + base if base[0].isdigit() else base)
    return ["--" + name for name in unique(bases, "-")]


def write_css(swatches: SwatchSet, path: str | Path) -> Path:
    """Write CSS custom properties (``:root { --name: #rrggbb; }``) atomically."""
    comment = _one_line(swatches.comment).replace("*/", "* /")
    lines = [f"/* {comment} */", ":root {"]
    for i, property_name in enumerate(css_names(swatches.names)):
        r, g, b = swatches.bytes8[i]
        name = _one_line(swatches.names[i]).replace("*/", "* /")
        note = f"{name}"
        if swatches.clipped[i]:
            unclipped = " ".join(f"{v:.4f}" for v in swatches.encoded[i])
            note += f"{OUT_OF_GAMUT}: clipped from color(srgb {unclipped})"
        lines.append(f"  {property_name}: #{r:02x}{g:02x}{b:02x}; /* {note} */")
    lines.append("}")
    with atomic_write(path) as handle:
        handle.write("\n".join(lines) + "\n")
    return Path(path)
