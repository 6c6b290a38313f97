"""Ctrl-C at any moment: exit 130, one line, no traceback, nothing written, never carries on."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from sharprgb import interrupts
from sharprgb.io_utils import atomic_write


@pytest.fixture(autouse=True)
def python_sigint_handler():
    """Python's own SIGINT handler, even when the test run was started with SIGINT ignored."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def _press_ctrl_c() -> None:
    os.kill(os.getpid(), signal.SIGINT)
    time.sleep(0.05)  # let the handler run


def test_an_interrupt_a_library_swallowed_still_stops_the_next_write(tmp_path):
    target = tmp_path / "palette.csv"
    with interrupts.guard():
        try:  # what usd-core's module loader does with a KeyboardInterrupt
            _press_ctrl_c()
        except KeyboardInterrupt:
            pass
        assert interrupts.interrupted()
        with pytest.raises(KeyboardInterrupt), atomic_write(target) as handle:
            handle.write("name,r,g,b\n")
    assert not target.exists() and list(tmp_path.iterdir()) == []
    assert not interrupts.interrupted()  # the guard's end forgets it


def test_deferred_holds_the_interrupt_until_the_block_ends():
    reached = []
    with interrupts.guard(), pytest.raises(KeyboardInterrupt):
        with interrupts.deferred():
            _press_ctrl_c()
            reached.append("end of block")
    assert reached == ["end of block"]


PALETTE = ["palette", "-m", "colorchecker", "-m", "gold", "-i", "A", "-i", "FL2", "-i", "D65",
           "-i", "LED-B3", "-s", "sharp", "-s", "srgb", "--format", "all", "-q"]


@pytest.mark.parametrize("delay", [0.7, 1.3])
def test_ctrl_c_during_a_batch(tmp_path, delay):
    """Early (imports) and in the window where usd-core used to swallow the interrupt."""
    out = tmp_path / "palettes"
    process = subprocess.Popen(
        [sys.executable, "-m", "sharprgb", *PALETTE, "--out-dir", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    time.sleep(delay)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 130, err
    assert err == "sharprgb: interrupted\n", err
    assert not (out / "metamerism.csv").exists()  # it never ran on to the end
    assert not out.exists() or all(not p.name.startswith(".") for p in out.iterdir())
