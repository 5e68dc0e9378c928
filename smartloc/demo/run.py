"""The demo run: the robot config and the scenario through the ordinary runtime, closed loop.

:func:`prepare_demo` loads the robot config and the scenario (default: the bundled pair of the
world, :data:`DEMO_WORLDS`: ``exhibition_hall.robot.yaml`` and
``exhibition_hall.scenario.yaml`` unless another world with a bundled demo is asked for, such
as ``office_floor``; a world without one runs under the hall's pair with the world swapped),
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
of ``smartloc run`` draws it, so one seed replays the whole run. ``sim_seed`` fixes the
simulator's seed instead (``smartloc bench lem-demo`` runs two configs in the same simulated
world that way). A scenario's ``start: random`` is drawn from the simulator's seed.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from smartloc.demo.scenario import (
    DemoScenario,
    apply_scenario,
    draw_start,
    load_scenario,
)
from smartloc.demo.story import LemContext, Story, tell_story
from smartloc.errors import ConfigError, Diagnostic
from smartloc.registry import Registry, build_registry
from smartloc.runtime import CycleRecord, LoadedConfig, Runtime, load_config
from smartloc.runtime.setup import source_generator
from smartloc.sim.simulator import Simulator
from smartloc.sim.source import SimulatorSource, SimulatorSourceOptions
from smartloc.sim.world import SimWorld, load_world

__all__ = [
    "DEFAULT_WORLD",
    "DEMO_WORLDS",
    "DemoResult",
    "DemoRun",
    "bundled_config_path",
    "bundled_scenario_path",
    "lem_context",
    "prepare_demo",
    "run_demo",
    "start_pose",
]

#: The world of ``smartloc demo`` without ``--world``.
DEFAULT_WORLD = "exhibition_hall"

#: Bundled worlds with a demo of their own: world name -> (robot config, scenario), files of
#: this package. The hall: a crowd (Fig. 9), then a kidnapping; the office floor: LEM seeds MCL.
DEMO_WORLDS: Mapping[str, tuple[str, str]] = MappingProxyType(
    {
        "exhibition_hall": ("exhibition_hall.robot.yaml", "exhibition_hall.scenario.yaml"),
        "office_floor": ("office_floor.robot.yaml", "office_floor.scenario.yaml"),
    }
)

#: Stream of the simulator's seed that a random start is drawn from.
_START_STREAM = 0x57A27


def _bundled(name: str) -> Path:
    return Path(str(resources.files("smartloc.demo").joinpath(name)))


def _demo_world(world: str | None) -> str:
    return world if world is not None and world in DEMO_WORLDS else DEFAULT_WORLD


def bundled_config_path(world: str | None = None) -> Path:
    """The robot config shipped with a world's demo (inside the package: works from a wheel).

    Args:
        world: A world of :data:`DEMO_WORLDS` (default, or any other name: the hall's).
    """
    return _bundled(DEMO_WORLDS[_demo_world(world)][0])


def bundled_scenario_path(world: str | None = None) -> Path:
    """The scenario shipped with a world's demo.

    Args:
        world: A world of :data:`DEMO_WORLDS` (default, or any other name: the hall's).
    """
    return _bundled(DEMO_WORLDS[_demo_world(world)][1])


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
        start: The robot's start pose (x m, y m, heading deg).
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
    start: tuple[float, float, float]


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


def start_pose(
    scenario: DemoScenario, world: SimWorld, sim_seed: int
) -> tuple[float, float, float] | None:
    """The start a scenario asks for: ``start: random`` drawn from the simulator's seed.

    Args:
        scenario: The scenario.
        world: The world it runs in.
        sim_seed: The simulator's seed.

    Returns:
        ``(x m, y m, heading deg)`` for a random start, else ``None`` (the scenario's fixed
        start or the world's, as :func:`~smartloc.demo.scenario.apply_scenario` applies).
    """
    if scenario.start != "random":
        return None
    rng = np.random.default_rng(np.random.SeedSequence([sim_seed, _START_STREAM]))
    return draw_start(world, scenario.start_clearance_m, rng)


#: Where a world without a demo of its own is shown how to get one.
_OWN_WORLD_DOC = "docs/simulator.md, 'The demo in your own world'"


def _check_people(
    loaded: LoadedConfig, opts: SimulatorSourceOptions, world: SimWorld, *, borrowed: bool
) -> None:
    most = world.model.people.max_count
    if opts.people is not None and opts.people > most:
        where = str(loaded.path) if loaded.path is not None else "<config>"
        hint = f"give a config for this world (--config) with `people: {most}` or fewer"
        if borrowed:
            hint = (
                f"world {world.name!r} has no demo of its own, so the hall's config was used:"
                f" copy {where}, set `world:` to your world file and `people: {most}` or fewer"
                f" in its source options, and give it with --config ({_OWN_WORLD_DOC})"
            )
        raise ConfigError.single(
            f"the config asks for {opts.people} people but world {world.name!r} has room for"
            f" 0..{most}",
            file=where,
            path=("source", "options", "people"),
            hint=hint,
        )


def _load_scenario_for(path: Path, world: SimWorld, *, borrowed: bool) -> DemoScenario:
    """The scenario, with a last line saying why the hall's one was read for another world."""
    try:
        return load_scenario(path, world)
    except ConfigError as exc:
        if not borrowed:
            raise
        why = Diagnostic(
            f"world {world.name!r} has no demo of its own, so the hall's scenario was used",
            file=str(path),
            hint="write a scenario for your world (crowds, kidnaps, duration) and give it with"
            f" --scenario ({_OWN_WORLD_DOC})",
        )
        raise ConfigError([*exc.diagnostics, why], exc.summary) from None


def prepare_demo(
    config: str | Path | LoadedConfig | None = None,
    scenario: str | Path | None = None,
    *,
    world: str | None = None,
    seed: int | None = None,
    sim_seed: int | None = None,
    registry: Registry | None = None,
) -> DemoRun:
    """Load the config and scenario and wire the closed loop.

    Args:
        config: A robot config file whose source is the simulator, or such a config already
            resolved (default: the bundled one of ``world`` when it has a demo in
            :data:`DEMO_WORLDS`, else the hall's).
        scenario: A scenario file (default: the bundled one of the world the demo runs in,
            i.e. ``world`` or else the config's, when it has a demo; else the hall's).
        world: A bundled world name or world file replacing the config's (default: keep it).
        seed: Overrides the config's seed.
        sim_seed: Fixes the simulator's seed (default: the config's, else drawn from the
            run's seed).
        registry: The plugins (default: :func:`smartloc.registry.build_registry`).

    Returns:
        The prepared run.

    Raises:
        ConfigError: The config, the scenario or the world is invalid, the config's source
            is not the simulator, or it asks for more people than the world holds (every
            problem located).
        NetFileError: The config's net is invalid.
        PluginError: A part could not be built.
    """
    registry = registry if registry is not None else build_registry()
    if isinstance(config, LoadedConfig):
        loaded = config
        config_path = loaded.path if loaded.path is not None else Path("<config>")
    else:
        config_path = Path(config) if config is not None else bundled_config_path(world)
        loaded = load_config(config_path, registry)
    opts = _simulator_options(loaded)
    name = world if world is not None else opts.world
    scenario_path = Path(scenario) if scenario is not None else bundled_scenario_path(name)
    candidate = Path(name)
    if world is None and not candidate.is_absolute():
        candidate = loaded.base_dir / candidate
    base = load_world(candidate if candidate.is_file() else name)
    # a world without a bundled demo runs under the hall's config and scenario unless given
    own = name in DEMO_WORLDS
    _check_people(loaded, opts, base, borrowed=config is None and not own)
    story_scenario = _load_scenario_for(scenario_path, base, borrowed=scenario is None and not own)
    run_seed = loaded.config.seed if seed is None else seed
    if sim_seed is None:
        sim_seed = (
            opts.seed
            if opts.seed is not None
            else int(source_generator(loaded, run_seed).integers(0, 2**31 - 1))
        )
    sim_world = apply_scenario(base, story_scenario, start_pose(story_scenario, base, sim_seed))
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
        start=sim_world.model.robot.start,
    )


def lem_context(demo: DemoRun) -> LemContext | None:
    """The subdivisions and seedings of a run with a ``seed`` behaviour (else ``None``).

    Args:
        demo: A prepared (or finished) demo.

    Returns:
        The world's convex subdivisions and the seedings so far, for the story's LEM chapter.
    """
    from smartloc_behaviours import SeedBehaviour

    seeders = [p.obj for p, _ in demo.runtime.behaviours if isinstance(p.obj, SeedBehaviour)]
    if not seeders:
        return None
    return LemContext(
        subdivisions=tuple((c.id, c.polygon) for c in demo.world.cells),
        seedings=tuple((cycle, region) for s in seeders for cycle, region, _ in s.seedings),
    )


def _summary(
    demo: DemoRun,
    story: Story,
    records: list[dict[str, Any]],
    seconds: float,
    lem: LemContext | None,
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
        "start": list(demo.start),
        "seconds": round(seconds, 3),
        "cycles_per_s": round(len(records) / seconds, 1) if seconds > 0 else None,
        "pose_sources": dict(sources),
        "faults": faults,
        "distance_m": sim.distance_m,
        "bumps": sim.bumps,
        "kidnaps": sim.kidnaps,
        "story": story.to_json(),
        **({} if lem is None else {"lem_context": lem.to_json()}),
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
    lem = lem_context(demo)
    story = tell_story(records, demo.scenario, lem)
    summary = _summary(demo, story, records, seconds, lem)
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
