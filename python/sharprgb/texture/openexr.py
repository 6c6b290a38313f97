"""Spectral OpenEXR textures in the layout of Fichet, Pacanowski & Wilkie (JCGT 2021), via OIIO.

Channel names carry the wavelength: ``T.550,00nm`` (reflective: reflectance, fractions of 1),
``S0.550,00nm`` (emissive radiance; ``S1``-``S3`` are the Stokes polarisation components, not
used here).  The value uses a decimal comma, an SI prefix and the unit ``m`` or ``Hz``
(``T.0,55um``, ``S0.545,1THz``).  Emissive units come from the ``emissiveUnits`` attribute.

References
----------
A. Fichet, R. Pacanowski, A. Wilkie, "An OpenEXR Layout for Spectral Images", Journal of
Computer Graphics Techniques 10(3), 2021.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sharprgb.errors import InputError, SharpRGBError
from sharprgb.texture.cube import TextureSource, check_wavelengths

__all__ = ["SpectralEXR", "parse_channel", "read_spectral_exr", "LAYERS"]

#: The two layers a texture can be read from, by the name ``--layer`` takes.
LAYERS = {"reflective": "T", "emissive": "S0"}

_CHANNEL = re.compile(
    r"^(?P<root>.*?)(?P<layer>S[0-3]|T)\.(?P<value>\d*,?\d*(?:[Ee][+-]?\d+)?)"
    r"(?P<prefix>Y|Z|E|P|T|G|M|k|h|da|d|c|m|u|n|p)?(?P<unit>m|Hz)$"
)
_PREFIX = {
    "Y": 1e24, "Z": 1e21, "E": 1e18, "P": 1e15, "T": 1e12, "G": 1e9, "M": 1e6, "k": 1e3,
    "h": 1e2, "da": 1e1, "": 1.0, "d": 1e-1, "c": 1e-2, "m": 1e-3, "u": 1e-6, "n": 1e-9,
    "p": 1e-12,
}  # fmt: skip
_SPEED_OF_LIGHT = 299_792_458.0


def parse_channel(name: str) -> tuple[str, float] | None:
    """``(layer, wavelength_nm)`` of a spectral channel name, or ``None`` for another channel.

    ``layer`` keeps any prefix before ``T``/``S0`` (``diffuse.T``).

    Examples
    --------
    >>> parse_channel("T.560,00nm")
    ('T', 560.0)
    >>> parse_channel("S0.0,5um")
    ('S0', 500.0)
    >>> parse_channel("R") is None
    True
    """
    match = _CHANNEL.match(name)
    if match is None or match["value"].strip(",") == "":
        return None
    number = float(match["value"].replace(",", "."))
    value = number * _PREFIX[match["prefix"] or ""]
    if match["unit"] == "Hz":
        if value <= 0:
            return None
        nm = _SPEED_OF_LIGHT / value * 1e9
    else:
        nm = value * 1e9
    return match["root"] + match["layer"], round(nm, 9)


@dataclass(frozen=True, eq=False)
class SpectralEXR(TextureSource):
    """A spectral OpenEXR texture; ``details`` holds the part, data window and channel indices."""

    def read_rows(self, start: int, stop: int) -> np.ndarray:
        import OpenImageIO as oiio

        image = oiio.ImageInput.open(str(self.path))
        if image is None:
            raise InputError(self.path, f"cannot open: {_oiio_error(oiio)}")
        try:
            part = self.details["part"]
            if part and not image.seek_subimage(part, 0):
                raise InputError(self.path, f"cannot read part {part}: {image.geterror()}")
            indices = np.asarray(self.details["channels"])
            first, last = int(indices.min()), int(indices.max()) + 1
            y0 = self.details["y"]
            pixels = image.read_scanlines(
                part, 0, y0 + start, y0 + stop, 0, first, last, oiio.FLOAT
            )
            if pixels is None or image.has_error:
                raise InputError(
                    self.path,
                    f"rows {start}-{stop} unreadable (truncated or corrupt file?): "
                    f"{image.geterror() or 'no data'}",
                )
        finally:
            image.close()
        pixels = np.asarray(pixels, dtype=np.float32).reshape(stop - start, self.width, -1)
        if np.array_equal(indices, np.arange(first, last)):
            return pixels  # the usual case: bands stored in wavelength order, no copy
        return np.ascontiguousarray(pixels[..., indices - first])


def _oiio_error(oiio) -> str:
    return oiio.geterror() or "not an image OpenImageIO can read"


def _spectral_channels(names) -> dict[str, list[tuple[float, int, str]]]:
    layers: dict[str, list[tuple[float, int, str]]] = {}
    for index, name in enumerate(names):
        parsed = parse_channel(name)
        if parsed is not None:
            layers.setdefault(parsed[0], []).append((parsed[1], index, name))
    return layers


def _parts(path: Path) -> list[tuple[int, object]]:
    import OpenImageIO as oiio

    image = oiio.ImageInput.open(str(path))
    if image is None:
        raise InputError(path, f"cannot open: {_oiio_error(oiio)}")
    try:
        specs = []
        part = 0
        while image.seek_subimage(part, 0):
            specs.append((part, oiio.ImageSpec(image.spec())))
            part += 1
    finally:
        image.close()
    return specs


def read_spectral_exr(path: str | Path, layer: str = "auto") -> SpectralEXR:
    """Open a spectral OpenEXR texture (header only); raise :class:`InputError` on bad data.

    Parameters
    ----------
    path
        The ``.exr`` file.
    layer
        ``reflective`` (the ``T`` channels), ``emissive`` (``S0``) or ``auto``: reflective
        when present, else emissive.
    """
    path = Path(path)
    if layer not in ("auto", *LAYERS):
        raise SharpRGBError(f'--layer must be auto, reflective or emissive, not "{layer}"')
    found: dict[str, tuple[int, object, list]] = {}
    for part, spec in _parts(path):
        for name, channels in _spectral_channels(spec.channelnames).items():
            if name in found:
                raise InputError(path, f"layer {name} is split over parts {found[name][0]}, {part}")
            found[name] = (part, spec, channels)
    if not found:
        names = ", ".join(_parts(path)[0][1].channelnames[:6])
        raise InputError(
            path,
            f"no channel name reads as a wavelength (found {names}); spectral channels are "
            'named like "T.550,00nm" (reflective) or "S0.550,00nm" (emissive)',
        )
    sizes = {
        n: (s.width, s.height) for n, (_, s, _) in found.items() if n.split(".")[-1] in ("T", "S0")
    }
    if len(set(sizes.values())) > 1:
        listed = ", ".join(f"{n} {w}×{h}" for n, (w, h) in sizes.items())
        raise InputError(path, f"layers of mismatching size: {listed}")
    wanted = _choose_layer(path, found, layer)
    part, spec, channels = found[wanted]
    channels.sort()
    wavelengths = np.array([c[0] for c in channels])
    for (w1, _, n1), (w2, _, n2) in zip(channels, channels[1:], strict=False):
        if w1 == w2:
            raise InputError(path, f"duplicate band: {n1} and {n2} are both {w1:g} nm", field=n2)
    check_wavelengths(path, wavelengths)
    kind = "reflective" if wanted.endswith("T") else "emissive"
    notes = [f"layer {wanted} ({kind}), {wavelengths.size} bands"]
    others = sorted(set(found) - {wanted})
    if others:
        notes.append(f"also in the file, not used: {', '.join(others)}")
    if kind == "emissive":
        units = str(spec.getattribute("emissiveUnits") or "W.m^-2.sr^-1")
    else:
        units = "reflectance (fraction of 1)"
    return SpectralEXR(
        path=path,
        format="openexr",
        kind=kind,
        height=spec.height,
        width=spec.width,
        wavelengths=wavelengths,
        units=units,
        notes=tuple(notes),
        details={"part": part, "y": spec.y, "channels": [c[1] for c in channels], "layer": wanted},
    )


def _choose_layer(path: Path, found: dict, layer: str) -> str:
    usable = [n for n in found if n.split(".")[-1] in ("T", "S0")]
    if layer == "auto":
        for suffix in ("T", "S0"):
            hits = [n for n in usable if n.split(".")[-1] == suffix]
            if len(hits) > 1:
                raise InputError(path, f"several {suffix} layers ({', '.join(hits)}): one per file")
            if hits:
                return hits[0]
        raise InputError(
            path, f"only polarisation layers ({', '.join(found)}); need T (reflective) or S0"
        )
    hits = [n for n in usable if n.split(".")[-1] == LAYERS[layer]]
    if not hits:
        raise InputError(path, f"no {layer} layer ({LAYERS[layer]}.*); it has {', '.join(found)}")
    if len(hits) > 1:
        raise InputError(path, f"several {layer} layers ({', '.join(hits)}): one per file")
    return hits[0]
