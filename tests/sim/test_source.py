"""The simulator as the ``simulator`` source of ``smartloc run``: the net drives the robot."""

from __future__ import annotations

import itertools
import math
import textwrap
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.hookspecs import SetupContext
from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config, load_world_map, open_source
from smartloc.sim.source import SimulatorSource, SimulatorSourceOptions, smartloc_sources
from smartloc.sources import ClosedLoopSource

REPO = Path(__file__).resolve().parents[2]


def test_source_yields_scan_frames_with_every_sonar_reading_since_the_last() -> None:
    spec = smartloc_sources()[0]
    assert spec.name == "simulator"
    opts = SimulatorSourceOptions(world="corridor", max_frames=12)
    source = spec.create(opts, SetupContext(rng=np.random.default_rng(0)))
    assert isinstance(source, ClosedLoopSource)
    frames = list(source.frames())
    assert len(frames) == 12
    assert all(f.scan is not None for f in frames)
    assert [round(f.time, 9) for f in frames] == [round(k / 10, 9) for k in range(12)]
    # 24 Hz sonar through 10 Hz scans: frame k carries the rings j fired in ((k-1)/10, k/10],
    # i.e. 24 (k-1) < 10 j <= 24 k: 2 or 3 per frame (the first, at t = 0, the one fired with it)
    counts = [len(f.sonar) for f in frames]
    fired = [sum(1 for j in range(40) if 24 * (k - 1) < 10 * j <= 24 * k) for k in range(12)]
    assert counts == fired
    assert counts[0] == 1 and set(counts[1:]) == {2, 3}
    assert sum(counts) == source.simulator.sonar_readings  # none dropped, none repeated
    for prev, frame in itertools.pairwise(frames):
        times = [r.timestamp for r in frame.sonar]
        assert times == sorted(times) and prev.time < times[0] and times[-1] <= frame.time


def test_scan_frames_carry_the_same_readings_as_the_event_stream() -> None:
    """Reference: the same seed through ``frames: event`` (every sensor event its own frame);
    each ring keeps its own time and the odometry of its own instant, not the scan's."""

    def run(every: str, frames: int) -> list:
        opts = SimulatorSourceOptions(world="office_floor", seed=3, frames=every, max_frames=frames)
        ctx = SetupContext(rng=np.random.default_rng(0))
        return list(smartloc_sources()[0].create(opts, ctx).frames())

    events = [(f.time, f.odometry, f.sonar[0]) for f in run("event", 220) if f.sonar]
    by_scan = run("scan", 60)
    carried = [r for f in by_scan for r in f.sonar]
    n = len(carried)
    assert n > 100
    for (time, odometry, want), got in zip(events[:n], carried, strict=True):
        assert got.timestamp == time and got.odometry == odometry
        np.testing.assert_array_equal(got.ranges, want.ranges)
    moved = [r for f in by_scan for r in f.sonar if r.odometry != f.odometry]
    assert len(moved) > n // 2  # the robot drives between a ring and its scan frame


def test_run_seed_decides_the_simulation() -> None:
    spec = smartloc_sources()[0]
    opts = SimulatorSourceOptions(world="office_floor", max_frames=30)

    def last(seed: int) -> tuple:
        src = spec.create(opts, SetupContext(rng=np.random.default_rng(seed)))
        return tuple(list(src.frames())[-1].odometry)

    assert last(1) == last(1) != last(2)


def test_the_net_drives_the_simulated_robot(tmp_path: Path) -> None:
    """Scripted paper figures: NotLocSucc keeps the robot exploring, LocSucc makes it plan."""
    figures = REPO / "configs" / "paper" / "paper.figures.yaml"
    config = tmp_path / "sim_loop.yaml"
    config.write_text(
        textwrap.dedent(
            f"""\
            format: 1
            name: sim_loop
            net: smart_localization
            source:
              plugin: simulator
              options: {{world: exhibition_hall, people: 5}}
            localizers:
              - plugin: replay_figures
                options: {{path: {figures}}}
              - plugin: dead_reckoning
            pose_sources: {{localizer: replay_figures, odometry: dead_reckoning}}
            monitors:
              - plugin: smart_monitors
            behaviours:
              - plugin: motion
              - plugin: pose_source
              - plugin: update_gate
              - plugin: speech
                options: {{speak: false}}
              - plugin: samples
            seed: 3
            """
        ),
        encoding="utf-8",
    )
    registry = build_registry()
    loaded = load_config(config, registry)
    runtime = Runtime(loaded, registry, world_map=load_world_map(loaded), seed=None)
    source = open_source(loaded, runtime)
    assert isinstance(source, SimulatorSource)
    runtime.run(source, steps=8)
    modes = [c.mode for c in source.commands]
    # Fig. 8 (a), (b): NotLocSucc -> random exploration; (c): LocSucc -> planned motion
    assert modes[0] == "random"
    assert "planned" in modes
    assert source.simulator.scans >= 8
    assert source.simulator.mode == modes[-1]


def test_source_options_carry_scenario_events() -> None:
    spec = smartloc_sources()[0]
    opts = SimulatorSourceOptions.model_validate(
        {
            "world": "corridor",
            "max_frames": 25,
            "world_events": False,
            "events": [{"kind": "kidnap", "time_s": 1.0, "to": [30.0, 1.0, 0.0]}],
        }
    )
    source = spec.create(opts, SetupContext(rng=np.random.default_rng(0)))
    frames = list(source.frames())
    assert frames[-1].truth is not None and frames[-1].truth.x > 29.0
    assert source.simulator.kidnaps == 1


@settings(max_examples=25, deadline=None)
@given(
    laser_hz=st.integers(1, 40),
    sonar_hz=st.integers(1, 60),
    seed=st.integers(0, 2**16),
)
def test_scan_frames_pass_on_every_ring_whatever_the_rates(
    laser_hz: int, sonar_hz: int, seed: int
) -> None:
    """Property: the rings of the scan frames are exactly the event stream's, in order, each
    in the frame ending its interval (previous scan, this scan]."""
    from smartloc.sim.sensors import LaserOptions, SonarOptions
    from smartloc.sim.simulator import SimOptions, Simulator
    from smartloc.sim.world import load_world

    world = load_world("corridor")
    opts = SimOptions(laser=LaserOptions(rate_hz=laser_hz), sonar=SonarOptions(rate_hz=sonar_hz))
    frames = 12
    scans = list(SimulatorSource(Simulator(world, opts, seed=seed), "scan", frames).frames())
    # the reference: the same simulation stepped event by event up to the last scan frame
    sim = Simulator(world, opts, seed=seed)
    stream = []
    while (event := sim.step()).time <= scans[-1].time + 1e-9:
        stream.extend(event.sonar)
    carried = [r for f in scans for r in f.sonar]
    assert [r.timestamp for r in carried] == [r.timestamp for r in stream]
    assert all(a.odometry == b.odometry for a, b in zip(carried, stream, strict=True))
    previous = -math.inf
    for f in scans:
        assert all(previous < r.timestamp <= f.time for r in f.sonar)
        previous = f.time
