"""Shared timing helpers for every ``smartloc bench`` command.

A benchmark times a callable with :func:`measure` (``repeat`` samples, each the mean of
``number`` back-to-back calls, after ``warmup`` untimed calls), then wraps its figures in the
common JSON envelope of :func:`result_envelope` so results from different runs, machines and
versions can be compared (see ``docs/benchmarks.md``).

Example:
    >>> stats = measure(lambda: sum(range(100)), repeat=5, number=10)
    >>> sorted(stats.to_dict())[:3]
    ['max_us', 'mean_us', 'median_us']
    >>> envelope = result_envelope("demo", {"sum": stats.to_dict()}, params={"repeat": 5})
    >>> envelope["name"], "cpu" in envelope["machine"]
    ('demo', True)
"""

from __future__ import annotations

import datetime as _dt
import os
import platform
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = [
    "ENVELOPE_VERSION",
    "TimingStats",
    "machine_info",
    "measure",
    "result_envelope",
    "stats_from_samples",
]

#: Version of the JSON result envelope; bump it when its keys change.
ENVELOPE_VERSION: int = 1


@dataclass(frozen=True)
class TimingStats:
    """Summary of repeated timings, in microseconds per call.

    Attributes:
        median_us: Median time per call (µs).
        p95_us: 95th percentile of the per-call time (µs).
        mean_us: Mean time per call (µs).
        min_us: Fastest sample (µs per call).
        max_us: Slowest sample (µs per call).
        repeat: Number of samples.
        number: Calls per sample (each sample is their mean).
    """

    median_us: float
    p95_us: float
    mean_us: float
    min_us: float
    max_us: float
    repeat: int
    number: int

    def to_dict(self) -> dict[str, float | int]:
        """A JSON-ready mapping (times rounded to 0.001 µs)."""
        return {
            "median_us": round(self.median_us, 3),
            "p95_us": round(self.p95_us, 3),
            "mean_us": round(self.mean_us, 3),
            "min_us": round(self.min_us, 3),
            "max_us": round(self.max_us, 3),
            "repeat": self.repeat,
            "number": self.number,
        }


def stats_from_samples(samples_s: Sequence[float], *, number: int = 1) -> TimingStats:
    """Summarise per-call samples given in seconds.

    Args:
        samples_s: One time per sample, in seconds per call.
        number: Calls that were averaged into each sample (recorded only).

    Returns:
        The statistics in microseconds.

    Raises:
        ValueError: No samples.
    """
    if len(samples_s) == 0:
        raise ValueError("no timing samples; use repeat >= 1")
    us = np.asarray(samples_s, dtype=np.float64) * 1e6
    return TimingStats(
        median_us=float(np.median(us)),
        p95_us=float(np.percentile(us, 95)),
        mean_us=float(np.mean(us)),
        min_us=float(np.min(us)),
        max_us=float(np.max(us)),
        repeat=len(us),
        number=number,
    )


def measure(
    func: Callable[[], object], *, repeat: int, number: int = 1, warmup: int = 1
) -> TimingStats:
    """Time ``func`` (called with no arguments).

    Args:
        func: The work to time; its result is ignored.
        repeat: Number of samples (>= 1).
        number: Calls per sample (>= 1); use more for calls of a few microseconds so the
            timer's own cost does not count.
        warmup: Untimed calls before the first sample (JIT compilation, caches).

    Returns:
        Per-call statistics in microseconds.

    Raises:
        ValueError: ``repeat`` or ``number`` below 1.
    """
    if repeat < 1 or number < 1:
        raise ValueError(f"repeat and number must be >= 1, got repeat={repeat} number={number}")
    for _ in range(warmup):
        func()
    clock = time.perf_counter_ns
    samples: list[float] = []
    for _ in range(repeat):
        t0 = clock()
        for _ in range(number):
            func()
        samples.append((clock() - t0) * 1e-9 / number)
    return stats_from_samples(samples, number=number)


def _cpu_name() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.lower().startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine_info() -> dict[str, Any]:
    """What the figures were measured on: CPU, core count, load, OS, Python, numpy.

    Returns:
        A JSON-ready mapping; ``load_average`` is the 1/5/15-minute load when the OS reports
        it (a loaded machine gives slower, noisier figures).
    """
    try:
        load: list[float] | None = [round(x, 2) for x in os.getloadavg()]
    except (OSError, AttributeError):
        load = None
    return {
        "cpu": _cpu_name(),
        "cores": os.cpu_count(),
        "load_average": load,
        "platform": platform.platform(),
        "python": platform.python_version(),
        "python_implementation": sys.implementation.name,
        "numpy": np.__version__,
    }


def result_envelope(
    name: str,
    results: Mapping[str, Any],
    *,
    params: Mapping[str, Any] | None = None,
    notes: Sequence[str] = (),
) -> dict[str, Any]:
    """Wrap a benchmark's results in the common JSON envelope.

    Args:
        name: Benchmark name (``engine``, ``reach``, ...), as in ``smartloc bench <name>``.
        results: The benchmark's figures (JSON-ready).
        params: The parameters it ran with (repeat counts, sizes, seeds).
        notes: Free-text remarks (e.g. what a target is).

    Returns:
        ``{"envelope", "name", "version", "date", "python", "numpy", "cpu", "machine",
        "params", "results", "notes"}``.
    """
    from smartloc import __version__

    machine = machine_info()
    return {
        "envelope": ENVELOPE_VERSION,
        "name": name,
        "version": __version__,
        "date": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
        "python": machine["python"],
        "numpy": machine["numpy"],
        "cpu": machine["cpu"],
        "machine": machine,
        "params": dict(params or {}),
        "results": dict(results),
        "notes": list(notes),
    }
