"""Replaying a real laser log through the full smart-localization cycle.

:func:`replay` reads a CARMEN or CMU log, attaches the reference pose of every scan (when a
reference trajectory is given; it is only recorded, never used by the localizer), builds the
map from the reference when no map is given, runs the robot config's cycle (MCL, dead
reckoning, the smart-localization monitors and net, the behaviours) over the scans, and
summarises the run (:mod:`smartloc.runs.summary`). With an output directory it writes the run
directory (:mod:`smartloc.runs.directory`).

The robot config is :data:`DEFAULT_REPLAY_CONFIG` unless one is given; its ``source`` block is
replaced by the log. The primary localizer starts at the initial pose (tracking) when one is
given or, with a reference and without ``global_localization``, at the reference pose of the
first replayed scan; otherwise it starts globally, its samples spread over the map's observed
free space.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from smartloc.errors import ConfigError, UserError
from smartloc.io.records import LaserScan, OdometryReading
from smartloc.io.robot_log import RobotLog, read_log
from smartloc.io.tum import Trajectory, read_tum
from smartloc.maps.from_scans import ScanMapOptions, grid_from_scans
from smartloc.maps.grid import OccupancyGrid
from smartloc.registry import Registry
from smartloc.runs.directory import RunDirectory
from smartloc.runs.report import ParticleSnapshot
from smartloc.runs.summary import summarize_cycles
from smartloc.runtime.config import LoadedConfig, ResolvedPart
from smartloc.runtime.record import CycleRecord
from smartloc.se2 import Pose2D
from smartloc.sources import Frame, frames_from_records, frames_in_memory

__all__ = [
    "DEFAULT_REPLAY_CONFIG",
    "ReplayOptions",
    "ReplayResult",
    "load_replay_config",
    "log_frames",
    "reference_map",
    "replay",
]

#: The robot config used when none is given: MCL (likelihood field, tuned on the Intel log,
#: docs/mcl.md), dead reckoning, the paper's monitors and the shipped net.
DEFAULT_REPLAY_CONFIG = """\
format: 1
name: replay
description: MCL + dead reckoning + smart-localization monitors over a recorded log
net: smart_localization
source: {plugin: recorded, options: {path: LOG}}
localizers:
  - plugin: mcl
    options:
      sensor_model: likelihood_field
      estimate: mean
      global_samples: 20000
      tracking_samples: 2000
      beams: 90
      likelihood_field: {sigma_hit: 0.2}
      motion: {alpha1: 0.01, alpha2: 0.01, alpha3: 0.01, alpha4: 0.01}
      raycast_method: edt
      global_tempering: 0.05
      refine_steps: [0.05, 1.0]
      risf: {global_exponent: 2.0}
  - plugin: dead_reckoning
pose_sources: {localizer: mcl, odometry: dead_reckoning}
monitors:
  - plugin: smart_monitors
    options:
      raycast_method: edt
      reliability_min: 0.3
      v_threshold_mm2: 1.0e5
      corruption_mode: front
behaviours:
  - plugin: motion
  - plugin: pose_source
  - plugin: update_gate
  - plugin: speech
  - plugin: samples
seed: 0
"""


class ReplayOptions(BaseModel):
    """What to replay and how."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    log: Path = Field(description="The laser log (CARMEN or CMU, plain or gzip).")
    map: Path | None = Field(
        None, description="Map (ROS yaml, image, wean.dat); default: built from the reference."
    )
    reference: Path | None = Field(
        None, description="Reference trajectory (TUM), matched to the scans by time."
    )
    global_localization: bool = Field(
        False, description="Start with an unknown pose even when a reference is given."
    )
    initial_pose: tuple[float, float, float] | None = Field(
        None, description="Start tracking at this pose [x m, y m, theta rad]."
    )
    start_scan: int = Field(0, ge=0, description="Skip this many scans of the log first.")
    max_scans: int | None = Field(None, ge=1, description="Replay at most this many scans.")
    seed: int | None = Field(None, ge=0, description="Seed (default: the config's).")
    config: Path | None = Field(None, description="Robot config (default: the built-in one).")
    map_resolution: float = Field(
        0.05, gt=0, description="Cell size of the map built from the reference, metres."
    )
    map_hit_offset_cells: float = Field(
        0.0,
        ge=0,
        description="Map from the reference: a hit counts this many cells beyond the measured "
        "range (0 puts each endpoint in its own cell, what the likelihood field expects; 0.5 "
        "makes ray casting unbiased, for RISF) [G].",
    )
    stamp_tolerance: float = Field(
        0.05, ge=0, description="A scan's reference pose is interpolated within this many s."
    )
    primary_options: dict[str, Any] = Field(
        default_factory=dict,
        description="Options merged into the primary localizer's (validated by its model), "
        "e.g. {'sensor_model': 'risf'} to compare sensor models on the same config.",
    )


@dataclass(frozen=True)
class ReplayResult:
    """A finished replay.

    Attributes:
        summary: The run's figures (what summary.json holds).
        cycles: The cycle records as JSON mappings.
        files: Kind -> path of the run directory's files (empty without one).
    """

    summary: dict[str, Any]
    cycles: tuple[dict[str, Any], ...]
    files: dict[str, str]


def _sorted_records(log: RobotLog) -> list[LaserScan | OdometryReading]:
    items: list[LaserScan | OdometryReading] = [*log.scans, *log.odometry]
    # stable: at equal times the log's order (scans first) is kept
    return sorted(items, key=lambda r: r.timestamp)


def log_frames(
    log: RobotLog, reference: Trajectory | None = None, *, tolerance: float = 0.05
) -> list[Frame]:
    """One frame per scan of the log, with the reference pose as the frame's truth.

    Args:
        log: The log.
        reference: Reference poses; a scan gets the pose interpolated at its time when the
            reference has a pose within ``tolerance`` seconds on both sides (else no truth).
        tolerance: Seconds.
    """
    frames = list(frames_from_records(_sorted_records(log)))
    if reference is None or len(reference) == 0:
        return frames
    stamps = np.array([f.time for f in frames])
    poses = reference.interpolate(stamps)
    t = reference.timestamps
    pos = np.searchsorted(t, stamps)
    before = np.abs(stamps - t[np.clip(pos - 1, 0, len(t) - 1)])
    after = np.abs(t[np.clip(pos, 0, len(t) - 1)] - stamps)
    exact = reference.index_of(stamps, tolerance=1e-3) >= 0
    inside = (stamps >= t[0]) & (stamps <= t[-1]) & (np.minimum(before, after) <= tolerance)
    known = exact | inside
    return [
        replace(f, truth=Pose2D.from_array(poses[i])) if known[i] else f
        for i, f in enumerate(frames)
    ]


def reference_map(frames: Sequence[Frame], options: ScanMapOptions | None = None) -> OccupancyGrid:
    """The occupancy grid of the scans placed at their reference poses (hit/miss counts).

    Raises:
        UserError: No frame has both a scan and a reference pose.
    """
    pairs = [(f.scan, f.truth) for f in frames if f.scan is not None and f.truth is not None]
    if not pairs:
        raise UserError(
            "no scan of the log has a reference pose, so no map can be built from it; "
            "give --map, or a --reference of the same run"
        )
    return grid_from_scans(
        [s for s, _ in pairs], np.array([p for _, p in pairs], dtype=np.float64), options
    )


def load_replay_config(path: Path | None, log: Path) -> tuple[LoadedConfig, Registry]:
    """The robot config (the file given, or :data:`DEFAULT_REPLAY_CONFIG` for ``log``).

    Returns:
        The resolved config and the plugin registry it was resolved against.
    """
    from smartloc.registry import build_registry
    from smartloc.runtime.config import load_config, resolve_config
    from smartloc.yamlfile import load_yaml

    registry = build_registry()
    if path is not None:
        return load_config(path, registry), registry
    text = DEFAULT_REPLAY_CONFIG.replace("path: LOG", f"path: {str(log)!r}")
    doc = load_yaml(text, filename="<built-in replay config>", error_cls=ConfigError)
    return resolve_config(doc, registry), registry


def _with_options(part: ResolvedPart, **updates: Any) -> ResolvedPart:
    fields = type(part.options).model_fields
    valid = {k: v for k, v in updates.items() if k in fields}
    if not valid:
        return part
    merged = part.options.model_dump()
    for key, value in valid.items():
        old = merged.get(key)
        if isinstance(old, dict) and isinstance(value, dict):
            merged[key] = {**old, **value}
        else:
            merged[key] = value
    try:
        options = type(part.options).model_validate(merged)
    except ValidationError as exc:
        raise ConfigError.single(
            f"localizer {part.name!r}: {exc.errors()[0]['msg']} "
            f"(at {'.'.join(str(p) for p in exc.errors()[0]['loc'])})",
            hint="see the plugin's options with `smartloc plugins`",
        ) from None
    return replace(part, options=options)


def _override_primary(loaded: LoadedConfig, options: dict[str, Any]) -> LoadedConfig:
    if not options:
        return loaded
    known = type(next(p for p in loaded.localizers if p.name == loaded.primary).options)
    unknown = sorted(set(options) - set(known.model_fields))
    if unknown:
        raise ConfigError.single(
            f"localizer {loaded.primary!r} has no option(s) {', '.join(unknown)}",
            hint=f"known: {', '.join(sorted(known.model_fields))}",
        )
    parts = tuple(
        _with_options(p, **options) if p.name == loaded.primary else p for p in loaded.localizers
    )
    return replace(loaded, localizers=parts)


def _start_pose(loaded: LoadedConfig, initial: tuple[float, float, float] | None) -> LoadedConfig:
    """The config with the primary localizer (and dead reckoning) started at ``initial``."""
    parts = []
    for part in loaded.localizers:
        if part.name == loaded.primary or (part.name == loaded.odometry and initial is not None):
            part = _with_options(part, initial_pose=initial)
        parts.append(part)
    return replace(loaded, localizers=tuple(parts))


def _load_map(options: ReplayOptions, loaded: LoadedConfig, frames: Sequence[Frame]) -> Any:
    if options.map is not None:
        from smartloc.maps.formats import load_map

        return load_map(options.map)
    if loaded.config.map is not None:
        from smartloc.runtime.setup import load_world_map

        return load_world_map(loaded)
    if options.reference is None:
        raise UserError(
            "no map: give --map MAP (ROS yaml, image, wean.dat) or --reference TRAJ.tum to "
            "build the map from the reference poses"
        )
    return reference_map(
        frames,
        ScanMapOptions(
            resolution=options.map_resolution, hit_offset_cells=options.map_hit_offset_cells
        ),
    )


def reference_free_share(frames: Sequence[Frame], grid: Any) -> float | None:
    """The share of the frames' reference positions that lie in free cells of the map.

    A map and a reference trajectory in different frames (a map built by ``smartloc map
    build``, which starts at the log's first odometry pose, with a SLAM reference) put most
    reference poses in walls or unknown space, and every published pose then counts as wrong.

    Args:
        frames: The replayed frames; their ``truth`` is the reference pose.
        grid: The run's map.

    Returns:
        The share in ``[0, 1]``, or ``None`` without reference poses or an occupancy grid.
    """
    truth = [f.truth for f in frames if f.truth is not None]
    if not truth or not isinstance(grid, OccupancyGrid):
        return None
    rc = grid.world_to_cell(np.asarray(truth, dtype=np.float64)[:, :2])
    inside = grid.contains_cell(rc)
    free = np.zeros(len(rc), dtype=bool)
    free[inside] = grid.free[rc[inside, 0], rc[inside, 1]]
    return float(free.mean())


def _map_origin(options: ReplayOptions, loaded: LoadedConfig) -> str:
    if options.map is not None:
        return str(options.map)
    if loaded.config.map is not None:
        return str(loaded.resolve(loaded.config.map))
    return f"built from the reference at {options.map_resolution:g} m"


def replay(
    options: ReplayOptions,
    *,
    out: Path | None = None,
    overwrite: bool = False,
    on_cycle: Callable[[CycleRecord], None] | None = None,
) -> ReplayResult:
    """Replay a log through the smart-localization cycle (see the module docstring).

    Args:
        options: What to replay.
        out: The run directory to write (``None``: write nothing).
        overwrite: Replace an earlier run in ``out``.
        on_cycle: Called with each cycle's record (progress displays).

    Returns:
        The summary, the cycle records and the files written.

    Raises:
        UserError: Bad input (log, reference, map, config, options), located where possible.
    """
    from smartloc.runtime.cycle import Runtime

    log = read_log(options.log)
    if not log.scans:
        raise UserError(f"{options.log}: the log has no laser scan")
    reference = read_tum(options.reference) if options.reference is not None else None
    all_frames = log_frames(log, reference, tolerance=options.stamp_tolerance)
    if options.start_scan >= len(all_frames):
        raise UserError(
            f"--start-scan {options.start_scan}: the log has only {len(all_frames)} scans "
            "with odometry"
        )
    end = None if options.max_scans is None else options.start_scan + options.max_scans
    frames = all_frames[options.start_scan : end]
    loaded, registry = load_replay_config(options.config, options.log)
    loaded = _override_primary(loaded, options.primary_options)
    mount = loaded.config.sensors.laser.offset
    if any(mount):  # the config's mounting for scans without one, the map included
        from smartloc.runtime.cycle import with_laser_mounting

        all_frames = [with_laser_mounting(f, Pose2D(*mount)) for f in all_frames]
        frames = all_frames[options.start_scan : end]
    grid = _load_map(options, loaded, all_frames)
    initial = options.initial_pose
    if initial is None and not options.global_localization and frames[0].truth is not None:
        initial = tuple(float(v) for v in frames[0].truth)  # type: ignore[assignment]
    mode = "tracking" if initial is not None else "global"
    loaded = _start_pose(loaded, initial)
    runtime = Runtime(loaded, registry, world_map=grid, seed=options.seed)
    # created once everything could be set up, so a bad input leaves no half run behind
    directory = RunDirectory(out, overwrite=overwrite) if out is not None else None
    primary = next(p for p in runtime.localizers if p.name == loaded.primary)
    snapshots: list[ParticleSnapshot] = []
    previous_source: list[str] = []

    def snapshot(record: CycleRecord, label: str) -> None:
        est = primary.obj.estimate()
        if est.samples is None:
            return
        truth = record.inputs.get("truth")
        snapshots.append(
            ParticleSnapshot(
                cycle=record.cycle,
                label=label,
                samples=np.asarray(est.samples, dtype=np.float64),
                pose=record.pose,
                truth=None if truth is None else tuple(truth),
            )
        )

    def observe(record: CycleRecord) -> None:
        if not previous_source:
            snapshot(record, "first scan")
        elif record.pose_source != previous_source[-1] and len(snapshots) < 5:
            snapshot(record, f"pose source -> {record.pose_source}")
        previous_source.append(record.pose_source)
        if on_cycle is not None:
            on_cycle(record)

    t0 = time.perf_counter()
    try:
        result = runtime.run(
            frames_in_memory(frames),
            writer=None if directory is None else directory.writer,
            keep_records=True,
            on_cycle=observe,
        )
    finally:
        if directory is not None:
            directory.writer.close()
    seconds = time.perf_counter() - t0
    cycles = tuple(r.to_json() for r in result.records)
    if result.records and (not snapshots or snapshots[-1].cycle != result.records[-1].cycle):
        snapshot(result.records[-1], "last scan")
    summary: dict[str, Any] = {
        "log": str(options.log),
        "log_format": log.format,
        "reference": None if options.reference is None else str(options.reference),
        "map": _map_origin(options, loaded),
        "reference_in_free_space": reference_free_share(frames, grid)
        if options.map is not None or loaded.config.map is not None
        else None,
        "config": "built-in" if options.config is None else str(options.config),
        "start": mode,
        "initial_pose": None if initial is None else list(initial),
        "start_scan": options.start_scan,
        "seed": runtime.seed,
        **summarize_cycles(cycles),
        "final_marking": dict(result.marking),
        "faults": result.faults,
        "seconds": round(seconds, 3),
        "ms_per_cycle": round(1000.0 * seconds / max(1, result.cycles), 3),
    }
    files: dict[str, str] = {}
    if directory is not None:
        files = directory.finish(
            cycles,
            summary,
            grid=grid if isinstance(grid, OccupancyGrid) else None,
            snapshots=snapshots,
            places=runtime.cnet.places,
            title=f"smartloc replay of {options.log.name}",
        )
    return ReplayResult(summary=summary, cycles=cycles, files=files)
