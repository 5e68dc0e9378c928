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

The scenario replaces the world's own scripted events, so the story is the scenario's alone.
The judging thresholds are the issue's simulation bars; they are [S] for this project (issue
6) and configurable here.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from smartloc.errors import ConfigError, Diagnostic
from smartloc.sim.world import CrowdEvent, KidnapEvent, SimWorld, build_world
from smartloc.yamlfile import LocatedYaml, load_yaml, validate_located

__all__ = [
    "CrowdSpec",
    "DemoScenario",
    "JudgeOptions",
    "KidnapSpec",
    "apply_scenario",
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
    for i, kidnap in enumerate(scenario.kidnaps):
        x, y, _ = kidnap.to
        if world.clearance_at(x, y) < radius:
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
    scenario = validate_located(DemoScenario, doc, error_cls=ConfigError)
    if world is not None:
        diags: Iterable[Diagnostic] = scenario_world_diagnostics(scenario, world)
        located = [doc.located(d, at_key=True) for d in diags]
        if located:
            raise ConfigError(located)
    return scenario


def apply_scenario(world: SimWorld, scenario: DemoScenario) -> SimWorld:
    """The world with its scripted events replaced by the scenario's.

    Args:
        world: A loaded world.
        scenario: The scenario.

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
    model = world.model.model_copy(update={"events": events})
    return build_world(model, source=world.source)
