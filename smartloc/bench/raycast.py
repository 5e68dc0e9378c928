"""``smartloc bench raycast``: ray queries per second of every ray caster on one map.

Two query sets, both seeded: *particle-like* (a cloud of poses within a metre of a random free
point, headings within about ±10°, as an MCL filter asks) and *uniform* (poses uniformly spread
over the map's free cells, any heading). Every method answers the same queries in the same run;
the lookup table's memory, heading bins and build time are reported beside its speed, and its
error against the exact method is measured on the uniform set. Single thread: the numba
kernels are compiled with ``parallel=False``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import click
import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field

from smartloc.bench._options import repeat_option, seed_option
from smartloc.bench._timing import TimingStats, measure, result_envelope, stats_from_samples
from smartloc.cli._common import EXIT_CHECK_FAILED, emit_json, format_option, out_console
from smartloc.errors import UserError
from smartloc.maps.grid import OccupancyGrid

__all__ = ["RaycastBenchOptions", "command", "default_map_path", "run_raycast_bench"]

#: The map RangeLibc benchmarked, relative to the folder holding the checkout.
DEFAULT_MAP = Path("shared") / "data" / "maps" / "basement_hallways_5cm.png"

#: Bars of the issue, queries per second on one core.
BAR_PARTICLE_QPS = 50e6
BAR_UNIFORM_QPS = 20e6
BAR_BUILD_S = 60.0


def default_map_path() -> Path:
    """``../shared/data/maps/basement_hallways_5cm.png`` beside the checkout."""
    return Path(__file__).resolve().parents[2].parent / DEFAULT_MAP


class RaycastBenchOptions(BaseModel):
    """What ``smartloc bench raycast`` measures."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    resolution: float = Field(0.05, gt=0, description="Metres per pixel of an image map.")
    particles: int = Field(2000, ge=1, description="Poses of the particle-like set.")
    cloud_radius: float = Field(1.0, gt=0, description="Radius of the particle cloud, metres.")
    uniform_poses: int = Field(20000, ge=1, description="Poses of the uniform set.")
    beams: int = Field(60, ge=1, description="Beams per pose.")
    fov_deg: float = Field(360.0, gt=0, le=360, description="Field of view of the beams, degrees.")
    max_range: float = Field(30.0, gt=0, description="Sensor maximum range, metres.")
    theta_bins: int | None = Field(
        None, ge=8, description="Lookup-table headings per turn (None: most within the budget)."
    )
    max_memory_mb: float = Field(512.0, gt=0, description="Lookup-table memory budget, MiB.")
    repeat: int = Field(7, ge=1, description="Timed samples per method and set.")
    seed: int = Field(0, description="Seed of the query sets.")


def _load(path: Path, resolution: float) -> OccupancyGrid:
    from smartloc.maps.formats import load_map

    return load_map(path, resolution=resolution)


def _measure_cpu(func: Callable[[], object], *, repeat: int, number: int) -> TimingStats:
    """Like :func:`measure`, in CPU time of this thread (the kernels run in it, one core)."""
    func()
    samples = []
    for _ in range(repeat):
        t0 = time.thread_time_ns()
        for _ in range(number):
            func()
        samples.append((time.thread_time_ns() - t0) * 1e-9 / number)
    return stats_from_samples(samples, number=number)


def _query_sets(
    grid: OccupancyGrid, o: RaycastBenchOptions, rng: np.random.Generator
) -> dict[str, npt.NDArray[np.float64]]:
    free = np.argwhere(grid.free)
    if len(free) == 0:
        raise UserError("the map has no free cell to put poses in")
    centre_cell = free[rng.integers(len(free))]
    centre = grid.cell_to_world(centre_cell)
    r = o.cloud_radius * np.sqrt(rng.random(o.particles))
    phi = rng.uniform(-math.pi, math.pi, o.particles)
    heading0 = rng.uniform(-math.pi, math.pi)
    particle = np.column_stack(
        [
            centre[0] + r * np.cos(phi),
            centre[1] + r * np.sin(phi),
            heading0 + rng.normal(0.0, math.radians(10.0), o.particles),
        ]
    )
    cells = free[rng.integers(0, len(free), o.uniform_poses)]
    xy = grid.cell_to_world(cells) + rng.uniform(-0.5, 0.5, (o.uniform_poses, 2)) * grid.resolution
    uniform = np.column_stack([xy, rng.uniform(-math.pi, math.pi, o.uniform_poses)])
    return {"particle": particle, "uniform": uniform}


def run_raycast_bench(map_path: Path, options: RaycastBenchOptions) -> dict[str, Any]:
    """Run the benchmark and return its JSON envelope.

    Args:
        map_path: An image map, a ROS map YAML or a wean.dat file.
        options: Sizes, table budget, repeats and seed.

    Returns:
        The result envelope (see ``docs/benchmarks.md``); ``results.bars`` says whether each
        bar of the issue was met.
    """
    from smartloc.maps.raycast import LutRayCaster, Method, RayCastOptions, make_raycaster

    grid = _load(map_path, options.resolution)
    rng = np.random.default_rng(options.seed)
    sets = _query_sets(grid, options, rng)
    fov = math.radians(options.fov_deg)
    if options.fov_deg >= 360.0:
        angles = -math.pi + fov * np.arange(options.beams) / options.beams
    else:
        angles = np.linspace(-fov / 2, fov / 2, options.beams)
    rc_opts = RayCastOptions(theta_bins=options.theta_bins, max_memory_mb=options.max_memory_mb)
    methods: dict[str, Any] = {}
    exact_uniform: npt.NDArray[np.float32] | None = None
    # Load (or compile) the kernels first so that build times are the builds alone.
    tiny = OccupancyGrid.from_masks(np.eye(4, dtype=bool), 1.0)
    for warm in ("exact", "edt", "lut"):
        make_raycaster(tiny, warm).ranges([[0.5, 1.5, 0.0]], angles, 2.0)
    order: tuple[Method, ...] = ("exact", "edt", "lut")
    for method in order:
        cpu0 = time.thread_time()
        caster = make_raycaster(grid, method, rc_opts)
        build_cpu = time.thread_time() - cpu0
        entry: dict[str, Any] = {
            "build_s": round(caster.build_seconds, 3),
            "build_cpu_s": round(build_cpu, 3),
            "memory_mb": round(caster.memory_bytes / 2**20, 2),
        }
        if isinstance(caster, LutRayCaster):
            entry["table_mb"] = round(caster.table_bytes / 2**20, 2)
            entry["theta_bins"] = caster.theta_bins
            entry["bin_width_deg"] = round(360.0 / caster.theta_bins, 4)
        for name, poses in sets.items():
            n_queries = poses.shape[0] * angles.shape[0]
            number = max(1, int(2e6 // n_queries)) if method == "lut" else 1
            call = partial(caster.ranges, poses, angles, options.max_range)
            wall = measure(call, repeat=options.repeat, number=number)
            cpu = _measure_cpu(call, repeat=options.repeat, number=number)
            entry[name] = {
                "queries": n_queries,
                "queries_per_cpu_s": round(n_queries / (cpu.median_us * 1e-6)),
                "queries_per_s": round(n_queries / (wall.median_us * 1e-6)),
                "best_queries_per_s": round(n_queries / (wall.min_us * 1e-6)),
                "timing_us": wall.to_dict(),
                "cpu_timing_us": cpu.to_dict(),
            }
        got = caster.ranges(sets["uniform"], angles, options.max_range)
        if method == "exact":
            exact_uniform = got
        elif exact_uniform is not None:
            err = np.abs(got.astype(np.float64) - exact_uniform) / grid.resolution
            entry["error_vs_exact_cells"] = {
                "median": round(float(np.median(err)), 4),
                "p90": round(float(np.percentile(err, 90)), 4),
                "p99": round(float(np.percentile(err, 99)), 4),
                "max": round(float(err.max()), 4),
                "within_1_cell": round(float(np.mean(err <= 1.0)), 4),
            }
        methods[method] = entry
        del caster
    lut = methods["lut"]
    bars = {
        "lut_particle_qps_min": BAR_PARTICLE_QPS,
        "lut_particle_ok": lut["particle"]["queries_per_cpu_s"] >= BAR_PARTICLE_QPS,
        "lut_uniform_qps_min": BAR_UNIFORM_QPS,
        "lut_uniform_ok": lut["uniform"]["queries_per_cpu_s"] >= BAR_UNIFORM_QPS,
        "lut_build_s_max": BAR_BUILD_S,
        "lut_build_ok": lut["build_cpu_s"] <= BAR_BUILD_S,
        "lut_median_error_ok": lut["error_vs_exact_cells"]["median"] <= 1.0,
    }
    params = options.model_dump()
    params.update(
        {
            "map": map_path.name,
            "map_cells": list(grid.shape),
            "free_cells": int(grid.free.sum()),
            "threads": 1,
            "unknown_is_occupied": True,
        }
    )
    return result_envelope(
        "raycast",
        {"methods": methods, "bars": bars},
        params=params,
        notes=[
            "single thread: numba kernels with parallel=False",
            "queries_per_cpu_s = rays per second of the thread's CPU time (median sample): the "
            "one-core throughput, what the bars judge; queries_per_s = the same by wall clock, "
            "lower when the machine is loaded (see machine.load_average)",
            "particle: poses within cloud_radius of one free point, headings N(h0, 10 deg); "
            "uniform: poses uniform over the free cells, any heading",
            "RangeLibc's best single-thread CPU figure: 4.85 M queries/s (lookup table, "
            "Jetson TX1)",
        ],
    )


@click.command("raycast")
@click.option(
    "--map",
    "map_path",
    type=click.Path(path_type=Path),
    default=None,
    help="Map to cast in (image, ROS YAML or wean.dat) [default: "
    "../shared/data/maps/basement_hallways_5cm.png].",
)
@click.option("--resolution", type=float, default=0.05, show_default=True, help="m/pixel.")
@click.option("--particles", type=int, default=2000, show_default=True)
@click.option("--uniform-poses", type=int, default=20000, show_default=True)
@click.option("--beams", type=int, default=60, show_default=True)
@click.option("--fov-deg", type=float, default=360.0, show_default=True)
@click.option("--max-range", type=float, default=30.0, show_default=True, help="Metres.")
@click.option("--theta-bins", type=int, default=None, help="Table headings per turn.")
@click.option("--max-memory-mb", type=float, default=512.0, show_default=True)
@repeat_option(7)
@seed_option()
@format_option
def command(
    map_path: Path | None,
    resolution: float,
    particles: int,
    uniform_poses: int,
    beams: int,
    fov_deg: float,
    max_range: float,
    theta_bins: int | None,
    max_memory_mb: float,
    repeat: int,
    seed: int,
    fmt: str,
) -> None:
    """Ray queries per second of the exact, EDT and lookup-table ray casters (one core).

    Exits 1 when the lookup table misses a bar (50 M particle-like queries/s, 20 M uniform
    queries/s, build within 60 s, median error at most one cell).

    \b
    Example:
      smartloc bench raycast --format json > raycast.json
      smartloc bench raycast --map ../shared/data/maps/basement_fixed.png --theta-bins 180
    """
    from pydantic import ValidationError

    path = map_path or default_map_path()
    if not path.exists():
        raise UserError(f"map {path} not found; pass --map")
    try:
        options = RaycastBenchOptions(
            resolution=resolution,
            particles=particles,
            uniform_poses=uniform_poses,
            beams=beams,
            fov_deg=fov_deg,
            max_range=max_range,
            theta_bins=theta_bins,
            max_memory_mb=max_memory_mb,
            repeat=repeat,
            seed=seed,
        )
    except ValidationError as exc:
        first = exc.errors()[0]
        raise UserError(f"--{str(first['loc'][0]).replace('_', '-')}: {first['msg']}") from None
    try:
        result = run_raycast_bench(path, options)
    except ValueError as exc:
        raise UserError(str(exc)) from None
    bars = result["results"]["bars"]
    ok = all(v for k, v in bars.items() if k.endswith("_ok"))
    if fmt == "json":
        emit_json(result)
    else:
        _print_table(result)
    if not ok:
        raise SystemExit(EXIT_CHECK_FAILED)


def _print_table(result: dict[str, Any]) -> None:
    from rich.table import Table

    p = result["params"]
    table = Table(
        title=f"ray casting on {p['map']} ({p['map_cells'][1]}x{p['map_cells'][0]} cells, "
        f"{p['free_cells']} free), {p['beams']} beams, one thread"
    )
    for col in (
        "method",
        "particle M/s cpu (wall)",
        "uniform M/s cpu (wall)",
        "build s cpu (wall)",
        "memory MiB",
        "error vs exact",
    ):
        table.add_column(col, justify="left" if col == "method" else "right")
    for name, m in result["results"]["methods"].items():
        err = m.get("error_vs_exact_cells")
        err_text = f"median {err['median']:.2f} / p99 {err['p99']:.1f} cells" if err else "-"
        label = name + (f" ({m['theta_bins']} bins)" if "theta_bins" in m else "")
        table.add_row(
            label,
            f"{m['particle']['queries_per_cpu_s'] / 1e6:.1f} "
            f"({m['particle']['queries_per_s'] / 1e6:.1f})",
            f"{m['uniform']['queries_per_cpu_s'] / 1e6:.1f} "
            f"({m['uniform']['queries_per_s'] / 1e6:.1f})",
            f"{m['build_cpu_s']:.2f} ({m['build_s']:.2f})",
            f"{m['memory_mb']:.1f}",
            err_text,
        )
    console = out_console()
    console.print(table)
    bars = result["results"]["bars"]
    for key, value in bars.items():
        if key.endswith("_ok"):
            console.print(f"{key}: {'[green]ok[/]' if value else '[red]FAILED[/]'}")
    console.print(f"load average: {result['machine']['load_average']}")
