"""``smartloc bench cycle``: the runtime cycle's own cost, and the Hough gate's.

**Cycle overhead.** The shipped smart-localization net with the built-in monitors and
behaviours and one observer plugin implementing all four observer hooks, driven by 361-beam
scans and the paper's Fig. 8 / Fig. 9 figures cycled over and over (so transitions really
fire: NotLocSucc -> LocSucc -> Obstacles -> back). The localizer is the figures replay wrapped
in a timer; each cycle's overhead is its wall time minus the time spent inside localizer
methods, i.e. hooks + monitors + net + behaviours + pose publishing + the record. Measured
twice: with ``smart_monitors`` alone (the bar: median at most 200 µs) and with ``hough_gate``
added (reported, its cost has its own bar).

**Hough gate.** :func:`smartloc_hough_gate.hough.detect_lines` on a synthetic 361-beam scan of
two parallel walls (seed 001 Fig. 3; bar: median at most 1 ms) and, when present, on the
180-beam scans of ``../shared/data/laser/intel-910-raw.clf.gz``.
"""

from __future__ import annotations

import math
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click
import numpy as np
import yaml

from smartloc.bench._options import seed_option
from smartloc.bench._timing import measure, result_envelope, stats_from_samples
from smartloc.cli._common import EXIT_CHECK_FAILED, emit_json, format_option, out_console
from smartloc.hookspecs import Estimate, LocalizerSpec, SampleMode, SetupContext, hookimpl
from smartloc.io.records import LaserScan
from smartloc.se2 import Pose2D
from smartloc.sources import Frame

__all__ = ["BAR_CYCLE_US", "BAR_HOUGH_US", "command", "corridor_scan", "run_cycle_bench"]

#: Bars of the issue: median cycle overhead and median Hough gate time, microseconds.
BAR_CYCLE_US = 200.0
BAR_HOUGH_US = 1000.0

_PAPER_ROWS = (
    {"v_s_mm2": 91494439.0, "reliability": 0.12, "corruption": 0.1},
    {"v_s_mm2": 40701845.0, "reliability": 0.89, "corruption": 0.05},
    {"v_s_mm2": 29988312.0, "reliability": 0.74, "corruption": 0.1},
    {"v_s_mm2": 1438415.0, "reliability": 0.99, "corruption": 0.02},
    {"v_s_mm2": 1438415.0, "reliability": 0.805, "corruption": 0.134},
    {"v_s_mm2": 1438415.0, "reliability": 0.51, "corruption": 0.50},
    {"v_s_mm2": 1438415.0, "reliability": 0.211, "corruption": 0.55},
    {"v_s_mm2": 1438415.0, "reliability": 0.978, "corruption": 0.013},
)


def corridor_scan(n_beams: int = 361, seed: int = 0) -> LaserScan:
    """A 180° scan (beams from 0° to 180°) between walls at x = 1.3 m and x = -1.8 m.

    The shape of seed 001's Fig. 3: its Hough peaks are (-1.3 m, 180°) and (1.8 m, 180°).
    An end wall at y = 12 m; readings beyond 8 m are max-range; 1 cm Gaussian range noise.
    """
    rng = np.random.default_rng(seed)
    ang = np.linspace(0.0, math.pi, n_beams)
    c, s = np.cos(ang), np.sin(ang)
    with np.errstate(divide="ignore"):
        right = np.where(c > 1e-9, 1.3 / np.where(c > 1e-9, c, 1.0), np.inf)
        left = np.where(c < -1e-9, -1.8 / np.where(c < -1e-9, c, -1.0), np.inf)
        end = np.where(s > 1e-9, 12.0 / np.where(s > 1e-9, s, 1.0), np.inf)
    r = np.minimum(np.minimum(right, left), end) + rng.normal(0.0, 0.01, n_beams)
    r = np.where(r > 8.0, 8.0, r)
    return LaserScan(0.0, r, 0.0, math.pi / (n_beams - 1), 8.0)


class _Timer:
    """Accumulates the time spent in a wrapped object's methods."""

    def __init__(self) -> None:
        self.ns = 0


class _TimedLocalizer:
    def __init__(self, inner: Any, timer: _Timer) -> None:
        self._inner = inner
        self._timer = timer

    def _timed(self, fn: Callable[..., Any], *args: Any) -> Any:
        t0 = time.perf_counter_ns()
        try:
            return fn(*args)
        finally:
            self._timer.ns += time.perf_counter_ns() - t0

    def predict(self, motion: Pose2D, frame: Frame) -> None:
        self._timed(self._inner.predict, motion, frame)

    def update(self, scan: LaserScan, world_map: Any) -> None:
        self._timed(self._inner.update, scan, world_map)

    def estimate(self) -> Estimate:
        result: Estimate = self._timed(self._inner.estimate)
        return result

    def set_sample_mode(self, mode: SampleMode) -> None:
        self._timed(self._inner.set_sample_mode, mode)

    def anchor(self, pose: Pose2D, covariance: Any) -> None:
        self._timed(self._inner.anchor, pose, covariance)


class _BenchPlugin:
    """An in-Python plugin: a timed figures replay and all four observer hooks."""

    def __init__(self, timer: _Timer) -> None:
        self.timer = timer
        self.seen = 0

    @hookimpl
    def smartloc_localizers(self) -> list[LocalizerSpec[Any]]:
        from smartloc_dead_reckoning import DeadReckoning, DeadReckoningOptions
        from smartloc_replay import ReplayFiguresOptions, _create_replay

        def replay(options: ReplayFiguresOptions, ctx: SetupContext) -> _TimedLocalizer:
            return _TimedLocalizer(_create_replay(options, ctx), self.timer)

        def dead_reckoning(options: DeadReckoningOptions, ctx: SetupContext) -> _TimedLocalizer:
            return _TimedLocalizer(DeadReckoning(options), self.timer)

        return [
            LocalizerSpec("bench_timed_replay", ReplayFiguresOptions, replay),
            LocalizerSpec("bench_timed_dead_reckoning", DeadReckoningOptions, dead_reckoning),
        ]

    @hookimpl
    def smartloc_cycle_start(self, cycle: int, frame: Frame) -> None:
        self.seen += 1

    @hookimpl
    def smartloc_event_dispatched(self, cycle: int, event: str | None, fired: Any) -> None:
        self.seen += 1

    @hookimpl
    def smartloc_transition_fired(self, cycle: int, transition: str, event: str | None) -> None:
        self.seen += 1

    @hookimpl
    def smartloc_cycle_end(self, cycle: int, record: Any) -> None:
        self.seen += 1


def _config(folder: Path, cycles: int, hough: bool) -> Path:
    rows = [{"figures": _PAPER_ROWS[i % len(_PAPER_ROWS)]} for i in range(cycles)]
    (folder / "figures.yaml").write_text(
        yaml.safe_dump({"format": 1, "cycles": rows}), encoding="utf-8"
    )
    monitors: list[dict[str, Any]] = [{"plugin": "smart_monitors"}]
    if hough:
        monitors.append({"plugin": "hough_gate"})
    config = {
        "format": 1,
        "net": "smart_localization",
        "source": {"plugin": "recorded", "options": {"path": "unused.jsonl"}},
        "localizers": [
            {"plugin": "bench_timed_replay", "options": {"path": "figures.yaml"}},
            {"plugin": "bench_timed_dead_reckoning"},
        ],
        "monitors": monitors,
        "behaviours": [
            {"plugin": p} for p in ("motion", "pose_source", "update_gate", "speech", "samples")
        ],
        "pose_sources": {
            "localizer": "bench_timed_replay",
            "odometry": "bench_timed_dead_reckoning",
        },
    }
    path = folder / f"robot_{'hough' if hough else 'plain'}.yaml"
    path.write_text(yaml.safe_dump(config), encoding="utf-8")
    return path


def _cycle_overhead(cycles: int, hough: bool, seed: int) -> dict[str, Any]:
    from smartloc.registry import build_registry
    from smartloc.runtime import Runtime, load_config

    timer = _Timer()
    plugin = _BenchPlugin(timer)
    registry = build_registry(extra=[("bench", plugin)])
    scan = corridor_scan(361, seed)
    warm = 50
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        loaded = load_config(_config(folder, cycles + warm, hough), registry)
        runtime = Runtime(loaded, registry, seed=seed)
        runtime.start()
        overhead: list[float] = []
        total: list[float] = []
        for i in range(cycles + warm):
            frame = Frame(time=0.1 * i, odometry=Pose2D(0.01 * i, 0.0, 0.0), scan=scan)
            before = timer.ns
            t0 = time.perf_counter_ns()
            runtime.step(frame)
            dt = time.perf_counter_ns() - t0
            if i >= warm:
                total.append(dt * 1e-9)
                overhead.append((dt - (timer.ns - before)) * 1e-9)
    return {
        "overhead": stats_from_samples(overhead).to_dict(),
        "total_with_localizer": stats_from_samples(total).to_dict(),
        "cycles": cycles,
        "observer_calls": plugin.seen,
        "monitors": ["smart_monitors", "hough_gate"] if hough else ["smart_monitors"],
    }


def _hough(repeat: int, seed: int) -> dict[str, Any]:
    from smartloc.features.hough import detect_lines

    scan = corridor_scan(361, seed)
    out: dict[str, Any] = {
        "synthetic_361": measure(lambda: detect_lines(scan), repeat=repeat, number=5).to_dict()
    }
    intel = Path(__file__).resolve().parents[2].parent / "shared/data/laser/intel-910-raw.clf.gz"
    if intel.exists():
        from smartloc.sources import RecordedSource

        scans = [f.scan for f in RecordedSource(intel, limit=200).frames() if f.scan is not None]
        samples = []
        for s in scans:
            detect_lines(s)
            t0 = time.perf_counter_ns()
            detect_lines(s)
            samples.append((time.perf_counter_ns() - t0) * 1e-9)
        out["intel_180"] = {**stats_from_samples(samples).to_dict(), "scans": len(scans)}
    return out


def run_cycle_bench(cycles: int = 2000, repeat: int = 200, seed: int = 0) -> dict[str, Any]:
    """Measure the cycle overhead and the Hough gate.

    Args:
        cycles: Timed cycles per configuration (after 50 warm-up cycles).
        repeat: Timed samples of the Hough gate on the synthetic scan.
        seed: Seed of the synthetic scan's noise and of the run.

    Returns:
        The result envelope (``results.cycle``, ``results.cycle_with_hough``,
        ``results.hough``, ``results.bars``).
    """
    plain = _cycle_overhead(cycles, hough=False, seed=seed)
    with_hough = _cycle_overhead(cycles, hough=True, seed=seed)
    hough = _hough(repeat, seed)
    bars = {
        "cycle_overhead_median_us": {
            "bar": BAR_CYCLE_US,
            "measured": plain["overhead"]["median_us"],
            "ok": plain["overhead"]["median_us"] <= BAR_CYCLE_US,
        },
        "hough_361_median_us": {
            "bar": BAR_HOUGH_US,
            "measured": hough["synthetic_361"]["median_us"],
            "ok": hough["synthetic_361"]["median_us"] <= BAR_HOUGH_US,
        },
    }
    return result_envelope(
        "cycle",
        {"cycle": plain, "cycle_with_hough": with_hough, "hough": hough, "bars": bars},
        params={"cycles": cycles, "repeat": repeat, "seed": seed},
        notes=[
            "overhead = cycle wall time minus time inside localizer methods (hooks, monitors,"
            " net dispatch and closure, behaviours, pose publishing, record)",
            "single process; figures measured on a shared machine are upper bounds",
        ],
    )


@click.command("cycle")
@click.option(
    "--cycles",
    type=click.IntRange(min=10),
    default=2000,
    show_default=True,
    help="Timed cycles per configuration (after 50 warm-up cycles).",
)
@click.option(
    "--repeat",
    type=click.IntRange(min=5),
    default=200,
    show_default=True,
    help="Timed samples of the Hough gate on the synthetic scan.",
)
@seed_option("Seed of the synthetic scan noise and of the run.")
@format_option
@click.pass_context
def command(ctx: click.Context, cycles: int, repeat: int, seed: int, fmt: str) -> None:
    """Time the runtime cycle's overhead and the Hough gate (exit 1 when a bar fails).

    \b
    Examples:
      smartloc bench cycle
      smartloc bench cycle --cycles 5000 --format json > cycle.json
    """
    result = run_cycle_bench(cycles, repeat, seed)
    bars = result["results"]["bars"]
    if fmt == "json":
        emit_json(result)
    else:
        console = out_console()
        r = result["results"]
        console.print(
            f"cycle overhead (smart_monitors): median {r['cycle']['overhead']['median_us']:.1f} µs,"
            f" p95 {r['cycle']['overhead']['p95_us']:.1f} µs over {cycles} cycles"
        )
        console.print(
            "cycle overhead (+ hough_gate): median"
            f" {r['cycle_with_hough']['overhead']['median_us']:.1f} µs"
        )
        console.print(f"hough 361 beams: median {r['hough']['synthetic_361']['median_us']:.1f} µs")
        if "intel_180" in r["hough"]:
            console.print(
                f"hough Intel 180 beams: median {r['hough']['intel_180']['median_us']:.1f} µs"
            )
        for name, bar in bars.items():
            mark = "[green]ok[/]" if bar["ok"] else "[red]FAIL[/]"
            console.print(
                f"bar {name}: {bar['measured']:.1f} <= {bar['bar']:.0f} {mark}", markup=True
            )
    if not all(b["ok"] for b in bars.values()):
        ctx.exit(EXIT_CHECK_FAILED)
