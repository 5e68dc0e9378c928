"""The stepping simulator: a closed-loop input source for ``smartloc run`` and a log writer.

Time advances from one sensor event to the next: laser scans every ``1 / laser.rate_hz`` s and
sonar readings every ``1 / sonar.rate_hz`` s (24 Hz [S]); a tick where both are due carries
both. Each tick yields one :class:`~smartloc.sources.Frame` (time, cumulative odometry pose,
the scan and/or the sonar ring reading of the tick with its mounting geometry and odometry, the
true pose). Between ticks the robot drives the
wheel command of its current motion mode (``random`` exploration, ``planned`` path following,
``stop``), the people walk, scripted events happen (a crowd gathering, a kidnapping) and the
odometry integrates the noisy motion.

Reproducibility: everything random comes from one :class:`numpy.random.SeedSequence` built
from the seed, split into independent child generators per subsystem (odometry, laser, sonar,
people, motion), so the same seed gives the same log byte for byte, and adding people does not
change the odometry noise.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field

from smartloc.errors import OutputFileError
from smartloc.io.carmen import write_carmen
from smartloc.io.records import LaserScan, OdometryReading, SonarReading, TruePose
from smartloc.io.tum import write_tum
from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.ros_map import write_ros_map
from smartloc.se2 import Pose2D, compose, wrap_angle
from smartloc.sim.motion import GridPlanner, MotionController, MotionOptions, Wander
from smartloc.sim.people import Crowd
from smartloc.sim.rasterize import rasterize_world
from smartloc.sim.robot import DiffDrive, Odometry, OdometryNoise
from smartloc.sim.sensors import (
    LaserOptions,
    SonarOptions,
    laser_angles,
    simulate_laser,
    simulate_sonar,
)
from smartloc.sim.world import KidnapEvent, SimWorld
from smartloc.sources import Frame, MotionCommand, MotionMode

__all__ = ["OUTPUT_FILES", "SimOptions", "SimSummary", "Simulator", "write_simulation"]

FloatArray = npt.NDArray[np.float64]

#: Child generators of the run's SeedSequence, in spawn order (never reorder: logs would change).
SUBSYSTEMS = ("odometry", "laser", "sonar", "people", "motion")


class SimOptions(BaseModel):
    """Everything about a simulation run except the world."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    laser: LaserOptions = Field(default_factory=LaserOptions)
    sonar: SonarOptions = Field(default_factory=SonarOptions)
    odometry: OdometryNoise = Field(default_factory=OdometryNoise)
    motion: MotionOptions = Field(default_factory=MotionOptions)
    initial_mode: Literal["random", "planned", "stop"] = Field(
        "random", description="Motion mode until a command says otherwise."
    )
    tracking_pose: Literal["truth", "odometry"] = Field(
        "truth",
        description=(
            "Pose pure pursuit tracks with in planned mode: the true pose (the localizer is "
            "successful whenever the net asks for planned motion) or raw odometry [G]."
        ),
    )
    robot_max_speed_mps: float = Field(1.0, gt=0, description="Wheel speed limit, m/s.")
    robot_max_turn_rate_dps: float = Field(90.0, gt=0, description="Turn rate limit, deg/s.")


@dataclass(frozen=True)
class SimSummary:
    """What a finished run did (JSON-ready through :meth:`to_dict`)."""

    world: str
    seed: int
    people: int
    frames: int
    scans: int
    sonar_readings: int
    duration_s: float
    distance_m: float
    bumps: int
    kidnaps: int
    final_odometry_error_m: float

    def to_dict(self) -> dict[str, Any]:
        """The summary as a plain mapping."""
        return dict(self.__dict__)


class Simulator:
    """A world with a robot and people, stepped sensor event by sensor event.

    It implements :class:`~smartloc.sources.ClosedLoopSource`: iterate :meth:`frames` and call
    :meth:`command` between frames to change the motion mode.

    Args:
        world: The world.
        options: Sensors, noise and motion settings.
        seed: The run's seed.
        people: Number of people (default: the world's ``people.count``).
        grid: The static map (default: the world rasterised at its own resolution).
        max_frames: Stop after this many frames (``None``: run until closed).
    """

    def __init__(
        self,
        world: SimWorld,
        options: SimOptions | None = None,
        *,
        seed: int = 0,
        people: int | None = None,
        grid: OccupancyGrid | None = None,
        max_frames: int | None = None,
    ) -> None:
        self.world = world
        self.options = options or SimOptions()
        self.seed = int(seed)
        spec = world.model.people
        self.n_people = spec.count if people is None else int(people)
        if not 0 <= self.n_people <= spec.max_count:
            raise ValueError(
                f"world {world.name!r} has room for 0..{spec.max_count} people, not {self.n_people}"
            )
        seq = np.random.SeedSequence(self.seed)
        children = dict(zip(SUBSYSTEMS, seq.spawn(len(SUBSYSTEMS)), strict=True))
        self._rng = {k: np.random.default_rng(v) for k, v in children.items() if k != "people"}
        o = self.options
        self.grid = grid if grid is not None else rasterize_world(world)
        radius = world.model.robot.radius_m
        self.planner = GridPlanner.from_grid(
            self.grid,
            radius,
            margin=o.motion.inflation_margin_m,
            resolution=o.motion.plan_resolution_m,
        )
        sx, sy, sdeg = world.model.robot.start
        self.robot = DiffDrive(
            pose=Pose2D(sx, sy, float(wrap_angle(math.radians(sdeg)))),
            radius=radius,
            max_speed=o.robot_max_speed_mps,
            max_turn_rate=math.radians(o.robot_max_turn_rate_dps),
        )
        self.odometry = Odometry(o.odometry, self._rng["odometry"])
        self.odometry.rebase(self.robot.pose, 0.0)
        self.crowd = Crowd(world, self.n_people, children["people"], self.planner, radius)
        self.controller = MotionController(
            options=o.motion,
            wander=Wander(o.motion, self._rng["motion"], radius),
            planner=self.planner,
            goals=[(g[0], g[1]) for g in world.model.goals],
            mode=o.initial_mode,
        )
        self._laser_angles = laser_angles(o.laser)
        lx, ly, ldeg = o.laser.offset
        self._laser_offset = Pose2D(lx, ly, math.radians(ldeg))
        self._sonar_mounts = o.sonar.mount_poses()
        self._kidnaps = sorted(
            (e for e in world.model.events if isinstance(e, KidnapEvent)), key=lambda e: e.time_s
        )
        self._next_kidnap = 0
        self.max_frames = max_frames
        self.time = 0.0
        self.frame_count = 0
        self._laser_k = 0
        self._sonar_k = 0
        self._last_angles = self._laser_angles + self._laser_offset.theta
        self._last_ranges = np.full(self._laser_angles.shape, o.laser.max_range_m)
        self._closed = False
        self.scans = 0
        self.sonar_readings = 0
        self.distance = 0.0
        self.bumps = 0
        self.kidnaps = 0
        self.last_true_ranges: FloatArray | None = None

    # ------------------------------------------------------------------ ClosedLoopSource
    def command(self, command: MotionCommand) -> None:
        """Switch the motion mode (and goals) from the next step on."""
        goals = [(g.x, g.y) for g in command.goals] or None
        self.controller.set_mode(command.mode, goals, command.speed)

    def close(self) -> None:
        """Stop the simulation; a running :meth:`frames` iterator ends."""
        self._closed = True

    def frames(self) -> Iterator[Frame]:
        """Yield frames until ``max_frames`` is reached or :meth:`close` is called."""
        while not self._closed and (self.max_frames is None or self.frame_count < self.max_frames):
            yield self.step()

    @property
    def mode(self) -> MotionMode:
        """The current motion mode."""
        return self.controller.mode

    # ------------------------------------------------------------------ stepping
    def _next_tick(self) -> tuple[float, bool, bool]:
        o = self.options
        t_laser = self._laser_k / o.laser.rate_hz
        t_sonar = self._sonar_k / o.sonar.rate_hz if o.sonar.enabled else math.inf
        t = min(t_laser, t_sonar)
        return t, abs(t_laser - t) < 1e-9, abs(t_sonar - t) < 1e-9

    def _advance(self, t_next: float) -> None:
        dt = t_next - self.time
        if dt <= 0:
            return
        truth = self.robot.pose
        track = truth if self.options.tracking_pose == "truth" else self.odometry.pose
        v, w = self.controller.velocity(
            (track.x, track.y, track.theta), self._last_angles, self._last_ranges, dt
        )
        self.robot.command(v, w)
        people = self.crowd.discs()
        new = self.robot.propose(dt)
        gap = self._gap(new, people)
        if gap < self.robot.radius and gap < self._gap(truth, people):
            # a bumper stop: no translation towards an obstacle; turning in place is always
            # possible for a round robot, and moving away from a contact is allowed
            new = self.robot.turn_only(dt)
            self.bumps += 1
        self.distance += math.hypot(new.x - truth.x, new.y - truth.y)
        self.robot.pose = new
        self.odometry.advance(t_next, new)
        self.crowd.step(self.time, dt, (new.x, new.y))
        self.time = t_next
        while (
            self._next_kidnap < len(self._kidnaps)
            and self._kidnaps[self._next_kidnap].time_s <= self.time + 1e-9
        ):
            ev = self._kidnaps[self._next_kidnap]
            self.robot.pose = Pose2D(ev.to[0], ev.to[1], float(wrap_angle(math.radians(ev.to[2]))))
            self.odometry.rebase(self.robot.pose, self.time)  # the wheels felt nothing
            self._next_kidnap += 1
            self.kidnaps += 1

    def _gap(self, pose: Pose2D, people: FloatArray) -> float:
        """Distance from the robot's centre to the nearest wall, obstacle or person."""
        gap = self.world.clearance_at(pose.x, pose.y)
        if len(people):
            d = np.hypot(people[:, 0] - pose.x, people[:, 1] - pose.y) - people[:, 2]
            gap = min(gap, float(d.min()))
        return gap

    def step(self) -> Frame:
        """Advance to the next sensor event and return its frame."""
        t, laser_due, sonar_due = self._next_tick()
        self._advance(t)
        o = self.options
        truth = self.robot.pose
        odo = self.odometry.pose
        people = self.crowd.discs()
        scan: LaserScan | None = None
        sonar: tuple[SonarReading, ...] = ()
        if laser_due:
            laser_pose = Pose2D.from_array(compose(truth.as_array(), self._laser_offset.as_array()))
            ranges, true_ranges = simulate_laser(
                o.laser, laser_pose, self.world.shapes, people, self._rng["laser"],
                self._laser_angles,
            )  # fmt: skip
            self.last_true_ranges = true_ranges
            odo_laser = Pose2D.from_array(compose(odo.as_array(), self._laser_offset.as_array()))
            scan = LaserScan(
                timestamp=t,
                ranges=ranges,
                angle_min=float(self._laser_angles[0]),
                angle_increment=float(self._laser_angles[1] - self._laser_angles[0]),
                max_range=o.laser.max_range_m,
                odometry=odo,
                laser_pose=odo_laser,
                laser_offset=self._laser_offset,
            )
            self._last_ranges = ranges
            self._laser_k += 1
            self.scans += 1
        if sonar_due:
            ranges = simulate_sonar(
                o.sonar, truth, self.world.shapes, people, self._rng["sonar"], self._sonar_mounts
            )
            sonar = (
                SonarReading(
                    timestamp=t,
                    ranges=ranges,
                    mounts=self._sonar_mounts,
                    max_range=o.sonar.max_range_m,
                    odometry=odo,
                ),
            )
            self._sonar_k += 1
            self.sonar_readings += 1
        self.frame_count += 1
        return Frame(time=t, odometry=odo, scan=scan, sonar=sonar, truth=truth)

    def summary(self) -> SimSummary:
        """Figures of the run so far."""
        t, o = self.robot.pose, self.odometry.pose
        # odometry error: compare displacement from the start in each frame
        sx, sy, sdeg = self.world.model.robot.start
        start = np.array([sx, sy, math.radians(sdeg)])
        odo_in_map = compose(start, o.as_array())
        return SimSummary(
            world=self.world.name,
            seed=self.seed,
            people=self.n_people,
            frames=self.frame_count,
            scans=self.scans,
            sonar_readings=self.sonar_readings,
            duration_s=round(self.time, 9),
            distance_m=round(self.distance, 6),
            bumps=self.bumps,
            kidnaps=self.kidnaps,
            final_odometry_error_m=round(
                float(math.hypot(odo_in_map[0] - t.x, odo_in_map[1] - t.y)), 6
            ),
        )


#: The files :func:`write_simulation` writes, in this order.
OUTPUT_FILES = (
    "sim.log", "truth.tum", "odometry.tum", "frames.jsonl", "map.yaml", "map.pgm", "summary.json",
)  # fmt: skip


def write_simulation(
    sim: Simulator,
    frames: int,
    out_dir: str | Path,
    on_frame: Callable[[Frame], None] | None = None,
    *,
    overwrite: bool = False,
) -> dict[str, Any]:
    """Run ``frames`` frames and write the log files.

    Files written into ``out_dir`` (created): ``sim.log`` (CARMEN: ``ODOM`` per frame,
    ``FLASER`` or ``ROBOTLASER1`` per scan, ``TRUEPOS`` ground truth per frame), ``truth.tum``
    (true poses, TUM format), ``odometry.tum`` (odometry poses in the odom frame),
    ``frames.jsonl`` (every frame with the sonar ranges, replayable by ``smartloc run``),
    ``map.yaml`` + ``map.pgm`` (the world rasterised, ROS map_server format) and
    ``summary.json``.

    Args:
        sim: A fresh simulator.
        frames: Number of frames to run.
        out_dir: The output folder.
        on_frame: Called with every frame (progress displays).
        overwrite: Replace the files of an earlier run in ``out_dir``.

    Returns:
        The summary, plus the written file names under ``"files"``.

    Raises:
        OutputFileError: ``out_dir`` is a file, or holds an earlier run and ``overwrite`` is
            not set (nothing is written then).
    """
    from smartloc.sources import write_frames_jsonl

    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise OutputFileError(f"{out} is a file, not a folder; choose another --out")
    existing = [name for name in OUTPUT_FILES if (out / name).exists()]
    if existing and not overwrite:
        raise OutputFileError(
            f"{out} already holds a run ({', '.join(existing)}); nothing was written "
            "(hint: choose another --out, or pass --overwrite)"
        )
    out.mkdir(parents=True, exist_ok=True)
    records: list[OdometryReading | LaserScan | TruePose] = []
    stamps: list[float] = []
    truths: list[Pose2D] = []
    odos: list[Pose2D] = []
    kept: list[Frame] = []
    for _ in range(frames):
        frame = sim.step()
        if on_frame is not None:
            on_frame(frame)
        kept.append(frame)
        records.append(
            OdometryReading(
                frame.time, frame.odometry, velocity=sim.robot.v, angular_velocity=sim.robot.omega
            )
        )
        if frame.scan is not None:
            records.append(frame.scan)
        assert frame.truth is not None
        records.append(TruePose(frame.time, frame.truth))
        stamps.append(frame.time)
        truths.append(frame.truth)
        odos.append(frame.odometry)
    o = sim.options
    params = {
        "robot_front_laser_max": f"{o.laser.max_range_m:g}",
        "laser_front_laser_fov": f"{o.laser.fov_deg:g}",
        "laser_front_laser_resolution": f"{o.laser.fov_deg / max(o.laser.beams - 1, 1):.9g}",
        "robot_front_laser_offset": f"{o.laser.offset[0]:g}",
    }
    comment = (
        f"smartloc simulator: world {sim.world.name} ({sim.world.source}), seed {sim.seed}, "
        f"{sim.n_people} people, {frames} frames"
    )
    write_carmen(out / "sim.log", records, params=params, comment=comment)
    write_tum(out / "truth.tum", stamps, np.array(truths).reshape(-1, 3), comment=comment)
    write_tum(out / "odometry.tum", stamps, np.array(odos).reshape(-1, 3), comment=comment)
    write_frames_jsonl(out / "frames.jsonl", kept)
    write_ros_map(sim.grid, out / "map.yaml", overwrite=True)
    summary = sim.summary().to_dict()
    summary["files"] = list(OUTPUT_FILES)
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    return summary
