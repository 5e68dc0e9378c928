"""The demo run: the robot config and the scenario through the ordinary runtime, closed loop.

:func:`prepare_demo` loads the robot config (default: the bundled
``exhibition_hall.robot.yaml``) and the scenario (default: ``exhibition_hall.scenario.yaml``),
builds the simulated world with the scenario's crowd and kidnapping in place of the world's own
events, and wires the simulator as the closed-loop input source of a
:class:`~smartloc.runtime.Runtime`. The demo adds no logic of its own: the net's marking
decides the motion, the pose source, the update gating and the speech, as in ``smartloc run``.
:func:`run_demo` runs it, optionally writes the run directory, and reads the story back from
the records (:func:`smartloc.demo.story.tell_story`).

The run directory is the common one of :class:`smartloc.runs.RunDirectory`: ``cycles.jsonl``
(the runtime's record: a header line, then one line per cycle), ``estimate.tum`` (the
published poses, TUM format), ``truth.tum`` (the simulator's true poses), ``summary.json`` (the
run's figures, the story and its checks) and ``report.html``.

Seeds: ``seed`` overrides the config's; the runtime derives every part's generator from it,
and the simulator's seed is drawn from the source generator exactly as the ``simulator`` source
of ``smartloc run`` draws it, so one seed replays the whole run.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from smartloc.demo.scenario import (
    DemoScenario,
    apply_scenario,
    load_scenario,
)
from smartloc.demo.story import Story, tell_story
from smartloc.errors import ConfigError
from smartloc.registry import Registry, build_registry
from smartloc.runtime import CycleRecord, LoadedConfig, Runtime, load_config
from smartloc.runtime.setup import source_generator
from smartloc.sim.simulator import Simulator
from smartloc.sim.source import SimulatorSource, SimulatorSourceOptions
from smartloc.sim.world import SimWorld, load_world

__all__ = [
    "DemoResult",
    "DemoRun",
    "bundled_config_path",
    "bundled_scenario_path",
    "prepare_demo",
    "run_demo",
]

_CONFIG = "exhibition_hall.robot.yaml"
_SCENARIO = "exhibition_hall.scenario.yaml"


def _bundled(name: str) -> Path:
    return Path(str(resources.files("smartloc.demo").joinpath(name)))


def bundled_config_path() -> Path:
    """The robot config shipped with the demo (inside the package, so it works from a wheel)."""
    return _bundled(_CONFIG)


def bundled_scenario_path() -> Path:
    """The scenario shipped with the demo: a crowd (Fig. 9), then a kidnapping."""
    return _bundled(_SCENARIO)


@dataclass
class DemoRun:
    """A demo wired up and ready to run.

    Attributes:
        loaded: The resolved robot config.
        scenario: The scenario.
        world: The world with the scenario's events.
        runtime: The runtime (parts built, not started).
        source: The simulator as the closed-loop source.
        cycles: Cycles the scenario asks for.
        sim_seed: The simulator's seed.
        config_path: The robot config file.
        scenario_path: The scenario file.
    """

    loaded: LoadedConfig
    scenario: DemoScenario
    world: SimWorld
    runtime: Runtime
    source: SimulatorSource
    cycles: int
    sim_seed: int
    config_path: Path
    scenario_path: Path


@dataclass(frozen=True)
class DemoResult:
    """A finished demo run.

    Attributes:
        story: What happened, with the checks.
        summary: The JSON-ready summary (also ``summary.json`` of the run directory).
        records: The cycle records in JSON form.
        out_dir: The run directory, when one was written.
    """

    story: Story
    summary: dict[str, Any]
    records: tuple[dict[str, Any], ...]
    out_dir: Path | None


def _simulator_options(loaded: LoadedConfig) -> SimulatorSourceOptions:
    opts = loaded.source.options
    if not isinstance(opts, SimulatorSourceOptions):
        raise ConfigError.single(
            f"the demo needs the simulator as its input source, not {loaded.source.name!r}",
            file=str(loaded.path) if loaded.path is not None else "<config>",
            path=("source", "plugin"),
            hint="set `source: {plugin: simulator, options: {world: exhibition_hall}}`",
        )
    return opts


def prepare_demo(
    config: str | Path | None = None,
    scenario: str | Path | None = None,
    *,
    world: str | None = None,
    seed: int | None = None,
    registry: Registry | None = None,
) -> DemoRun:
    """Load the config and scenario and wire the closed loop.

    Args:
        config: A robot config whose source is the simulator (default: the bundled one).
        scenario: A scenario file (default: the bundled one).
        world: A bundled world name or world file replacing the config's (default: keep it).
        seed: Overrides the config's seed.
        registry: The plugins (default: :func:`smartloc.registry.build_registry`).

    Returns:
        The prepared run.

    Raises:
        ConfigError: The config, the scenario or the world is invalid, or the config's source
            is not the simulator (every problem located).
        NetFileError: The config's net is invalid.
        PluginError: A part could not be built.
    """
    registry = registry if registry is not None else build_registry()
    config_path = Path(config) if config is not None else bundled_config_path()
    scenario_path = Path(scenario) if scenario is not None else bundled_scenario_path()
    loaded = load_config(config_path, registry)
    opts = _simulator_options(loaded)
    name = world if world is not None else opts.world
    candidate = Path(name)
    if world is None and not candidate.is_absolute():
        candidate = loaded.base_dir / candidate
    base = load_world(candidate if candidate.is_file() else name)
    story_scenario = load_scenario(scenario_path, base)
    sim_world = apply_scenario(base, story_scenario)
    run_seed = loaded.config.seed if seed is None else seed
    sim_seed = (
        opts.seed
        if opts.seed is not None
        else int(source_generator(loaded, run_seed).integers(0, 2**31 - 1))
    )
    sim = Simulator(sim_world, opts.sim, seed=sim_seed, people=opts.people)
    cycles = max(1, round(story_scenario.duration_s * opts.sim.laser.rate_hz))
    source = SimulatorSource(sim, "scan", cycles)
    runtime = Runtime(loaded, registry, world_map=sim.grid, seed=run_seed)
    return DemoRun(
        loaded=loaded,
        scenario=story_scenario,
        world=sim_world,
        runtime=runtime,
        source=source,
        cycles=cycles,
        sim_seed=sim_seed,
        config_path=config_path,
        scenario_path=scenario_path,
    )


def _summary(
    demo: DemoRun, story: Story, records: list[dict[str, Any]], seconds: float
) -> dict[str, Any]:
    sources: Counter[str] = Counter()
    faults = 0
    for r in records:
        sources[r["pose_source"]] += 1
        faults += len(r["faults"])
    from smartloc.runs import summarize_cycles

    sim = demo.source.simulator.summary()
    figures = summarize_cycles(records, wrong_threshold_m=demo.scenario.judge.tolerance_m)
    return {
        **figures,
        "world": demo.world.name,
        "seed": demo.runtime.seed,
        "sim_seed": demo.sim_seed,
        "config": str(demo.config_path),
        "scenario": str(demo.scenario_path),
        "net": str(demo.loaded.net_path),
        "seconds": round(seconds, 3),
        "cycles_per_s": round(len(records) / seconds, 1) if seconds > 0 else None,
        "pose_sources": dict(sources),
        "faults": faults,
        "distance_m": sim.distance_m,
        "bumps": sim.bumps,
        "kidnaps": sim.kidnaps,
        "story": story.to_json(),
    }


def run_demo(
    demo: DemoRun,
    *,
    out_dir: str | Path | None = None,
    overwrite: bool = False,
    on_cycle: Callable[[CycleRecord], None] | None = None,
) -> DemoResult:
    """Run a prepared demo to the end of its scenario.

    Args:
        demo: From :func:`prepare_demo`.
        out_dir: Write the run directory here (:class:`smartloc.runs.RunDirectory`).
        overwrite: Replace an earlier run in ``out_dir`` (otherwise that is an error).
        on_cycle: Called with every cycle record (progress displays).

    Returns:
        The story, the summary and the records.

    Raises:
        OutputDirError: ``out_dir`` is a file, or holds a run and ``overwrite`` is false.
    """
    from smartloc.runs import RunDirectory

    run_dir = RunDirectory(Path(out_dir), overwrite=overwrite) if out_dir is not None else None
    records: list[dict[str, Any]] = []

    def collect(record: CycleRecord) -> None:
        records.append(record.to_json())
        if on_cycle is not None:
            on_cycle(record)

    t0 = time.perf_counter()
    try:
        demo.runtime.run(
            demo.source,
            steps=demo.cycles,
            writer=None if run_dir is None else run_dir.writer,
            on_cycle=collect,
        )
    finally:
        if run_dir is not None:
            run_dir.writer.close()
    seconds = time.perf_counter() - t0
    story = tell_story(records, demo.scenario)
    summary = _summary(demo, story, records, seconds)
    if run_dir is not None:
        files = run_dir.finish(
            records,
            summary,
            grid=demo.source.simulator.grid,
            places=demo.runtime.cnet.places,
            title=f"smartloc demo: {demo.world.name}, seed {demo.runtime.seed}",
        )
        summary["files"] = files
    return DemoResult(
        story=story,
        summary=summary,
        records=tuple(records),
        out_dir=None if run_dir is None else run_dir.path,
    )
