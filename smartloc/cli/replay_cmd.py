"""``smartloc replay LOG``: the smart-localization cycle over a real laser log."""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Any

import click

from smartloc.cli._common import emit_json, err_console, format_option, out_console
from smartloc.errors import UserError

__all__ = ["replay"]


def _parse_pose(ctx: click.Context, param: click.Parameter, value: str | None) -> Any:
    del ctx
    if value is None:
        return None
    parts = value.split(",")
    try:
        pose = tuple(float(p) for p in parts)
    except ValueError:
        pose = ()
    if len(pose) != 3:
        raise click.BadParameter(
            f"expected x,y,theta (metres, metres, radians), got {value!r}", param=param
        )
    if not all(math.isfinite(v) for v in pose):
        raise click.BadParameter(
            f"x, y and theta must be finite numbers (metres, metres, radians), got {value!r}",
            param=param,
        )
    return pose


#: Below this share of reference poses in the map's free space, the text output says so.
_FREE_SHARE_WARNING = 0.9


def _stats(name: str, stats: dict[str, float] | None, unit: str, digits: int) -> str:
    if stats is None:
        return f"{name}: no absolute pose with a reference"
    return (
        f"{name}: median {stats['median']:.{digits}f} {unit}, p95 {stats['p95']:.{digits}f} "
        f"{unit}, max {stats['max']:.{digits}f} {unit}"
    )


@click.command("replay")
@click.argument("log", type=click.Path(path_type=Path))
@click.option(
    "--map",
    "map_path",
    type=click.Path(path_type=Path, dir_okay=False),
    help="Map: ROS map yaml, image or wean.dat (default: built from --reference).",
)
@click.option(
    "--reference",
    type=click.Path(path_type=Path, dir_okay=False),
    help="Reference trajectory (TUM) of the same run: errors, truth.tum, the map.",
)
@click.option(
    "--global",
    "global_start",
    is_flag=True,
    help="Unknown start pose: samples over the map's observed free space.",
)
@click.option(
    "--initial-pose",
    callback=_parse_pose,
    metavar="X,Y,THETA",
    help="Start tracking at this pose (m, m, rad); default: the first reference pose.",
)
@click.option(
    "--start-scan",
    type=click.IntRange(min=0),
    default=0,
    show_default=True,
    help="Skip the first N scans.",
)
@click.option("--max-scans", type=click.IntRange(min=1), help="Replay at most K scans.")
@click.option("--seed", type=click.IntRange(min=0), help="Seed (default: the config's).")
@click.option(
    "--config",
    type=click.Path(path_type=Path, dir_okay=False),
    help="Robot config (default: the built-in MCL replay config, see docs/replay.md).",
)
@click.option(
    "--out",
    "out_dir",
    type=click.Path(path_type=Path),
    help="Write the run directory (cycles.jsonl, estimate.tum, truth.tum, summary.json, "
    "report.html).",
)
@click.option("--force", is_flag=True, help="Replace an earlier run in --out.")
@format_option
def replay(
    log: Path,
    map_path: Path | None,
    reference: Path | None,
    global_start: bool,
    initial_pose: tuple[float, float, float] | None,
    start_scan: int,
    max_scans: int | None,
    seed: int | None,
    config: Path | None,
    out_dir: Path | None,
    force: bool,
    fmt: str,
) -> None:
    """Replay a real laser log (CARMEN, CMU, ROS 1/2 bag) through the smart-localization cycle.

    MCL and dead reckoning localize, the monitors raise LocSucc/Obstacles events, the net
    decides which pose is published (absolute from MCL, relative from odometry, or none).
    With --reference the published poses are compared with it: position and heading error
    (median, p95, max over absolute poses), scans to convergence, and the number of absolute
    poses more than 0.5 m off, which must be zero; the command exits 1 when it is not.

    \b
    Examples:
      smartloc replay ../shared/data/laser/intel-910-raw.clf.gz \\
          --reference ../shared/data/laser/intel-910-gmapping.tum.gz --out runs/intel
      smartloc replay ../shared/data/laser/intel-910-raw.clf.gz \\
          --reference ../shared/data/laser/intel-910-gmapping.tum.gz --global \\
          --start-scan 300 --max-scans 100 --format json
      smartloc replay ../shared/data/laser/cmu-wean/robotdata1.log.gz \\
          --map ../shared/data/laser/cmu-wean/wean.dat.gz --global --config configs/replay_wean.yaml
    """
    from pydantic import ValidationError
    from rich.progress import Progress

    from smartloc.runs.replay import ReplayOptions
    from smartloc.runs.replay import replay as run_replay

    if global_start and initial_pose is not None:
        raise click.UsageError("--global and --initial-pose exclude each other")
    try:
        options = ReplayOptions(
            log=log,
            map=map_path,
            reference=reference,
            global_localization=global_start,
            initial_pose=initial_pose,
            start_scan=start_scan,
            max_scans=max_scans,
            seed=seed,
            config=config,
        )
    except ValidationError as exc:  # pragma: no cover - click validated every value
        raise UserError(str(exc)) from None
    if fmt == "text":
        err = err_console()
        # no bar, and no blank line left behind, when standard error is not a terminal
        with Progress(console=err, transient=True, disable=not err.is_terminal) as progress:
            task = progress.add_task("scans", total=max_scans)
            result = run_replay(
                options, out=out_dir, overwrite=force, on_cycle=lambda r: progress.advance(task)
            )
    else:
        result = run_replay(options, out=out_dir, overwrite=force)
    s = result.summary
    payload = {**s, "files": result.files}
    failed = bool(s.get("wrong_absolute_poses"))
    if fmt == "json":
        emit_json(payload)
    else:
        console = out_console()
        console.print(
            f"{s['cycles']} scans of {log} ({s['log_format']}), start {s['start']}, seed "
            f"{s['seed']}, {s['ms_per_cycle']:.1f} ms per cycle"
        )
        share = ", ".join(f"{k} {v:.1%}" for k, v in s["pose_source_share"].items())
        console.print(f"published pose from: {share}")
        conv = s["converged_after_scans"]
        console.print(
            "absolute localization after " + (f"{conv} scans" if conv is not None else "never")
        )
        if s["has_truth"]:
            console.print(_stats("position error", s["position_error_m"], "m", 3))
            console.print(_stats("heading error", s["heading_error_deg"], "deg", 2))
            console.print(
                f"wrong absolute poses (> {s['wrong_threshold_m']:g} m): "
                f"{s['wrong_absolute_poses']}"
            )
        free_share = s.get("reference_in_free_space")
        if free_share is not None and free_share < _FREE_SHARE_WARNING:
            console.print(
                f"note: only {free_share:.0%} of the reference poses lie in the map's free space (a"
                " reference in the map's frame puts nearly all there): are the map and"
                " --reference in the same frame? (a map from `smartloc map build` starts at the"
                " log's first odometry pose; its trajectory.tum is in the map's frame)",
                markup=False,
                highlight=False,
            )
        for kind, path in result.files.items():
            console.print(f"{kind}: {path}")
    if failed:
        sys.exit(1)
