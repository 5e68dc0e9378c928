"""``smartloc bench sim``: how many laser scans per second the simulator produces.

Three figures on a bundled world (default: the exhibition hall with 20 people, 181-beam
laser):

- **full** — the whole simulator as ``smartloc sim`` runs it (people walking, robot exploring,
  odometry noise, laser at its rate *and* the 16-sonar ring at 24 Hz): laser scans produced per
  wall-clock second. This is the bar: at least 200 scans/s.
- **laser_only** — the same with the sonar ring switched off.
- **raycast** — the laser ray casting alone (181 beams against walls, arcs, obstacles and the
  people), scans per second.
- **sonar_ring** — one reading of the 16-sonar ring (5 rays a cone), microseconds, for the
  default even ring at the robot's centre and for a Pioneer 3-DX's ring (each sonar at its own
  mounting point, cast in one call for all mounts).

Single thread (the numba kernels are not parallel). Results are measured on whatever load the
machine has; the envelope records the load average.
"""

from __future__ import annotations

import time
from typing import Any

import click
import numpy as np

from smartloc.bench._options import seed_option
from smartloc.bench._timing import measure, result_envelope
from smartloc.cli._common import EXIT_CHECK_FAILED, emit_json, format_option, out_console

__all__ = ["BAR_SCANS_PER_S", "command", "run_sim_bench"]

#: The issue's bar: laser scans (181 beams) per second with 20 people.
BAR_SCANS_PER_S = 200.0

#: A Pioneer 3-DX's sonar ring (ARIA's ``p3dx`` mounts: x, y in mm, heading in degrees), as
#: docs/simulator.md lists it: 16 sonars at 16 different mounting points.
PIONEER_P3DX_MM_DEG = (
    (69, 136, 90), (114, 119, 50), (148, 78, 30), (166, 27, 10),
    (166, -27, -10), (148, -78, -30), (114, -119, -50), (69, -136, -90),
    (-157, -136, -90), (-203, -119, -130), (-237, -78, -150), (-255, -27, -170),
    (-255, 27, 170), (-237, 78, 150), (-203, 119, 130), (-157, 136, 90),
)  # fmt: skip


def _scans_per_second(sim: Any, scans: int) -> dict[str, float]:
    start_scans, start_frames = sim.scans, sim.frame_count
    t0 = time.perf_counter()
    while sim.scans - start_scans < scans:
        sim.step()
    elapsed = time.perf_counter() - t0
    done = sim.scans - start_scans
    return {
        "scans": done,
        "frames": sim.frame_count - start_frames,
        "seconds": round(elapsed, 4),
        "scans_per_s": round(done / elapsed, 1),
        "frames_per_s": round((sim.frame_count - start_frames) / elapsed, 1),
        "simulated_s": round(sim.time, 3),
    }


def run_sim_bench(world_name: str, people: int, scans: int, seed: int) -> dict[str, Any]:
    """Run the three measurements and wrap them in the benchmark envelope.

    Args:
        world_name: A bundled world or a world file.
        people: Number of people.
        scans: Laser scans to produce per measurement.
        seed: The simulation seed.

    Returns:
        The JSON-ready result (``results.bar`` says whether the bar holds).
    """
    from smartloc.sim.sensors import (
        SonarMount,
        SonarOptions,
        laser_angles,
        simulate_laser,
        simulate_sonar,
    )
    from smartloc.sim.simulator import SimOptions, Simulator
    from smartloc.sim.world import load_world

    world = load_world(world_name)
    full = Simulator(world, SimOptions(), seed=seed, people=people)
    for _ in range(20):  # compile the kernels, settle the people
        full.step()
    r_full = _scans_per_second(full, scans)
    no_sonar = SimOptions(sonar=SonarOptions(enabled=False))
    laser_only = Simulator(world, no_sonar, seed=seed, people=people)
    for _ in range(20):
        laser_only.step()
    r_laser = _scans_per_second(laser_only, scans)
    opts = full.options.laser
    angles = laser_angles(opts)
    discs = full.crowd.discs()
    rng = np.random.default_rng(seed)
    pose = full.robot.pose
    cast = measure(
        lambda: simulate_laser(opts, pose, world.shapes, discs, rng, angles),
        repeat=7,
        number=max(1, scans // 7),
    )
    raycast = {
        "median_us_per_scan": cast.to_dict()["median_us"],
        "scans_per_s": round(1e6 / cast.median_us, 1),
    }
    pioneer = SonarOptions(
        mounts=tuple(
            SonarMount(x_m=x / 1000, y_m=y / 1000, theta_deg=d) for x, y, d in PIONEER_P3DX_MM_DEG
        )
    )
    sonar_ring: dict[str, Any] = {}
    for ring, sonar in (("even", SonarOptions()), ("pioneer", pioneer)):
        mounts = sonar.mount_poses()

        def reading(sonar: SonarOptions = sonar, mounts: Any = mounts) -> object:
            return simulate_sonar(sonar, pose, world.shapes, discs, rng, mounts)

        timed = measure(reading, repeat=7, number=max(1, scans // 7))
        sonar_ring[ring] = {
            "sonars": int(mounts.shape[0]),
            "mount_points": int(np.unique(mounts[:, :2], axis=0).shape[0]),
            "rays": int(mounts.shape[0] * sonar.rays_per_cone),
            "median_us_per_reading": timed.to_dict()["median_us"],
        }
    measured = r_full["scans_per_s"]
    results = {
        "world": world.name,
        "people": people,
        "beams": opts.beams,
        "laser_rate_hz": opts.rate_hz,
        "sonar_rate_hz": full.options.sonar.rate_hz,
        "shapes": {
            "segments": len(world.shapes.segments),
            "arcs": len(world.shapes.arcs),
            "discs": len(world.shapes.discs),
        },
        "full": r_full,
        "laser_only": r_laser,
        "raycast": raycast,
        "sonar_ring": sonar_ring,
        "bar": {"measured": measured, "bar": BAR_SCANS_PER_S, "ok": measured >= BAR_SCANS_PER_S},
    }
    return result_envelope(
        "sim",
        results,
        params={"world": world_name, "people": people, "scans": scans, "seed": seed},
        notes=[
            "full = people + robot + odometry + laser + 16-sonar ring at 24 Hz, one thread",
            "bar: at least 200 laser scans (181 beams) per second with 20 people (full)",
        ],
    )


@click.command()
@click.option("--world", "world_name", default="exhibition_hall", show_default=True,
              help="Bundled world or world file.")  # fmt: skip
@click.option("--people", type=click.IntRange(min=0), default=20, show_default=True)
@click.option("--scans", type=click.IntRange(min=10), default=1000, show_default=True,
              help="Laser scans per measurement.")  # fmt: skip
@seed_option()
@format_option
@click.pass_context
def command(
    ctx: click.Context, world_name: str, people: int, scans: int, seed: int, fmt: str
) -> None:
    """Laser scans per second of the simulator (exit 1 when below the 200 scans/s bar).

    \b
    Examples:
      smartloc bench sim
      smartloc bench sim --people 30 --scans 3000 --format json > sim.json
    """
    result = run_sim_bench(world_name, people, scans, seed)
    r = result["results"]
    if fmt == "json":
        emit_json(result)
    else:
        console = out_console()
        console.print(
            f"{r['world']}, {r['people']} people, {r['beams']} beams: full simulator "
            f"{r['full']['scans_per_s']:.0f} scans/s ({r['full']['frames_per_s']:.0f} frames/s), "
            f"laser only {r['laser_only']['scans_per_s']:.0f} scans/s, ray casting alone "
            f"{r['raycast']['scans_per_s']:.0f} scans/s; one sonar ring reading "
            f"{r['sonar_ring']['even']['median_us_per_reading']:.0f} µs (even ring), "
            f"{r['sonar_ring']['pioneer']['median_us_per_reading']:.0f} µs (Pioneer ring)"
        )
        bar = r["bar"]
        mark = "[green]ok[/]" if bar["ok"] else "[red]FAIL[/]"
        console.print(f"bar: {bar['measured']:.0f} >= {bar['bar']:.0f} scans/s {mark}", markup=True)
    if not r["bar"]["ok"]:
        ctx.exit(EXIT_CHECK_FAILED)
