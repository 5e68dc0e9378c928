"""``smartloc bench mcl``: time of one full MCL update on the real Intel log, one core.

A *full update* is what the filter does per scan: predict (sample the odometry motion model for
every particle), weight (the sensor model on the subsampled beams) and resample (low variance;
forced every update here, ``resample_threshold = 1``), plus the reliability at the estimate. The
scans are the Intel log's, in order, the filter tracking from the first reference pose on the
map built from the GMapping poses (5 cm), so the particle clouds and the ranges are those of a
real run. Every sensor model is timed on the same scans; the bars of the issue apply to the
default model (the likelihood field): 2,000 particles x 60 beams at most 4 ms median, 10,000 x
180 at most 40 ms.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import click
import numpy as np

from smartloc.bench._options import seed_option
from smartloc.bench._timing import result_envelope, stats_from_samples
from smartloc.cli._common import EXIT_CHECK_FAILED, emit_json, format_option, out_console
from smartloc.errors import UserError

__all__ = ["BARS_MS", "command", "run_mcl_bench"]

#: (particles, beams) -> bar on the median full update, milliseconds (likelihood field).
BARS_MS: dict[tuple[int, int], float] = {(2000, 60): 4.0, (10000, 180): 40.0}

_DATA = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "laser"


def _intel() -> tuple[Any, list[Any], Any]:
    """The Intel scans with odometry, their reference poses and the reference map."""
    from smartloc.io.robot_log import read_log
    from smartloc.io.tum import read_tum
    from smartloc.runs.replay import log_frames, reference_map

    log_path = _DATA / "intel-910-raw.clf.gz"
    ref_path = _DATA / "intel-910-gmapping.tum.gz"
    for p in (log_path, ref_path):
        if not p.is_file():
            raise UserError(f"{p} is missing; bench mcl needs the shared Intel log (see README)")
    frames = log_frames(read_log(log_path), read_tum(ref_path))
    return frames[0], frames, reference_map(frames)


def run_mcl_bench(
    sizes: list[tuple[int, int]],
    models: list[str],
    *,
    scans: int,
    seed: int,
    raycast_method: str = "edt",
    theta_bins: int | None = None,
    refine: str = "off",
) -> dict[str, Any]:
    """Time full updates for every (particles, beams) size and sensor model.

    Args:
        sizes: ``(particles, beams)`` pairs.
        models: Sensor models (``likelihood_field``, ``risf``, ``risf_asf``).
        scans: Timed updates per case (consecutive scans of the log).
        seed: Seed of the filter's generator.
        raycast_method: Ray caster of the RISF models (``edt`` or ``lut``).
        theta_bins: Lookup-table headings per turn (``lut`` only; None: the budget's most).
        refine: Estimate refinement of every update (``off`` or ``agreement``, the
            ``refine: method:`` option; timed inside the update).

    Returns:
        The results: one row per case with the per-update statistics in milliseconds.
    """
    from smartloc.hookspecs import SetupContext
    from smartloc.se2 import Pose2D, between
    from smartloc_mcl import MclOptions, MonteCarloLocalizer

    first, frames, grid = _intel()
    rows: list[dict[str, Any]] = []
    for model in models:
        for n, beams in sizes:
            assert first.truth is not None
            options = MclOptions(
                sensor_model=model,
                tracking_samples=n,
                global_samples=n,
                beams=beams,
                resample_threshold=1.0,
                initial_pose=tuple(first.truth),
                raycast_method="edt" if model == "likelihood_field" else raycast_method,
                raycast_theta_bins=theta_bins,
                raycast_lut_max_range=30.0 if raycast_method == "lut" else None,
                refine={"method": refine},
            )
            t_build = time.perf_counter()
            mcl = MonteCarloLocalizer(
                options, SetupContext(rng=np.random.default_rng(seed), world_map=grid)
            )
            build_s = time.perf_counter() - t_build
            samples: list[float] = []
            prev = frames[0].odometry
            for k, frame in enumerate(frames[: scans + 1]):
                motion = Pose2D.from_array(between(np.asarray(prev), np.asarray(frame.odometry)))
                prev = frame.odometry
                t0 = time.perf_counter()
                mcl.predict(motion, frame)
                mcl.update(frame.scan, grid)
                dt = time.perf_counter() - t0
                if k > 0:  # the first call compiles the kernels
                    samples.append(dt)
            stats = stats_from_samples(samples)
            median_ms = float(np.median(samples)) * 1e3
            bar = BARS_MS.get((n, beams)) if model == "likelihood_field" else None
            rows.append(
                {
                    "sensor_model": model,
                    "refine": refine,
                    "raycast_method": options.raycast_method,
                    "setup_s": round(build_s, 3),
                    "particles": n,
                    "beams": beams,
                    "median_ms": round(median_ms, 3),
                    "p95_ms": round(float(np.percentile(samples, 95)) * 1e3, 3),
                    "min_ms": round(float(np.min(samples)) * 1e3, 3),
                    "updates": len(samples),
                    "mean_ms": round(stats.mean_us / 1e3, 3),
                    "bar_ms": bar,
                    "passed": None if bar is None else median_ms <= bar,
                }
            )
    return {"cases": rows, "map": grid.describe()}


@click.command("mcl")
@click.option(
    "--size",
    "sizes",
    multiple=True,
    default=("2000x60", "10000x180"),
    show_default=True,
    help="PARTICLESxBEAMS (repeatable).",
)
@click.option(
    "--model",
    "models",
    multiple=True,
    type=click.Choice(["likelihood_field", "risf", "risf_asf"]),
    default=("likelihood_field", "risf"),
    show_default=True,
    help="Sensor models to time (repeatable).",
)
@click.option(
    "--raycast-method",
    type=click.Choice(["edt", "lut"]),
    default="edt",
    show_default=True,
    help="Ray caster of the RISF models (lut: a table built at set-up, timed as setup_s).",
)
@click.option("--theta-bins", type=click.IntRange(min=8, max=8192), help="lut headings/turn.")
@click.option("--scans", type=click.IntRange(min=5), default=60, show_default=True)
@click.option(
    "--refine",
    type=click.Choice(["off", "agreement"]),
    default="off",
    show_default=True,
    help="Estimate refinement in every update (the mcl refine: method: option).",
)
@seed_option()
@format_option
def command(
    sizes: tuple[str, ...],
    models: tuple[str, ...],
    raycast_method: str,
    theta_bins: int | None,
    scans: int,
    refine: str,
    seed: int,
    fmt: str,
) -> None:
    """Time one full MCL update (predict + weight + resample) on the Intel log, one core.

    Exits 1 when a bar (likelihood field: 2000x60 <= 4 ms, 10000x180 <= 40 ms median) fails.

    \b
    Example:
      smartloc bench mcl --format json > mcl.json
      smartloc bench mcl --size 5000x90 --model likelihood_field
      smartloc bench mcl --model risf --raycast-method lut --theta-bins 180
      smartloc bench mcl --model likelihood_field --refine agreement
    """
    parsed: list[tuple[int, int]] = []
    for s in sizes:
        try:
            n, b = (int(v) for v in s.lower().split("x"))
        except ValueError:
            raise click.BadParameter(
                f"expected PARTICLESxBEAMS, got {s!r}", param_hint="--size"
            ) from None
        if n < 10 or b < 4:
            raise click.BadParameter(f"{s}: at least 10 particles and 4 beams", param_hint="--size")
        parsed.append((n, b))
    results = run_mcl_bench(
        parsed,
        list(models),
        scans=scans,
        seed=seed,
        raycast_method=raycast_method,
        theta_bins=theta_bins,
        refine=refine,
    )
    envelope = result_envelope(
        "mcl",
        results,
        params={
            "sizes": list(sizes),
            "models": list(models),
            "raycast_method": raycast_method,
            "theta_bins": theta_bins,
            "scans": scans,
            "refine": refine,
            "seed": seed,
        },
        notes=[
            "full update = predict + weight + resample (forced) + reliability at the estimate",
            "bars apply to the likelihood field (the default sensor model)",
            "single thread; figures measured on a shared machine are noisy",
        ],
    )
    failed = any(r["passed"] is False for r in results["cases"])
    if fmt == "json":
        emit_json(envelope)
    else:
        console = out_console()
        for r in results["cases"]:
            verdict = (
                ""
                if r["bar_ms"] is None
                else (f"  (bar {r['bar_ms']:g} ms: {'ok' if r['passed'] else 'FAILED'})")
            )
            console.print(
                f"{r['sensor_model']:>16} {r['particles']:>6} x {r['beams']:<4} median "
                f"{r['median_ms']:.2f} ms, p95 {r['p95_ms']:.2f} ms{verdict}"
            )
    if failed:
        raise SystemExit(EXIT_CHECK_FAILED)
