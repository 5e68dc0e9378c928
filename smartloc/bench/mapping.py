"""``smartloc bench mapping``: scan registration and HIMM speed, and SLAM accuracy on Intel.

Two figures against targets (issue "Map building"): the 910 Intel scans registered and mapped
in at most 30 s on one core, and one HIMM update of a 361-beam scan in at most 1 ms. The run
also evaluates the registered trajectory with the relation metric of Kümmerle et al. on the 92
Intel relations (and the 70 shorter than 60 s) beside raw odometry and the GMapping poses, and
overlays the map of the CMU Wean log ``robotdata1`` (registered, and raw odometry) on the given
``wean.dat`` map: the fraction of its occupied cells within 10 cm of a given wall.

Both wall-clock and process CPU seconds are reported: the run is single-threaded, so CPU
seconds are what one core needs even when the machine is shared.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any

import click
import numpy as np

from smartloc.bench._options import repeat_option
from smartloc.bench._timing import measure, result_envelope
from smartloc.cli._common import EXIT_CHECK_FAILED, emit_json, format_option, out_console
from smartloc.errors import UserError

__all__ = ["command", "run_benchmark"]

TARGET_MAPPING_S = 30.0
TARGET_HIMM_MS = 1.0
TARGET_SHORT_RELATIONS_M = 0.05

_DATA = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "laser"


def _himm_update(repeat: int) -> dict[str, Any]:
    from smartloc.maps.himm import HimmGrid, HimmOptions

    out: dict[str, Any] = {}
    angles = np.linspace(-math.pi / 2, math.pi / 2, 361)
    ranges = 4.0 + 3.0 * np.abs(np.sin(3 * angles))  # a few metres, like an indoor scan
    for method in ("original", "modified"):
        grid = HimmGrid(HimmOptions(method=method), origin=(-20.0, -20.0), size=(40.0, 40.0))
        k = [0]

        def step(grid: HimmGrid = grid, k: list[int] = k) -> None:
            k[0] += 1
            grid.integrate([0.0, 0.0, 0.01 * k[0]], ranges, angles, 30.0)

        out[method] = measure(step, repeat=repeat, number=5, warmup=3).to_dict()
    return out


def _accuracy(trajectory: Any, relations: Any) -> dict[str, Any]:
    from smartloc.eval.relations import relation_errors

    full = relation_errors(trajectory, relations)
    short = relation_errors(trajectory, relations, max_span=60.0)
    return {"all": full.to_dict(), "under_60_s": short.to_dict()}


def _wean_overlay(wean_dir: Path) -> dict[str, Any]:
    from smartloc.io.robot_log import read_log
    from smartloc.mapping import MapBuilder, MapBuilderOptions
    from smartloc.mapping.overlay import overlay_maps
    from smartloc.maps.wean import read_wean_map

    files = {"map": wean_dir / "wean.dat.gz", "log": wean_dir / "robotdata1.log.gz"}
    for path in files.values():
        if not path.exists():
            raise UserError(f"{path} is missing; pass --data pointing at shared/data/laser")
    given = read_wean_map(files["map"])
    log = read_log(files["log"])
    out: dict[str, Any] = {"log": files["log"].name, "scans": len(log.scans)}
    for name, register in (("registered", True), ("raw_odometry", False)):
        builder = MapBuilder(MapBuilderOptions(register_scans=register))
        t0 = time.perf_counter()
        builder.add_all(log.scans)
        seconds = time.perf_counter() - t0
        overlay = overlay_maps(builder.grid.to_occupancy_grid(), given)
        out[name] = {
            **overlay.to_dict(),
            "discarded": builder.summary()["discarded"],
            "seconds": seconds,
        }
    return out


def run_benchmark(data_dir: Path, *, repeat: int = 50, features: bool = False) -> dict[str, Any]:
    """Register and map the Intel log, time it and evaluate it.

    Args:
        data_dir: The folder holding ``intel-910-raw.clf.gz``, the GMapping TUM file and
            ``intel-910.relations`` (``../shared/data/laser``).
        repeat: Samples of the HIMM update timing.
        features: Add Hough feature matching on polygonal scans.

    Raises:
        UserError: A data file is missing.
    """
    from smartloc.cli.map_build import _line_detectors
    from smartloc.eval.relations import read_relations
    from smartloc.io.robot_log import read_log
    from smartloc.io.tum import Trajectory, read_tum
    from smartloc.mapping import MapBuilder, MapBuilderOptions

    files = {
        "log": data_dir / "intel-910-raw.clf.gz",
        "gmapping": data_dir / "intel-910-gmapping.tum.gz",
        "relations": data_dir / "intel-910.relations",
    }
    for path in files.values():
        if not path.exists():
            raise UserError(f"{path} is missing; pass --data pointing at shared/data/laser")
    log = read_log(files["log"])
    relations = read_relations(files["relations"])
    scan_lines, simulated = _line_detectors()
    builder = MapBuilder(
        MapBuilderOptions(),
        line_detector=scan_lines,
        simulated_lines=simulated if features else None,
    )
    builder.add(log.scans[0])  # compile the kernels outside the timed run
    builder = MapBuilder(
        MapBuilderOptions(),
        line_detector=scan_lines,
        simulated_lines=simulated if features else None,
    )
    t0, c0 = time.perf_counter(), time.process_time()
    builder.add_all(log.scans)
    seconds, cpu_seconds = time.perf_counter() - t0, time.process_time() - c0
    stamps = np.array([s.timestamp for s in log.scans])
    odometry = Trajectory(stamps, np.array([s.odometry for s in log.scans], dtype=np.float64))
    registered = Trajectory(*builder.trajectory())
    himm = _himm_update(repeat)
    accuracy = _accuracy(registered, relations)
    himm_median = max(v["median_us"] for v in himm.values()) / 1e3
    short_mean = accuracy["under_60_s"]["translation_m"]["mean"]
    bars = {
        "mapping_cpu_s": {
            "measured": cpu_seconds,
            "bar": TARGET_MAPPING_S,
            "ok": cpu_seconds <= TARGET_MAPPING_S,
        },
        "himm_update_ms": {
            "measured": himm_median,
            "bar": TARGET_HIMM_MS,
            "ok": himm_median <= TARGET_HIMM_MS,
        },
        "short_relations_m": {
            "measured": short_mean,
            "bar": TARGET_SHORT_RELATIONS_M,
            "ok": short_mean <= TARGET_SHORT_RELATIONS_M,
        },
    }
    return {
        "bars": bars,
        "mapping": {
            "scans": len(log.scans),
            "seconds": seconds,
            "cpu_seconds": cpu_seconds,
            "target_seconds": TARGET_MAPPING_S,
            "meets_target": seconds <= TARGET_MAPPING_S,
            "meets_target_cpu": cpu_seconds <= TARGET_MAPPING_S,
            "scans_per_second": len(log.scans) / seconds,
            **builder.summary(),
        },
        "himm_update_361_beams_us": himm,
        "himm_meets_target": all(v["median_us"] <= TARGET_HIMM_MS * 1e3 for v in himm.values()),
        "relations": {
            "registered": accuracy,
            "raw_odometry": _accuracy(odometry, relations),
            "gmapping": _accuracy(read_tum(files["gmapping"]), relations),
        },
        "wean_overlay": _wean_overlay(data_dir / "cmu-wean"),
    }


@click.command()
@click.option(
    "--data",
    "data_dir",
    type=click.Path(path_type=Path, file_okay=False),
    default=_DATA,
    show_default="../shared/data/laser",
    help="Folder of the Intel log, GMapping poses, relations and cmu-wean/.",
)
@repeat_option(50)
@click.option("--features", is_flag=True, help="Add Hough feature matching (ASF).")
@format_option
@click.pass_context
def command(ctx: click.Context, data_dir: Path, repeat: int, features: bool, fmt: str) -> None:
    """Map the Intel log; time it and HIMM, evaluate accuracy and the CMU Wean overlay.

    Exit 1 when a bar fails: 910 scans in at most 30 CPU seconds, one HIMM update of a
    361-beam scan at most 1 ms (median), at most 0.05 m mean error on the relations under 60 s.

    \b
    Example:
      smartloc bench mapping --format json > mapping.json
    """
    results = run_benchmark(data_dir, repeat=repeat, features=features)
    envelope = result_envelope(
        "mapping",
        results,
        params={"repeat": repeat, "features": features, "data": str(data_dir)},
        notes=[
            f"targets: 910 scans in <= {TARGET_MAPPING_S} CPU s (one core), one HIMM update"
            f" of a 361-beam scan <= {TARGET_HIMM_MS} ms, <= {TARGET_SHORT_RELATIONS_M} m on"
            " the relations under 60 s"
        ],
    )
    failed = not all(bar["ok"] for bar in results["bars"].values())
    if fmt == "json":
        emit_json(envelope)
        if failed:
            ctx.exit(EXIT_CHECK_FAILED)
        return
    m = results["mapping"]
    console = out_console()
    console.print(
        f"mapping: {m['scans']} scans in {m['seconds']:.1f} s wall, {m['cpu_seconds']:.1f} s CPU"
        f" ({m['scans_per_second']:.0f}/s; target {TARGET_MAPPING_S:.0f} s),"
        f" {m['discarded']} discarded"
    )
    for method, stats in results["himm_update_361_beams_us"].items():
        console.print(f"HIMM {method}: {stats['median_us']:.0f} µs median per 361-beam scan")
    for name, acc in results["relations"].items():
        a, s = acc["all"]["translation_m"], acc["under_60_s"]["translation_m"]
        console.print(
            f"{name}: {a['mean']:.3f} ± {a['std']:.3f} m on all relations,"
            f" {s['mean']:.3f} ± {s['std']:.3f} m on those under 60 s"
        )
    w = results["wean_overlay"]
    for name in ("registered", "raw_odometry"):
        console.print(
            f"CMU Wean {w['log']} {name}: {w[name]['fraction_within']:.1%} of map-occupied cells"
            f" within {w[name]['tolerance_m'] * 100:.0f} cm of a wean.dat wall"
        )
    for name, bar in results["bars"].items():
        mark = "[green]ok[/]" if bar["ok"] else "[red]FAIL[/]"
        console.print(f"bar {name}: {bar['measured']:.3f} <= {bar['bar']:g} {mark}", markup=True)
    if failed:
        ctx.exit(EXIT_CHECK_FAILED)
