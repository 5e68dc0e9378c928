"""``smartloc bench lem``: LEM global localization against the ICP baseline (seed 000, Fig. 10).

Random trials on a bundled world: a start pose uniform over the free space (at least the robot
radius plus 0.1 m from any wall), a uniform heading, the robot driving an arc (``v``, ``±ω``)
for the window while the 16-sonar ring reads at 24 Hz with noisy odometry (the simulator's
even ring at the centre, or any ring: ``TrialOptions.sonar_mounts``, ``--sonar-mounts``). The
truth is the
subdivision holding the final pose. Each trial is matched by LEM (the most probable
subdivision of one step, uniform prior) and by point-to-point ICP against every subdivision's
reference scan, on the *same* readings, for a sweep of measurement counts (how many ring
readings of the window are used, evenly spread). Success = the truth is the top subdivision.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import click
import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field
from rich.table import Table

from smartloc.bench._options import seed_option
from smartloc.cli._common import EXIT_CHECK_FAILED, emit_json, format_option, out_console
from smartloc.sim.sensors import SonarMount, SonarOptions

__all__ = [
    "BAR_STEP_MS",
    "BAR_TOP1",
    "Trial",
    "TrialOptions",
    "command",
    "lemset_for_world",
    "make_trials",
    "plot_sweeps",
    "read_sonar_ring",
    "run_lem_bench",
    "trial_points",
    "world_geometry",
]

FloatArray = npt.NDArray[np.float64]


class TrialOptions(BaseModel):
    """How random trials are drawn [G]."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    window_s: float = Field(2.0, gt=0, le=10, description="Accumulation window, seconds.")
    speed_mps: float = Field(0.2, ge=0, description="Forward speed during the window, m/s.")
    turn_rate_rad_s: float = Field(0.5, ge=0, description="Turn rate (random sign), rad/s.")
    margin_m: float = Field(0.1, ge=0, description="Extra clearance beyond the robot radius, m.")
    sonar_mounts: tuple[SonarMount, ...] | None = Field(
        None,
        description=(
            "The trials' sonar ring: each sonar's {x_m, y_m, theta_deg} on the robot (as the"
            " simulator's sonar.mounts); none: the simulator's even 16-ring at the centre."
        ),
    )

    def sonar(self) -> SonarOptions:
        """The simulated sonar ring of the trials."""
        if self.sonar_mounts is None:
            return SonarOptions()
        return SonarOptions(mounts=self.sonar_mounts)


@dataclass(frozen=True, eq=False)
class Trial:
    """One random trial.

    Attributes:
        pose: True final pose ``(x, y, theta)`` in the map.
        truth: Index of the subdivision holding it.
        readings: ``(ranges (S,), odometry pose (3,))`` per ring reading, oldest first.
        mounts: ``(S, 3)`` the ring's mounting poses (``x, y`` m, heading rad, robot frame).
    """

    pose: FloatArray
    truth: int
    readings: tuple[tuple[FloatArray, FloatArray], ...]
    mounts: FloatArray = field(default_factory=lambda: SonarOptions().mount_poses())


def world_geometry(world: Any) -> Any:
    """The :class:`~smartloc_lem.lemset.MapGeometry` of a simulated world (what LEM reads)."""
    from smartloc_lem.lemset import MapGeometry

    return MapGeometry(
        name=world.name,
        segments=world.shapes.segments,
        cells=tuple((c.id, c.polygon) for c in world.cells),
        solids=world.solid_polygons,
        discs=world.shapes.discs,
    )


def lemset_for_world(world: Any, seed: int = 0, options: Any = None) -> Any:
    """Build the LEM set of a simulated world (its walls, obstacles and subdivisions).

    This always builds; :func:`smartloc_lem.cache.cached_lemset` reuses a cached build.
    """
    from smartloc_lem.lemset import LemOptions, build_lemset

    geometry = world_geometry(world)
    return build_lemset(geometry, options or LemOptions(), np.random.default_rng(seed))


def make_trials(
    world: Any, count: int, rng: np.random.Generator, options: TrialOptions
) -> list[Trial]:
    """Draw ``count`` random trials (see the module text)."""
    from smartloc.se2 import Pose2D
    from smartloc.sim.geometry import point_in_polygon
    from smartloc.sim.robot import Odometry, OdometryNoise, arc_motion
    from smartloc.sim.sensors import simulate_sonar

    sonar = options.sonar()
    mounts = sonar.mount_poses()
    dt = 1.0 / sonar.rate_hz
    steps = max(1, round(options.window_s * sonar.rate_hz))
    radius = world.model.robot.radius_m + options.margin_m
    xmin, ymin, xmax, ymax = world.bounds
    polys = [c.polygon for c in world.cells]
    none = np.zeros((0, 3))
    out: list[Trial] = []
    while len(out) < count:
        x, y = xmin + (xmax - xmin) * rng.random(), ymin + (ymax - ymin) * rng.random()
        if world.clearance_at(x, y) < radius:
            continue
        if not any(point_in_polygon([[x, y]], p)[0] for p in polys):
            continue
        omega = options.turn_rate_rad_s * (1.0 if rng.random() < 0.5 else -1.0)
        pose = Pose2D(x, y, float(rng.uniform(-math.pi, math.pi)))
        odom = Odometry(OdometryNoise(), np.random.default_rng(rng.integers(2**63)))
        readings = []
        ok = True
        for _ in range(steps):
            ranges = simulate_sonar(sonar, pose, world.shapes, none, rng, mounts)
            readings.append((ranges, odom.pose.as_array()))
            nxt = arc_motion(pose, options.speed_mps, omega, dt)
            if world.clearance_at(nxt.x, nxt.y) < radius:
                ok = False
                break
            odom.update(pose, nxt)
            pose = nxt
        if not ok:
            continue
        # the last reading is taken at the final pose
        last = simulate_sonar(sonar, pose, world.shapes, none, rng, mounts)
        readings[-1] = (last, odom.pose.as_array())
        inside = [j for j, p in enumerate(polys) if point_in_polygon([[pose.x, pose.y]], p)[0]]
        if len(inside) != 1:
            continue
        out.append(Trial(pose.as_array(), inside[0], tuple(readings), mounts))
    return out


def trial_points(trial: Trial, readings: int) -> tuple[FloatArray, FloatArray]:
    """Points of ``readings`` ring readings of the trial (evenly spread, the last one always).

    Each return is placed as the ``lem`` localizer places it (``SonarReading.points``): its
    sonar's mounting pose composed with the range, carried by the reading's odometry into the
    frame of the last reading.
    """
    from smartloc.io.records import SonarReading
    from smartloc.se2 import between, transform_points

    max_range = SonarOptions().max_range_m
    n = len(trial.readings)
    k = max(1, min(readings, n))
    pick = np.unique(np.round(np.linspace(n - 1, 0, k)).astype(int))[::-1]
    chosen = [trial.readings[i] for i in sorted(pick)]
    last = np.asarray(chosen[-1][1], dtype=np.float64)
    pts: list[FloatArray] = []
    rng: list[FloatArray] = []
    for ranges, pose in chosen:
        local, r = SonarReading(0.0, ranges, trial.mounts, max_range).points()
        pts.append(transform_points(between(last, np.asarray(pose, dtype=np.float64)), local))
        rng.append(r)
    return np.vstack(pts), np.concatenate(rng)


def read_sonar_ring(path: str | Path) -> tuple[SonarMount, ...] | None:
    """The sonar ring of a simulator options file (``smartloc sim --options``).

    Its ``sonar:`` block gives the ring (``mounts``, or an even ring of ``count`` at
    ``ring_radius_m``); every other key keeps its default. A file holding only
    ``sonar: {mounts: [...]}`` is such a file.

    Returns:
        The mounts; ``None`` for the even ring at the robot's centre (the default templates'
        ring, whatever its count).

    Raises:
        ConfigError: The file is not a valid simulator options file (file, line, key).
    """
    from smartloc.sim.simulator import SimOptions
    from smartloc.yamlfile import load_model

    sonar = load_model(SimOptions, Path(path), filename=str(path)).sonar
    if sonar.mounts is not None:
        return sonar.mounts
    if sonar.ring_radius_m == 0.0:
        return None
    return tuple(
        SonarMount(x_m=float(x), y_m=float(y), theta_deg=math.degrees(float(t)))
        for x, y, t in sonar.mount_poses()
    )


#: The issue's bars.
BAR_TOP1 = 0.90
BAR_STEP_MS = 50.0
#: Ring readings used in the sweep (x16 sonar measurements): sparse to dense.
DEFAULT_READINGS = (1, 2, 4, 8, 16, 48)


def _sweep(
    world_name: str,
    trials: int,
    readings: tuple[int, ...],
    seed: int,
    options: Any = None,
    trial_options: TrialOptions | None = None,
    icp: bool = True,
) -> dict[str, Any]:
    from scipy.spatial import cKDTree

    from smartloc.sim.world import load_world
    from smartloc_lem.icp import icp_localize
    from smartloc_lem.match import match

    world = load_world(world_name)
    lemset = lemset_for_world(world, seed, options)
    trees = [cKDTree(s if len(s) else np.zeros((1, 2))) for s in lemset.reference_scans]
    rng = np.random.default_rng(seed)
    drawn = make_trials(world, trials, rng, trial_options or TrialOptions())
    rows = []
    for k in readings:
        lem_ok = icp_ok = 0
        lem_s = icp_s = 0.0
        npts = 0
        for tr in drawn:
            pts, rr = trial_points(tr, k)
            npts += len(pts)
            t0 = time.thread_time()
            m = match(lemset, pts, rr)
            t1 = time.thread_time()
            if icp:
                icp_ok += int(icp_localize(lemset, pts, trees=trees).best == tr.truth)
            t2 = time.thread_time()
            lem_ok += int(m.best == tr.truth)
            lem_s += t1 - t0
            icp_s += t2 - t1
        rows.append(
            {
                "ring_readings": k,
                "measurements": len(drawn[0].mounts) * k if drawn else 16 * k,
                "mean_points": round(npts / len(drawn), 1),
                "lem_success": round(lem_ok / len(drawn), 4),
                "icp_success": round(icp_ok / len(drawn), 4) if icp else None,
                "lem_cpu_ms_per_trial": round(1e3 * lem_s / len(drawn), 2),
                "icp_cpu_ms_per_trial": round(1e3 * icp_s / len(drawn), 2) if icp else None,
            }
        )
    return {
        "world": world.name,
        "subdivisions": len(lemset),
        "trials": len(drawn),
        "sweep": rows,
    }


def _bar_run(
    trials: int, seed: int, options: Any = None, trial_options: TrialOptions | None = None
) -> dict[str, Any]:
    from smartloc.sim.world import load_world
    from smartloc_lem.match import match

    world = load_world("office_floor")
    b0 = time.thread_time()
    lemset = lemset_for_world(world, seed, options)
    build_s = time.thread_time() - b0
    topts = trial_options or TrialOptions()
    drawn = make_trials(world, trials, np.random.default_rng(seed + 1), topts)
    top1 = top3 = largest = 0
    biggest = int(np.argmax([c.area for c in world.cells]))
    cpu: list[float] = []
    last = None
    for tr in drawn:
        pts, rr = trial_points(tr, 48)
        t0 = time.thread_time()
        m = match(lemset, pts, rr)
        cpu.append(time.thread_time() - t0)
        top1 += int(m.best == tr.truth)
        top3 += int(tr.truth in np.argsort(-m.single)[:3])
        largest += int(tr.truth == biggest)
        last = (pts, rr)
    assert last is not None
    rate = top1 / len(drawn)
    step_ms = float(np.median(cpu) * 1e3)
    return {
        "world": world.name,
        "subdivisions": len(lemset),
        "tlem_source": lemset.options.tlem_source,
        "templates": len(lemset.views),
        "template_mib": round(
            (lemset.views.rows.nbytes + lemset.views.cols.nbytes + lemset.views.ring.nbytes)
            / 2**20,
            1,
        ),
        "build_cpu_s": round(build_s, 2),
        "trials": len(drawn),
        "window_s": topts.window_s,
        "top1": round(rate, 4),
        "top3": round(top3 / len(drawn), 4),
        "largest_subdivision_top1": round(largest / len(drawn), 4),
        "step_cpu_ms_median": round(step_ms, 2),
        "step_cpu_ms_p95": round(float(np.percentile(cpu, 95) * 1e3), 2),
        "bar_top1": {"measured": round(rate, 4), "bar": BAR_TOP1, "ok": rate >= BAR_TOP1},
        "bar_step_ms": {
            "measured": round(step_ms, 2),
            "bar": BAR_STEP_MS,
            "ok": step_ms <= BAR_STEP_MS,
        },
    }


def _filter_run(
    trials: int, updates: int, seed: int, options: Any = None, ring: TrialOptions | None = None
) -> dict[str, Any]:
    """The ``lem`` localizer over ``updates`` consecutive 2 s windows (Bayes filter, Eq. 5–8).

    Success after update ``u``: the localizer's most probable subdivision is the one holding
    the robot at the end of the run (the robot drives 0.4 m per window, so it rarely changes
    subdivision).
    """
    from smartloc.io.records import LaserScan, SonarReading
    from smartloc.se2 import Pose2D, between
    from smartloc.sim.world import load_world
    from smartloc.sources import Frame
    from smartloc_lem.localizer import LemLocalizer, LemLocalizerOptions

    world = load_world("office_floor")
    lemset = lemset_for_world(world, seed, options)
    base = ring or TrialOptions()
    opts = base.model_copy(update={"window_s": base.window_s * updates})
    drawn = make_trials(world, trials, np.random.default_rng(seed + 2), opts)
    per_window = round(base.window_s * 24)
    no_scan = LaserScan(timestamp=0.0, ranges=np.zeros(0), angle_min=0.0,
                        angle_increment=0.0, max_range=1.0)  # fmt: skip
    hits = np.zeros(updates)
    max_range = base.sonar().max_range_m
    loc_options = LemLocalizerOptions(lemset="(in memory)", ring_mismatch="warn")
    quiet = logging.getLogger("smartloc.bench.lem.filter")
    quiet.propagate = False
    quiet.addHandler(logging.NullHandler())
    for tr in drawn:
        # --view-ring even measures a mismatch on purpose: match the readings anyway (the
        # mismatch is reported once in the result, not warned about in every trial)
        loc = LemLocalizer(loc_options, lemset, quiet)
        prev = tr.readings[0][1]
        done = 0
        for k, (ranges, odom) in enumerate(tr.readings):
            at = Pose2D.from_array(odom)
            reading = SonarReading(k / 24.0, ranges, tr.mounts, max_range, odometry=at)
            frame = Frame(time=k / 24.0, odometry=at, sonar=(reading,))
            loc.predict(Pose2D.from_array(between(prev, odom)), frame)
            prev = odom
            if (k + 1) % per_window == 0 and done < updates:
                loc.update(no_scan, None)
                hits[done] += float(loc.subdivision() == lemset.ids[tr.truth])
                done += 1
    return {
        "world": world.name,
        "trials": len(drawn),
        "updates": updates,
        "window_s": base.window_s,
        "top1_by_update": [round(float(h) / len(drawn), 4) for h in hits],
    }


def plot_sweeps(sweeps: list[dict[str, Any]], path: str) -> None:
    """Success rate against measurement count, LEM and ICP per world (like the paper's Fig. 10)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for sw, colour in zip(sweeps, ("tab:blue", "tab:orange", "tab:green"), strict=False):
        x = [r["measurements"] for r in sw["sweep"]]
        ax.plot(x, [r["lem_success"] for r in sw["sweep"]], "-o", color=colour,
                label=f"LEM, {sw['world']}")  # fmt: skip
        if all(r["icp_success"] is not None for r in sw["sweep"]):
            ax.plot(x, [r["icp_success"] for r in sw["sweep"]], "--s", color=colour,
                    label=f"ICP, {sw['world']}")  # fmt: skip
    ax.set_xscale("log", base=2)
    ax.set_xlabel("sonar measurements in the window")
    ax.set_ylabel("success rate (truth is the top subdivision)")
    ax.set_ylim(0, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def run_lem_bench(
    worlds: tuple[str, ...],
    trials: int,
    bar_trials: int,
    readings: tuple[int, ...],
    seed: int,
    filter_trials: int = 0,
    filter_updates: int = 5,
    options: Any = None,
    trial_options: TrialOptions | None = None,
    icp: bool = True,
) -> dict[str, Any]:
    """The bar run (office_floor, full ring over the window) and the LEM/ICP sweeps.

    Args:
        worlds: Bundled worlds (or world files) for the sweep.
        trials: Random trials per world in the sweep (the same trials for LEM and ICP).
        bar_trials: Trials of the 90 % bar run.
        readings: Ring readings per window in the sweep.
        seed: Seeds the LEM sets and the trials.
        filter_trials: Trials of the multi-window filter run (0: skip it).
        filter_updates: Consecutive 2 s windows per filter trial.
        options: ``LemOptions`` of the LEM sets (default: ``LemOptions()``).
        trial_options: How the trials are drawn, their sonar ring included (default:
            ``TrialOptions()``, the even 16-ring at the centre).
        icp: Run the ICP baseline in the sweep (``False``: LEM only, ICP figures ``None``).

    Returns:
        The JSON-ready result.
    """
    from smartloc.bench._timing import result_envelope
    from smartloc_lem.lemset import LemOptions
    from smartloc_lem.views import describe_ring, ring_mismatch

    opts = options or LemOptions()
    topts = trial_options or TrialOptions()
    mismatch = (
        ring_mismatch(opts.view_mount_poses(), topts.sonar().mount_poses())
        if opts.tlem_source == "viewpoints"
        else None
    )
    bar = _bar_run(bar_trials, seed, opts, topts)
    sweeps = [_sweep(w, trials, readings, seed, opts, topts, icp) for w in worlds]
    filt = (
        _filter_run(filter_trials, filter_updates, seed, opts, topts) if filter_trials > 0 else None
    )
    return result_envelope(
        "lem",
        {"bar": bar, "sweeps": sweeps, "filter": filt},
        params={
            "worlds": list(worlds),
            "trials": trials,
            "bar_trials": bar_trials,
            "readings": list(readings),
            "seed": seed,
            "filter_trials": filter_trials,
            "filter_updates": filter_updates,
            "tlem_source": opts.tlem_source,
            "viewpoint_spacing_m": opts.viewpoint_spacing_m,
            "trial_ring": describe_ring(
                None if topts.sonar_mounts is None else topts.sonar().mount_poses()
            ),
            "template_ring": describe_ring(opts.view_mount_poses()),
            "view_headings": opts.view_headings if opts.view_mounts is not None else None,
            "view_heading_pooling": opts.view_heading_pooling if opts.view_mounts else None,
            "icp": icp,
            "ring_mismatch": mismatch,
        },
        notes=[
            "success = the true subdivision is the most probable one of a single LEM step "
            "(uniform prior) / the best ICP score",
            "times are thread CPU time, measured on a shared machine",
            "trial: uniform pose, arc v=0.2 m/s, |w|=0.5 rad/s for 2 s, the sonar ring at 24 Hz",
        ],
    )


@click.command()
@click.option("--world", "worlds", multiple=True, default=("office_floor", "corridor"),
              show_default=True, help="World(s) of the LEM/ICP sweep.")  # fmt: skip
@click.option("--trials", type=click.IntRange(min=1), default=40, show_default=True,
              help="Random trials per world in the sweep.")  # fmt: skip
@click.option("--bar-trials", type=click.IntRange(min=1), default=200, show_default=True,
              help="Trials of the office_floor 90 % bar run.")  # fmt: skip
@click.option("--readings", default=",".join(map(str, DEFAULT_READINGS)), show_default=True,
              help="Comma-separated ring readings per window (16 measurements each).")  # fmt: skip
@click.option("--filter-trials", type=click.IntRange(min=0), default=100, show_default=True,
              help="Trials of the multi-window lem localizer run (0: skip).")  # fmt: skip
@click.option("--filter-updates", type=click.IntRange(min=1), default=5, show_default=True,
              help="Consecutive 2 s windows (Bayes updates) per filter trial.")  # fmt: skip
@click.option("--plot", "plot_path", type=click.Path(dir_okay=False), default=None,
              help="Write the success-rate plot (PNG) here.")  # fmt: skip
@click.option("--source", type=click.Choice(["viewpoints", "walls", "visible"]),
              default="viewpoints", show_default=True,
              help="Matched templates; walls: the paper's one TLEM each.")  # fmt: skip
@click.option("--spacing", "spacing_m", type=click.FloatRange(min=0, min_open=True),
              default=0.3, show_default=True,
              help="Viewpoint grid pitch for --source viewpoints, metres.")  # fmt: skip
@click.option("--sonar-mounts", "sonar_file", type=click.Path(dir_okay=False, path_type=Path),
              default=None,
              help="The trials' sonar ring: a simulator options file (sonar: mounts:, as "
                   "'smartloc sim --options'); default: the even 16-ring at the centre."
              )  # fmt: skip
@click.option("--view-ring", type=click.Choice(["trials", "even"]), default="trials",
              show_default=True,
              help="Draw the templates with the trials' ring, or with the default even ring "
                   "at the centre (to measure a mismatch).")  # fmt: skip
@click.option("--view-headings", type=click.IntRange(min=1), default=None,
              help="Robot headings pooled per viewpoint template for a mounted ring "
                   "[default: LemOptions' 24].")  # fmt: skip
@click.option("--view-heading-pooling", type=click.Choice(["union", "separate"]), default=None,
              help="A mounted ring's headings: one template from their union, or one each "
                   "[default: union].")  # fmt: skip
@click.option("--icp/--no-icp", default=True, show_default=True,
              help="Run the ICP baseline in the sweep (--no-icp: LEM only, faster).")  # fmt: skip
@seed_option()
@format_option
@click.pass_context
def command(
    ctx: click.Context,
    worlds: tuple[str, ...],
    trials: int,
    bar_trials: int,
    readings: str,
    filter_trials: int,
    filter_updates: int,
    plot_path: str | None,
    source: str,
    spacing_m: float,
    sonar_file: Path | None,
    view_ring: str,
    view_headings: int | None,
    view_heading_pooling: str | None,
    icp: bool,
    seed: int,
    fmt: str,
) -> None:
    """LEM global localization against ICP (exit 1 when a bar fails).

    \b
    Examples:
      smartloc bench lem --plot lem_vs_icp.png
      smartloc bench lem --trials 20 --bar-trials 50 --format json > lem.json
      smartloc bench lem --source walls --filter-trials 0   # the paper's one TLEM each
      smartloc bench lem --sonar-mounts pioneer.yaml --filter-trials 0 --format json
    """
    from smartloc_lem.lemset import LemOptions

    try:
        counts = tuple(int(x) for x in readings.split(",") if x.strip())
    except ValueError as exc:
        raise click.BadParameter(f"--readings must be integers, got {readings!r}") from exc
    if not counts or min(counts) < 1:
        raise click.BadParameter("--readings needs positive integers, e.g. 1,4,16,48")
    mounts = read_sonar_ring(sonar_file) if sonar_file is not None else None
    ring: dict[str, Any] = {"view_mounts": mounts if view_ring == "trials" else None}
    if view_headings is not None:
        ring["view_headings"] = view_headings
    if view_heading_pooling is not None:
        ring["view_heading_pooling"] = view_heading_pooling
    options = LemOptions(tlem_source=source, viewpoint_spacing_m=spacing_m, **ring)
    trial_options = TrialOptions(sonar_mounts=mounts)
    result = run_lem_bench(
        worlds, trials, bar_trials, counts, seed, filter_trials, filter_updates, options,
        trial_options, icp,
    )  # fmt: skip
    r = result["results"]
    if plot_path:
        plot_sweeps(r["sweeps"], plot_path)
    if fmt == "json":
        emit_json(result)
    else:
        console = out_console()
        b = r["bar"]
        console.print(
            f"office_floor, {b['trials']} trials, full ring over {b['window_s']} s: "
            f"top-1 {b['top1']:.1%} (top-3 {b['top3']:.1%}; largest subdivision "
            f"{b['largest_subdivision_top1']:.1%}), one step "
            f"{b['step_cpu_ms_median']:.1f} ms CPU (p95 {b['step_cpu_ms_p95']:.1f}); "
            f"{b['templates']} templates ({b['tlem_source']}, {b['template_mib']} MiB)"
        )
        if result["params"]["ring_mismatch"] is not None:
            console.print(
                "templates drawn with another ring than the trials': "
                f"{result['params']['ring_mismatch']}"
            )
        for name in ("bar_top1", "bar_step_ms"):
            bar = b[name]
            mark = "[green]ok[/]" if bar["ok"] else "[red]FAIL[/]"
            console.print(f"{name}: {bar['measured']} vs {bar['bar']} {mark}", markup=True)
        table = Table("world", "measurements", "points", "LEM", "ICP", "LEM ms", "ICP ms")
        for sw in r["sweeps"]:
            for row in sw["sweep"]:
                table.add_row(
                    sw["world"],
                    str(row["measurements"]),
                    f"{row['mean_points']:.0f}",
                    f"{row['lem_success']:.0%}",
                    "—" if row["icp_success"] is None else f"{row['icp_success']:.0%}",
                    f"{row['lem_cpu_ms_per_trial']:.1f}",
                    "—"
                    if row["icp_cpu_ms_per_trial"] is None
                    else f"{row['icp_cpu_ms_per_trial']:.1f}",
                )
        console.print(table)
        if r["filter"] is not None:
            f = r["filter"]
            curve = ", ".join(f"{x:.0%}" for x in f["top1_by_update"])
            console.print(
                f"lem localizer over {f['updates']} windows of {f['window_s']} s "
                f"({f['trials']} trials): top-1 after each update {curve}"
            )
    if not (r["bar"]["bar_top1"]["ok"] and r["bar"]["bar_step_ms"]["ok"]):
        ctx.exit(EXIT_CHECK_FAILED)
