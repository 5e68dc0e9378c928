"""The simulator as the ``simulator`` source of ``smartloc run``: the net drives the robot."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from smartloc.hookspecs import SetupContext
from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config, load_world_map, open_source
from smartloc.sim.source import SimulatorSource, SimulatorSourceOptions, smartloc_sources
from smartloc.sources import ClosedLoopSource

REPO = Path(__file__).resolve().parents[2]


def test_source_yields_scan_frames_with_the_latest_sonar() -> None:
    spec = smartloc_sources()[0]
    assert spec.name == "simulator"
    opts = SimulatorSourceOptions(world="corridor", max_frames=12)
    source = spec.create(opts, SetupContext(rng=np.random.default_rng(0)))
    assert isinstance(source, ClosedLoopSource)
    frames = list(source.frames())
    assert len(frames) == 12
    assert all(f.scan is not None for f in frames)
    assert all(f.sonar is not None and f.sonar.shape == (16,) for f in frames)
    assert [round(f.time, 9) for f in frames] == [round(k / 10, 9) for k in range(12)]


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
