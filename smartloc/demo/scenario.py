"""The demo scenario: what happens to the robot, when, and how the run is judged.

A scenario file is YAML, validated like every input file (file, line, column and key path on
every problem)::

    format: 1
    name: fig9_and_kidnap
    duration_s: 66                # simulated seconds (10 laser scans, so 10 cycles, a second)
    crowds:                       # people leave their routes and surround the robot
      - {time_s: 15, duration_s: 20, count: 10, distance_m: 0.8}
    kidnaps:                      # the robot is carried elsewhere; odometry does not notice
      - {time_s: 50, to: [5.0, 28.5, 90]}
    judge: {tolerance_m: 0.5, localize_within_cycles: 40, recover_within_cycles: 60}
    start: world                  # or random (drawn per seed), or [x, y, heading deg]

The scenario replaces the world's own scripted events, so the story is the scenario's alone.
``start: random`` puts the robot at a pose drawn from the simulator's seed: uniform over the
world's free space at least ``start_clearance_m`` from any wall and, when the world has convex
subdivisions, inside one of them, with a uniform heading (:func:`draw_start`).
The judging thresholds are the issue's simulation bars; they are [S] for this project (issue
6) and configurable here.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from smartloc.errors import ConfigError, Diagnostic
from smartloc.filekinds import other_kind
from smartloc.sim.geometry import point_in_polygon
from smartloc.sim.world import (
    CrowdEvent,
    KidnapEvent,
    SimWorld,
    build_world,
    crowd_too_large,
    inside_building,
)
from smartloc.yamlfile import LocatedYaml, load_yaml, validate_located

__all__ = [
    "CrowdSpec",
    "DemoScenario",
    "JudgeOptions",
    "KidnapSpec",
    "apply_scenario",
    "draw_start",
    "load_scenario",
    "scenario_world_diagnostics",
]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class CrowdSpec(_Model):
    """A crowd gathering round the robot (the paper's Fig. 9 situation)."""

    time_s: float = Field(ge=0, description="When the people start converging, seconds.")
    duration_s: float = Field(gt=0, description="How long they stay round the robot, seconds.")
    count: int = Field(ge=1, description="How many people gather (the nearest ones).")
    distance_m: float = Field(
        0.8, gt=0, description="Distance of the people's centres from the robot, metres."
    )


class KidnapSpec(_Model):
    """The robot is carried to another pose; its odometry does not notice."""

    time_s: float = Field(ge=0, description="When, seconds.")
    to: tuple[float, float, float] = Field(description="New pose (x m, y m, heading deg).")


class JudgeOptions(_Model):
    """How a run is judged (the issue's simulation bars)."""

    tolerance_m: float = Field(
        0.5, gt=0, description="A published absolute pose is right within this, metres."
    )
    localize_within_cycles: int = Field(
        40, ge=1, description="Bar: the first right absolute pose within this many cycles."
    )
    recover_within_cycles: int = Field(
        60,
        ge=1,
        description="Bar: after a kidnapping, a right absolute pose within this many cycles.",
    )


class DemoScenario(_Model):
    """A demo scenario file."""

    format: Literal[1] = Field(description="File format version; must be 1.")
    name: str = Field("", description="Name of the scenario.")
    description: str = Field("", description="Free text.")
    duration_s: float = Field(gt=0, description="Simulated time to run, seconds.")
    crowds: tuple[CrowdSpec, ...] = Field((), description="Crowds gathering round the robot.")
    kidnaps: tuple[KidnapSpec, ...] = Field((), description="Kidnappings, in any order.")
    judge: JudgeOptions = Field(default_factory=JudgeOptions, description="The bars.")
    start: Literal["world", "random"] | tuple[float, float, float] = Field(
        "world",
        description=(
            "Where the robot starts: 'world' (the world file's robot start), 'random' (drawn"
            " from the simulator's seed, see draw_start) or a pose (x m, y m, heading deg)."
        ),
    )
    start_clearance_m: float = Field(
        0.5, gt=0, description="A random start keeps at least this from any wall, metres [G]."
    )


def scenario_world_diagnostics(scenario: DemoScenario, world: SimWorld) -> list[Diagnostic]:
    """Problems of a scenario in a given world (kidnap targets in walls).

    Args:
        scenario: The scenario.
        world: The world it will run in.

    Returns:
        One diagnostic per problem, with the key path of the offending value.
    """
    out: list[Diagnostic] = []
    radius = world.model.robot.radius_m
    most = world.model.people.max_count
    for i, crowd in enumerate(scenario.crowds):
        if crowd.count > most:
            out.append(crowd_too_large(crowd.count, most, ("crowds", i, "count"), world.name))
    places: list[tuple[tuple[str | int, ...], str, tuple[float, float, float]]] = []
    if isinstance(scenario.start, tuple):
        places.append((("start",), "start", scenario.start))
    places.extend(
        (("kidnaps", i, "to"), "kidnap target", k.to) for i, k in enumerate(scenario.kidnaps)
    )
    inside = inside_building(world) if places else None
    outside: set[tuple[str | int, ...]] = set()
    for path, what, (x, y, _) in places:
        if inside is not None and not inside(x, y):
            outside.add(path)
            xmin, ymin, xmax, ymax = world.bounds
            out.append(
                Diagnostic(
                    f"{what} ({x}, {y}) is outside the walls of world {world.name!r} (it spans"
                    f" x {xmin:g}..{xmax:g} m, y {ymin:g}..{ymax:g} m)",
                    path=path,
                    hint="choose a free place inside the walls (see `smartloc world render`);"
                    " a scenario written for another world does not fit this one",
                )
            )
    if isinstance(scenario.start, tuple) and ("start",) not in outside:
        x, y, _ = scenario.start
        if world.clearance_at(x, y) < radius:
            out.append(
                Diagnostic(
                    f"start ({x}, {y}) is within the robot's radius ({radius} m) of a wall of"
                    f" world {world.name!r}",
                    path=("start",),
                    hint="start the robot in free space (see `smartloc world render`)",
                )
            )
    for i, kidnap in enumerate(scenario.kidnaps):
        x, y, _ = kidnap.to
        if ("kidnaps", i, "to") not in outside and world.clearance_at(x, y) < radius:
            out.append(
                Diagnostic(
                    f"kidnap target ({x}, {y}) is within the robot's radius ({radius} m) of a"
                    f" wall of world {world.name!r}",
                    path=("kidnaps", i, "to"),
                    hint="carry the robot into free space (see `smartloc world render`)",
                )
            )
    return out


def load_scenario(path: str | Path, world: SimWorld | None = None) -> DemoScenario:
    """Load and validate a scenario file.

    Args:
        path: The YAML file.
        world: When given, the kidnap targets are checked against it too.

    Returns:
        The validated scenario.

    Raises:
        ConfigError: Every problem found, located in the file.
    """
    doc: LocatedYaml = load_yaml(Path(path), error_cls=ConfigError)
    try:
        scenario = validate_located(DemoScenario, doc, error_cls=ConfigError)
    except ConfigError as exc:  # a net scenario, a net, a config: the first line says so
        wrong_kind = other_kind(doc.data, "demo scenario", file=str(path))
        if wrong_kind is None:
            raise
        raise ConfigError([wrong_kind, *exc.diagnostics]) from None
    if world is not None:
        diags: Iterable[Diagnostic] = scenario_world_diagnostics(scenario, world)
        located = [doc.located(d, at_key=True) for d in diags]
        if located:
            raise ConfigError(located)
    return scenario


#: Candidate draws before a random start gives up (the free space is then too small).
_START_TRIES = 100_000


def draw_start(
    world: SimWorld, clearance_m: float, rng: np.random.Generator
) -> tuple[float, float, float]:
    """A random start pose: uniform over the free space, clear of walls, inside a subdivision.

    Args:
        world: The world.
        clearance_m: Least distance from any wall or obstacle, metres.
        rng: The generator to draw from.

    Returns:
        ``(x m, y m, heading deg)``.

    Raises:
        ConfigError: No such pose was found (the clearance is too large for the world).
    """
    xmin, ymin, xmax, ymax = world.bounds
    polys = [c.polygon for c in world.cells]
    for _ in range(_START_TRIES):
        x = float(xmin + (xmax - xmin) * rng.random())
        y = float(ymin + (ymax - ymin) * rng.random())
        if world.clearance_at(x, y) < clearance_m:
            continue
        if polys and not any(bool(point_in_polygon([[x, y]], p)[0]) for p in polys):
            continue
        return (x, y, float(rng.uniform(-180.0, 180.0)))
    raise ConfigError.single(
        f"no start pose {clearance_m} m clear of the walls in world {world.name!r}",
        file=world.source or "<world>",
        path=("start_clearance_m",),
        hint="lower start_clearance_m in the scenario",
    )


def apply_scenario(
    world: SimWorld,
    scenario: DemoScenario,
    start: tuple[float, float, float] | None = None,
) -> SimWorld:
    """The world with its scripted events replaced by the scenario's.

    Args:
        world: A loaded world.
        scenario: The scenario.
        start: The robot's start pose (x m, y m, heading deg) replacing the world's
            (default: the scenario's fixed start, else the world's).

    Returns:
        A new world (the given one is unchanged).
    """
    events: list[CrowdEvent | KidnapEvent] = [
        CrowdEvent(
            kind="crowd",
            time_s=c.time_s,
            duration_s=c.duration_s,
            count=c.count,
            distance_m=c.distance_m,
        )
        for c in scenario.crowds
    ]
    events.extend(KidnapEvent(kind="kidnap", time_s=k.time_s, to=k.to) for k in scenario.kidnaps)
    update: dict[str, object] = {"events": events}
    pose = start if start is not None else scenario.start
    if isinstance(pose, tuple):
        update["robot"] = world.model.robot.model_copy(update={"start": pose})
    model = world.model.model_copy(update=update)
    return build_world(model, source=world.source)
