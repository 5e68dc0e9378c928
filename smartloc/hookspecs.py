"""The plugin hooks of smartloc (pluggy project name ``smartloc``) and the types they use.

A plugin is any module or object with functions marked ``@smartloc.hookimpl`` whose names are
hooks of this module. It is found through the ``smartloc`` entry-point group (the built-in
plugins in ``plugins/`` are registered exactly that way). Four families of hooks:

- **providers** — :func:`smartloc_localizers`, :func:`smartloc_monitors`,
  :func:`smartloc_behaviours`, :func:`smartloc_sources` return *specs*: a name, a pydantic
  options model (so the plugin's block in a robot config is validated with file/line/column
  errors) and a factory;
- **observers** — :func:`smartloc_cycle_start`, :func:`smartloc_event_dispatched`,
  :func:`smartloc_transition_fired`, :func:`smartloc_cycle_end` see the cycle as it runs
  (logging, live views, metrics); their return values are ignored.

The objects the factories build follow the protocols below: :class:`Localizer` (predict with
the odometry motion, update with a scan and the map, estimate with pose, covariance, samples
and figures), :class:`Monitor` (figures in, events out) and :class:`Behaviour` (carries out the
actions of the marked places through a :class:`Control`). See ``docs/plugins.md``.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping, MutableMapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Generic, Literal, Protocol, TypeVar, runtime_checkable

import numpy as np
import numpy.typing as npt
import pluggy
from pydantic import BaseModel, ConfigDict

from smartloc import hookimpl as _hookimpl
from smartloc.io.records import LaserScan
from smartloc.net.model import ActionValue
from smartloc.se2 import Pose2D
from smartloc.sources import Frame, InputSource, MotionCommand

__all__ = [
    "PROJECT_NAME",
    "Behaviour",
    "BehaviourSpec",
    "Control",
    "CycleView",
    "Estimate",
    "Localizer",
    "LocalizerSpec",
    "Monitor",
    "MonitorOutput",
    "MonitorSpec",
    "NoOptions",
    "PoseSource",
    "Region",
    "RegionControl",
    "RegionSeedable",
    "SampleMode",
    "SetupContext",
    "SourceSpec",
    "WeightedRegions",
    "hookimpl",
    "hookspec",
    "smartloc_behaviours",
    "smartloc_cycle_end",
    "smartloc_cycle_start",
    "smartloc_event_dispatched",
    "smartloc_localizers",
    "smartloc_monitors",
    "smartloc_sources",
    "smartloc_transition_fired",
]

#: The pluggy project name and the entry-point group plugins register under.
PROJECT_NAME = "smartloc"

hookspec = pluggy.HookspecMarker(PROJECT_NAME)
"""Marks a function of this module as a hook specification."""

#: Marks a plugin function as the implementation of the hook with the same name (the same
#: marker as ``smartloc.hookimpl``).
hookimpl = _hookimpl

FloatArray = npt.NDArray[np.float64]

#: The sample-count regimes a localizer switches between (``samples:`` action).
SampleMode = Literal["global", "tracking"]

#: Where the published pose comes from (``pose_source:`` action).
PoseSource = Literal["localizer", "odometry", "none"]

O = TypeVar("O", bound=BaseModel)  # noqa: E741 - the conventional name for "options"


class NoOptions(BaseModel):
    """Options model of a plugin part that takes no options (an empty block)."""

    model_config = ConfigDict(extra="forbid", frozen=True)


# --------------------------------------------------------------------------- shared values


@dataclass(frozen=True)
class SetupContext:
    """What a factory gets besides its options when the runtime builds a plugin part.

    Attributes:
        rng: The generator this part must draw all its randomness from (derived from the run's
            seed and the part's position in the config, so runs replay exactly).
        world_map: The map the run localizes against (a ``smartloc.maps`` occupancy grid), or
            ``None`` when the config names no map.
        laser_offset: The laser's mounting pose on the robot (base_link -> laser).
        laser_max_range: The laser's maximum range, metres, when the config states it.
        base_dir: The folder of the robot config file; relative paths in options resolve
            against it.
        log: The logger the part should write to (``smartloc.plugin.<name>``).
    """

    rng: np.random.Generator
    world_map: Any = None
    laser_offset: Pose2D = field(default_factory=lambda: Pose2D(0.0, 0.0, 0.0))
    laser_max_range: float | None = None
    base_dir: Path = field(default_factory=Path.cwd)
    log: logging.Logger = field(default_factory=lambda: logging.getLogger("smartloc.plugin"))


@dataclass(frozen=True, eq=False)
class Region:
    """A map region a localizer has located the robot in (e.g. a LEM subdivision).

    Attributes:
        id: The region's name (the subdivision id of the LEM set).
        polygon: ``(K, 2)`` vertices (K >= 3) of a simple polygon in the map frame, metres, in
            order, without a repeated closing vertex.
    """

    id: str
    polygon: FloatArray


@runtime_checkable
class WeightedRegions(Protocol):
    """Optional region capability: weighted parts, a posterior over several map regions.

    A localizer may publish such a region (LEM's ``SubdivisionPosterior``); a seeding
    localizer (MCL) and the ``seed`` behaviour read it.

    The region's own ``id`` and ``polygon`` stay the most probable part (so a consumer that
    does not know parts sees a plain region); ``parts`` are the regions and
    ``part_weights`` their (not necessarily normalised) non-negative weights.
    """

    @property
    def parts(self) -> tuple[Region, ...]:
        """The regions, most probable first."""
        ...

    @property
    def part_weights(self) -> FloatArray:
        """``(len(parts),)`` non-negative weights, one per part."""
        ...


@dataclass(frozen=True, eq=False)
class Estimate:
    """A localizer's belief after a cycle.

    Attributes:
        pose: The pose estimate in the map frame (for MCL the maximum-probability sample).
        covariance: ``(3, 3)`` covariance of (x, y, theta), m² / rad².
        samples: ``(N, 3)`` particle poses, when the localizer has samples.
        weights: ``(N,)`` normalised particle weights, when it has samples.
        figures: Quality figures of the cycle, by name: ``v_s_mm2`` (sample spread v(s) in
            mm²), ``v_s_m2`` (m²), ``reliability`` and ``corruption`` (fractions in [0, 1]),
            ``n_samples``, ... Monitors read them; the run record stores them.
        region: The region the localizer has located the robot in, when it localizes by
            regions and one is located this cycle (the ``lem`` localizer's subdivision);
            ``None`` otherwise. The ``seed`` behaviour seeds sample-based localizers in it.
    """

    pose: Pose2D
    covariance: FloatArray
    samples: FloatArray | None = None
    weights: FloatArray | None = None
    figures: Mapping[str, float] = field(default_factory=dict)
    region: Region | None = None


@dataclass(frozen=True, eq=False)
class CycleView:
    """What monitors see of one cycle (after predict and update).

    Attributes:
        cycle: 0-based cycle number.
        frame: The sensor frame of the cycle.
        updated: True when the localizers were updated with the scan this cycle (False when
            the marking said ``update: skip`` or there was no scan).
        estimate: The primary localizer's estimate, or ``None`` when it failed this cycle.
        estimates: Every localizer's estimate by config name (failed ones are absent).
        figures: The figures so far: the primary estimate's, then those added by the
            monitors that ran before this one.
        predicted_pose: The odometry-predicted pose: the last published pose composed with this
            cycle's odometry motion (``None`` before the first published pose).
        marking: The stable marking of the previous cycle, ``{place: tokens}`` (marked only).
        world_map: The map of the run, or ``None``.
        products: Values monitors share within the cycle (e.g. ``hough_gate.lines``); a monitor
            may add its own under a key prefixed with its name.
    """

    cycle: int
    frame: Frame
    updated: bool
    estimate: Estimate | None
    estimates: Mapping[str, Estimate]
    figures: Mapping[str, float]
    predicted_pose: Pose2D | None
    marking: Mapping[str, int]
    world_map: Any = None
    products: MutableMapping[str, object] = field(default_factory=dict)


@dataclass(frozen=True)
class MonitorOutput:
    """What a monitor found in a cycle.

    Attributes:
        events: Events to dispatch, in order (e.g. ``("NotLocSucc", "Obstacles")``).
        figures: Figures it computed (recorded, and seen by the monitors after it).
    """

    events: tuple[str, ...] = ()
    figures: Mapping[str, float] = field(default_factory=dict)


# --------------------------------------------------------------------------- part protocols


@runtime_checkable
class Localizer(Protocol):
    """A pose estimator (MCL, dead reckoning, figures replay, ...)."""

    def predict(self, motion: Pose2D, frame: Frame) -> None:
        """Move the belief by the odometry motion of this cycle.

        Args:
            motion: Relative odometry motion since the previous frame, in the robot frame
                of the previous frame (``between(previous odometry, odometry)``).
            frame: The current frame (time, odometry, sensors).
        """
        ...

    def update(self, scan: LaserScan, world_map: Any) -> None:
        """Correct the belief with a scan against the map (``None`` when the run has none)."""
        ...

    def estimate(self) -> Estimate:
        """The current estimate: pose, covariance, samples and figures."""
        ...

    def set_sample_mode(self, mode: SampleMode) -> None:
        """Switch between global localization (many samples) and tracking (fewer)."""
        ...

    def anchor(self, pose: Pose2D, covariance: FloatArray) -> None:
        """Restart the belief at a known pose (an absolute fix from another localizer)."""
        ...


@runtime_checkable
class RegionSeedable(Protocol):
    """Optional localizer capability: restart the belief uniformly inside a region."""

    def seed_in_region(self, region: Region) -> int:
        """Replace the samples by ones uniform inside ``region``'s polygon, uniform heading.

        Returns:
            The number of samples placed.
        """
        ...


@runtime_checkable
class Monitor(Protocol):
    """Turns a cycle's figures into events."""

    def evaluate(self, view: CycleView) -> MonitorOutput:
        """Look at the cycle and return the events to raise and the figures computed."""
        ...


@runtime_checkable
class Control(Protocol):
    """What behaviours act through; the runtime implements it."""

    @property
    def cycle(self) -> int:
        """The current 0-based cycle number."""
        ...

    def request_motion(self, command: MotionCommand) -> None:
        """Ask the robot (a closed-loop source) for a motion mode from the next frame."""
        ...

    def set_update(self, enabled: bool) -> None:
        """Enable or skip the localizers' sensor update from the next cycle on."""
        ...

    def set_pose_source(self, source: PoseSource) -> None:
        """Choose where this cycle's published pose comes from."""
        ...

    def set_sample_mode(self, mode: SampleMode) -> None:
        """Switch every localizer's sample regime."""
        ...

    def say(self, text: str) -> None:
        """Record (and, when a speech behaviour voices it, speak) a message to people."""
        ...


@runtime_checkable
class RegionControl(Control, Protocol):
    """Optional extension of :class:`Control` for region seeding (the runtime implements it).

    A behaviour that needs it checks ``isinstance(control, RegionControl)`` and reports a
    clear error otherwise, so plain ``Control`` implementations stay valid.
    """

    def located_regions(self) -> Mapping[str, Region]:
        """The regions the localizers located this cycle, by localizer config name."""
        ...

    def seed_in_region(self, region: Region) -> tuple[str, ...]:
        """Seed every :class:`RegionSeedable` localizer inside ``region``.

        Returns:
            The config names of the localizers that were seeded.
        """
        ...


@runtime_checkable
class Behaviour(Protocol):
    """Carries out place actions of the stable marking."""

    def apply(self, actions: Mapping[str, ActionValue], control: Control) -> None:
        """Carry out the stable marking's actions through ``control``; called every cycle.

        Args:
            actions: The merged actions of the marked places, restricted to the action names
                this behaviour declared (``{"motion": "random", "say": "..."}``).
            control: The runtime's control interface.
        """
        ...


# --------------------------------------------------------------------------- provider specs


@dataclass(frozen=True)
class LocalizerSpec(Generic[O]):
    """A localizer a plugin provides.

    Attributes:
        name: Name used in robot configs (``plugin: <name>``), unique over all plugins.
        options_model: Pydantic model of its options block (``extra="forbid"``).
        create: Factory ``(options, context) -> Localizer``.
        description: One line for ``smartloc plugins``.
    """

    name: str
    options_model: type[O]
    create: Callable[[O, SetupContext], Localizer]
    description: str = ""


@dataclass(frozen=True)
class MonitorSpec(Generic[O]):
    """A monitor a plugin provides.

    Attributes:
        name: Name used in robot configs, unique over all plugins.
        options_model: Pydantic model of its options block (thresholds, ...).
        create: Factory ``(options, context) -> Monitor``.
        events: Every event the monitor may raise (checked against the net at start-up).
        description: One line for ``smartloc plugins``.
    """

    name: str
    options_model: type[O]
    create: Callable[[O, SetupContext], Monitor]
    events: tuple[str, ...] = ()
    description: str = ""


@dataclass(frozen=True)
class BehaviourSpec(Generic[O]):
    """A behaviour a plugin provides.

    Attributes:
        name: Name used in robot configs, unique over all plugins.
        options_model: Pydantic model of its options block.
        create: Factory ``(options, context) -> Behaviour``.
        actions: The place-action names it carries out (e.g. ``("motion", "say")``).
        description: One line for ``smartloc plugins``.
        values: For actions whose value is one of a few words, the allowed words (e.g.
            ``{"motion": ("random", "planned", "stop")}``); the config loader checks the net's
            actions against them before the run starts.
    """

    name: str
    options_model: type[O]
    create: Callable[[O, SetupContext], Behaviour]
    actions: tuple[str, ...] = ()
    description: str = ""
    values: Mapping[str, tuple[str, ...]] = field(default_factory=dict)


@dataclass(frozen=True)
class SourceSpec(Generic[O]):
    """An input source a plugin provides (a recorded log reader, a simulator, a robot).

    Attributes:
        name: Name used in the config's ``source`` block, unique over all plugins.
        options_model: Pydantic model of the source block's options.
        create: Factory ``(options, context) -> InputSource`` (or a ``ClosedLoopSource``).
        description: One line for ``smartloc plugins``.
    """

    name: str
    options_model: type[O]
    create: Callable[[O, SetupContext], InputSource]
    description: str = ""


# --------------------------------------------------------------------------- the hooks


@hookspec
def smartloc_localizers() -> Sequence[LocalizerSpec[Any]]:
    """Provide localizers.

    Signature: ``smartloc_localizers() -> Sequence[LocalizerSpec[Any]]``

    Returns:
        The localizer specs this plugin provides (may be empty).
    """
    raise AssertionError("hook specification; never called")  # pragma: no cover


@hookspec
def smartloc_monitors() -> Sequence[MonitorSpec[Any]]:
    """Provide monitors that turn a cycle's figures into events.

    Signature: ``smartloc_monitors() -> Sequence[MonitorSpec[Any]]``

    Returns:
        The monitor specs this plugin provides (may be empty).
    """
    raise AssertionError("hook specification; never called")  # pragma: no cover


@hookspec
def smartloc_behaviours() -> Sequence[BehaviourSpec[Any]]:
    """Provide behaviours that carry out place actions.

    Signature: ``smartloc_behaviours() -> Sequence[BehaviourSpec[Any]]``

    Returns:
        The behaviour specs this plugin provides (may be empty).
    """
    raise AssertionError("hook specification; never called")  # pragma: no cover


@hookspec
def smartloc_sources() -> Sequence[SourceSpec[Any]]:
    """Provide input sources (recorded logs, simulators, robot adapters).

    Signature: ``smartloc_sources() -> Sequence[SourceSpec[Any]]``

    Returns:
        The source specs this plugin provides (may be empty).
    """
    raise AssertionError("hook specification; never called")  # pragma: no cover


@hookspec
def smartloc_cycle_start(cycle: int, frame: Frame) -> None:
    """Observe the start of a cycle, before the localizers predict.

    Signature: ``smartloc_cycle_start(cycle: int, frame: Frame) -> None``

    Args:
        cycle: 0-based cycle number.
        frame: The cycle's sensor frame.
    """


@hookspec
def smartloc_event_dispatched(cycle: int, event: str | None, fired: tuple[str, ...]) -> None:
    """Observe one dispatch (or the start-up closure) and the transitions it fired.

    Signature: ``smartloc_event_dispatched(cycle: int, event: str | None,
    fired: tuple[str, ...]) -> None``

    Args:
        cycle: 0-based cycle number (-1 for the start-up closure).
        event: The event dispatched, ``None`` for the start-up closure.
        fired: The transition ids fired by the event and its closure, in firing order.
    """


@hookspec
def smartloc_transition_fired(cycle: int, transition: str, event: str | None) -> None:
    """Observe one transition firing.

    Signature: ``smartloc_transition_fired(cycle: int, transition: str,
    event: str | None) -> None``

    Args:
        cycle: 0-based cycle number (-1 for the start-up closure).
        transition: The transition id.
        event: The event whose dispatch (or closure) fired it; ``None`` at start-up.
    """


@hookspec
def smartloc_cycle_end(cycle: int, record: Mapping[str, Any]) -> None:
    """Observe the end of a cycle with its full record (the JSON line written to the run).

    Signature: ``smartloc_cycle_end(cycle: int, record: Mapping[str, Any]) -> None``

    Args:
        cycle: 0-based cycle number.
        record: The cycle record (see ``docs/runtime.md``): time, inputs, figures, events,
            fired transitions, marking, published pose and its source, faults.
    """
