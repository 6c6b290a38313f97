"""The sentences a config states about its own numbers, computed rather than typed.

A log space's description gives the linear range its code values 0 to 1 hold, evaluated by
OCIO on the curve the config carries; a space whose float32 round trips miss
:data:`~sharprgb.ocio.definitions.ROUND_TRIP_GOAL` states the measured numbers of its
:class:`~sharprgb.ocio.definitions.RoundTrip`; the config's own description names the OCIO
optimisation flags hosts should use.
"""

from __future__ import annotations

import textwrap

import PyOpenColorIO as ocio

from sharprgb.ocio import definitions as d

__all__ = [
    "HOST_OPTIMIZATION_FLAGS",
    "decoded_range",
    "range_sentence",
    "round_trip_sentence",
    "optimisation_paragraph",
    "stated_numbers",
]

#: OCIO's default CPU optimisation without its approximate pow / log / exp: as fast for these
#: analytic transforms, and as exact as ``OPTIMIZATION_LOSSLESS`` (0xBBC3FC3 in OCIO 2.2 ... 2.6).
HOST_OPTIMIZATION_FLAGS = int(ocio.OPTIMIZATION_DEFAULT) & ~int(ocio.OPTIMIZATION_FAST_LOG_EXP_POW)


def decoded_range(encoding: ocio.Transform) -> tuple[float, float]:
    """The linear values code values 0 and 1 decode to, evaluated by OCIO (float32, lossless).

    Parameters
    ----------
    encoding
        A per-channel transform from linear values to code values (a curve as the config
        carries it); OCIO evaluates its inverse.

    Returns
    -------
    tuple
        ``(linear at code 0, linear at code 1)``.

    Examples
    --------
    >>> decoded_range(ocio.ExponentTransform(value=[0.5, 0.5, 0.5, 1.0]))
    (0.0, 1.0)
    """
    processor = ocio.Config.CreateRaw().getProcessor(encoding, ocio.TRANSFORM_DIR_INVERSE)
    cpu = processor.getOptimizedCPUProcessor(
        ocio.BIT_DEPTH_F32, ocio.BIT_DEPTH_F32, ocio.OPTIMIZATION_LOSSLESS
    )
    low, high = (float(cpu.applyRGB([code] * 3)[0]) for code in (0.0, 1.0))
    return low, high


def range_sentence(encoding: ocio.Transform) -> str:
    """``"Code values 0 to 1 hold linear <low> to <high>."`` for :func:`decoded_range`.

    Examples
    --------
    >>> range_sentence(ocio.ExponentTransform(value=[0.5, 0.5, 0.5, 1.0]))
    'Code values 0 to 1 hold linear 0 to 1.'
    """
    low, high = decoded_range(encoding)
    return f"Code values 0 to 1 hold linear {low:.5g} to {high:.5g}."


def _number(value: float, digits: int = 2) -> str:
    return f"{value:.{digits - 1}e}".replace("e-0", "e-").replace("e+00", "")


def round_trip_sentence(round_trip: d.RoundTrip) -> str:
    """What a space's float32 round trips through scene_linear reach, as measured.

    Examples
    --------
    >>> round_trip_sentence(d.RoundTrip(2e-3, 3e-3, 5e-6, "near black"))[:77]
    'Float32 round trips through scene_linear: within 5.0e-6 from code value 0.03 '
    """
    above = ""
    if round_trip.above_black is not None:
        above = (
            f"within {_number(round_trip.above_black)} from code value "
            f"{d.ROUND_TRIP_ABOVE_BLACK:g} up; "
        )
    return (
        f"Float32 round trips through scene_linear: {above}up to "
        f"{_number(round_trip.lossless)} {round_trip.cause} (measured; OCIO lossless "
        f"optimisation, {_number(round_trip.default)} with its default)."
    )


def optimisation_paragraph() -> str:
    """The config description's paragraph on round trips and the flags hosts should use."""
    flags = f"0x{HOST_OPTIMIZATION_FLAGS:X}"
    return textwrap.fill(
        f"Float32 round trips through scene_linear (each way its own processor) stay within "
        f"{_number(d.ROUND_TRIP_GOAL, 1)} for every invertible space with OCIO's "
        f"OPTIMIZATION_LOSSLESS, "
        f"or its default without OPTIMIZATION_FAST_LOG_EXP_POW (flags {flags}; where a host "
        f"offers no setting, set OCIO_OPTIMIZATION_FLAGS={flags}), except where a space's "
        f"description states more.  The default's approximate pow, log and exp cost up "
        f"to {_number(d.FAST_POW_ROUND_TRIP)}.  The ACES output views invert only approximately.",
        width=92,
    )


def stated_numbers(
    description: str, encoding: ocio.Transform | None, round_trip: d.RoundTrip | None
) -> str:
    """``description`` followed by what the config states of the space's numbers.

    Parameters
    ----------
    description
        The space's own sentence.
    encoding
        For a log space, its curve from linear to code values (:func:`range_sentence`).
    round_trip
        Its measured round trips where they miss the goal (:func:`round_trip_sentence`).

    Examples
    --------
    >>> stated_numbers("A square root.", ocio.ExponentTransform(value=[0.5] * 3 + [1.0]), None)
    'A square root. Code values 0 to 1 hold linear 0 to 1.'
    """
    parts = [description]
    if encoding is not None:
        parts.append(range_sentence(encoding))
    if round_trip is not None:
        parts.append(round_trip_sentence(round_trip))
    return " ".join(parts)
