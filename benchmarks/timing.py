"""Timing helpers shared by the benchmark scripts (run as ``python benchmarks/<name>.py``)."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable


def run_times(function: Callable[[], object], repeat: int) -> list[float]:
    """Wall-clock seconds of ``repeat`` calls of ``function``."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return times


def median_time(function: Callable[[], object], repeat: int) -> float:
    """Median of ``repeat`` timed calls."""
    return statistics.median(run_times(function, repeat))


def best_time(function: Callable[[], object], repeat: int = 3) -> float:
    """Fastest of ``repeat`` timed calls."""
    return min(run_times(function, repeat))
