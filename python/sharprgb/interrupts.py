"""Ctrl-C that always stops: a SIGINT handler that records the interrupt before raising it.

Native code (usd-core among others) can catch the ``KeyboardInterrupt`` that Python's own handler
raises and carry on.  The handler installed by :func:`guard` remembers that the user asked to
stop, so :func:`check` (called before any output file is committed, and by the CLI when a
command returns) raises again however the first one was swallowed.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator

__all__ = ["guard", "check", "deferred", "interrupted", "stopping"]

_state = {"interrupted": False, "stopping": False, "deferred": 0}


def interrupted() -> bool:
    """Whether Ctrl-C was pressed while :func:`guard` was active."""
    return _state["interrupted"]


def check() -> None:
    """Raise :class:`KeyboardInterrupt` if Ctrl-C was pressed (even if it was swallowed since)."""
    if _state["interrupted"] and not _state["stopping"]:
        raise KeyboardInterrupt


def _handler(signum, frame) -> None:
    _state["interrupted"] = True
    # Winding down, a second Ctrl-C only records; inside deferred() the raise waits for its end.
    if not _state["stopping"] and not _state["deferred"]:
        raise KeyboardInterrupt


@contextlib.contextmanager
def deferred() -> Iterator[None]:
    """Hold a Ctrl-C until the block ends, then raise it.

    For native code that would catch the ``KeyboardInterrupt``, print its own traceback and
    carry on (usd-core's module loader does, while ``pxr`` is imported or plugins load).
    """
    _state["deferred"] += 1
    try:
        yield
    finally:
        _state["deferred"] -= 1
    check()


def stopping() -> None:
    """Say the interrupt is being handled: further Ctrl-C no longer raises."""
    _state["stopping"] = True


@contextlib.contextmanager
def guard() -> Iterator[None]:
    """Install the recording SIGINT handler for the duration (main thread only; else a no-op)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:  # the parent asked us to ignore it
        yield
        return
    previous = signal.signal(signal.SIGINT, _handler)
    _state.update(interrupted=False, stopping=False, deferred=0)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        _state.update(interrupted=False, stopping=False, deferred=0)
