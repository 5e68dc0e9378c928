"""The smart-localization cycle (DESIGN §7), run over any input source.

Every frame: the localizers predict with the odometry motion; unless the marking says
``update: skip`` they update with the scan; the monitors turn the figures into events; the
engine dispatches the events in order, each followed by the closure; the behaviours carry out
the actions of the stable marking; the published pose comes from the source the marking names
(the primary localizer when absolute, the odometry localizer — chained from the last absolute
fix, its covariance growing — when relative, none when unknown). Every cycle becomes one
:class:`~smartloc.runtime.record.CycleRecord`.

Plugins are isolated (:mod:`smartloc.runtime.faults`): a localizer that raises or returns a
malformed estimate raises ``LocalizerFault`` that cycle, a failing monitor ``MonitorFault``;
behaviour, observer and source-command failures are recorded. The run goes on.
"""

from __future__ import annotations

import difflib
import inspect
import logging
import math
import time
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field, replace
from functools import partial
from typing import Any

import numpy as np

from smartloc.errors import InputFileError, PluginError
from smartloc.hookspecs import (
    Behaviour,
    CycleView,
    Estimate,
    Localizer,
    Monitor,
    MonitorOutput,
    PoseSource,
    Region,
    RegionSeedable,
    SampleMode,
    SetupContext,
)
from smartloc.net import engine
from smartloc.net.compiled import CompiledNet, compile_net
from smartloc.net.model import ActionValue
from smartloc.registry import Registry
from smartloc.runtime.config import LoadedConfig, ResolvedPart
from smartloc.runtime.faults import (
    LOCALIZER_FAULT,
    MONITOR_FAULT,
    Fault,
    FaultKind,
    check_estimate,
    check_monitor_output,
    guarded,
    log_fault,
    raised_at,
)
from smartloc.runtime.record import CycleRecord, RunHeader, RunWriter, file_sha256
from smartloc.se2 import Pose2D
from smartloc.sources import ClosedLoopSource, Frame, InputSource, MotionCommand

__all__ = ["RunResult", "Runtime", "RuntimeControl", "with_laser_mounting"]

_LOG = logging.getLogger("smartloc.runtime")
_ZERO = Pose2D(0.0, 0.0, 0.0)


@dataclass
class RuntimeControl:
    """The :class:`~smartloc.hookspecs.Control` the behaviours act through.

    Attributes:
        update_enabled: Whether the next cycle's sensor update runs.
        pose_source: Where the published pose comes from.
        motion: The motion last requested.
        said: Messages said during the current cycle.
        region_seed: Seeds the region-seedable localizers in a region, returning their names.
        regions: The regions the localizers located this cycle, by localizer name.
    """

    sample_switch: Callable[[SampleMode], None]
    region_seed: Callable[[Region], tuple[str, ...]] | None = None
    regions: dict[str, Region] = field(default_factory=dict)
    update_enabled: bool = True
    pose_source: PoseSource = "none"
    motion: MotionCommand | None = None
    said: list[str] = field(default_factory=list)
    current_cycle: int = -1

    @property
    def cycle(self) -> int:
        """The current 0-based cycle number (-1 at start-up)."""
        return self.current_cycle

    def request_motion(self, command: MotionCommand) -> None:
        """Remember the motion to send to a closed-loop source after this cycle."""
        self.motion = command

    def set_update(self, enabled: bool) -> None:
        """Enable or skip the sensor update from the next cycle on."""
        self.update_enabled = bool(enabled)

    def set_pose_source(self, source: PoseSource) -> None:
        """Choose the published pose's source for this cycle."""
        self.pose_source = source

    def set_sample_mode(self, mode: SampleMode) -> None:
        """Switch every localizer's sample regime."""
        self.sample_switch(mode)

    def say(self, text: str) -> None:
        """Record a message to people."""
        self.said.append(text)

    def located_regions(self) -> Mapping[str, Region]:
        """The regions the localizers located this cycle, by localizer config name."""
        return dict(self.regions)

    def seed_in_region(self, region: Region) -> tuple[str, ...]:
        """Seed every region-seedable localizer inside ``region``; their names."""
        if self.region_seed is None:
            return ()
        return self.region_seed(region)


@dataclass(frozen=True)
class _Part:
    name: str
    plugin: str
    obj: Any


@dataclass(frozen=True)
class RunResult:
    """What a run did.

    Attributes:
        cycles: Cycles run.
        faults: Plugin faults isolated.
        marking: The final stable marking.
        seconds: Wall-clock time of the cycles.
        records: The cycle records (when kept).
    """

    cycles: int
    faults: int
    marking: Mapping[str, int]
    seconds: float
    records: tuple[CycleRecord, ...] = ()


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def _compose(a: Pose2D, b: Pose2D) -> Pose2D:
    """``a ⊕ b`` for single poses in plain floats (the cycle's hot path; see smartloc.se2)."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return Pose2D(a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], _wrap(a[2] + b[2]))


def _between(a: Pose2D, b: Pose2D) -> Pose2D:
    """``a⁻¹ ⊕ b`` for single poses in plain floats."""
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    return Pose2D(c * dx + s * dy, -s * dx + c * dy, _wrap(b[2] - a[2]))


def _checked_estimate(part: _Part) -> Estimate:
    return check_estimate(part.obj.estimate(), f"localizer {part.name}")


def _checked_output(part: _Part, view: CycleView) -> MonitorOutput:
    return check_monitor_output(part.obj.evaluate(view), f"monitor {part.name}")


def with_laser_mounting(frame: Frame, offset: Pose2D | None) -> Frame:
    """The frame with ``offset`` as the laser mounting of a scan that has none (all zero).

    A log or a frames file may not say where the laser sits; the robot config's
    ``sensors.laser.offset`` then holds for every part alike (MCL, the monitors' ray casts,
    LEM, a map built from the scans), not only for those that read it from their context.

    Args:
        frame: A frame.
        offset: The config's mounting, or ``None`` for none.

    Returns:
        The frame, with the mounting on its scan where the scan had none.
    """
    scan = frame.scan
    if offset is None or scan is None or any(scan.laser_offset):
        return frame
    return replace(frame, scan=replace(scan, laser_offset=offset))


def _undeclared_event_message(
    monitor: str,
    plugin: str,
    event: str,
    declared: frozenset[str],
    net_events: frozenset[str],
    net_name: str,
) -> str:
    """The warning for an event a monitor raised without declaring it in its ``MonitorSpec``.

    Args:
        monitor: The monitor's config name.
        plugin: Its plugin.
        event: The event it raised.
        declared: The events its spec declares.
        net_events: The events that label transitions of the run's net.
        net_name: The net's name.

    Returns:
        One line: what happened, whether the net reacts to it, and the fix (with a
        did-you-mean among the declared and the net's events).
    """
    listed = ", ".join(sorted(declared)) if declared else "none"
    effect = (
        f"it labels a transition of net {net_name}"
        if event in net_events
        else f"it labels no transition of net {net_name}, so it changes nothing"
    )
    close = difflib.get_close_matches(event, sorted(declared | net_events), n=1)
    guess = f"did you mean {close[0]!r}? " if close and close[0] != event else ""
    return (
        f"monitor {monitor} (plugin {plugin}) raised event {event!r}, which its MonitorSpec"
        f" does not declare (declared: {listed}); {effect} (hint: {guess}list every event the"
        " monitor may raise in MonitorSpec(events=...), see docs/plugins.md; warned once)"
    )


def _culprit(exc: BaseException, registry: Registry, hook: str) -> str:
    """The plugin whose hook implementation raised ``exc`` (from the traceback)."""
    codes = {
        impl.function.__code__: impl.plugin_name
        for impl in getattr(registry.pm.hook, hook).get_hookimpls()
        if hasattr(impl.function, "__code__")
    }
    tb = exc.__traceback__
    found = "unknown"
    while tb is not None:
        if tb.tb_frame.f_code in codes:
            found = codes[tb.tb_frame.f_code]
        tb = tb.tb_next
    return found


def _method_signature(protocol: type, name: str) -> str:
    """``name(arg, ...)`` of a protocol method, without ``self``, for a hint."""
    try:
        params = list(inspect.signature(getattr(protocol, name)).parameters)
    except (TypeError, ValueError):  # pragma: no cover - protocols here are plain methods
        return name
    return f"{name}({', '.join(p for p in params if p != 'self')})"


class Runtime:
    """Runs the cycle for a resolved robot config.

    Args:
        loaded: The resolved config (:func:`smartloc.runtime.config.load_config`).
        registry: The plugins.
        world_map: The map (an occupancy grid), or ``None``.
        seed: Overrides the config's seed.

    Raises:
        PluginError: A part's factory failed or built an object without the protocol's
            methods (start-up errors are not isolated: the config is wrong).
    """

    def __init__(
        self,
        loaded: LoadedConfig,
        registry: Registry,
        *,
        world_map: Any = None,
        seed: int | None = None,
    ) -> None:
        self.loaded = loaded
        self.registry = registry
        self.world_map = world_map
        self.seed = loaded.config.seed if seed is None else seed
        self.cnet: CompiledNet = compile_net(loaded.net)
        self.bound = loaded.config.closure_bound
        laser = loaded.config.sensors.laser
        #: The config's laser mounting, given to scans that carry none of their own.
        self._laser_offset = Pose2D(*laser.offset) if any(laser.offset) else None
        parts = (*loaded.localizers, *loaded.monitors, *loaded.behaviours)
        rngs = [
            np.random.default_rng(s)
            for s in np.random.SeedSequence(self.seed).spawn(len(parts) + 1)
        ]
        self.source_rng = rngs[-1]
        self._context = {
            p.name + "/" + str(i): SetupContext(
                rng=rngs[i],
                world_map=world_map,
                laser_offset=Pose2D(*laser.offset),
                laser_max_range=laser.max_range,
                base_dir=loaded.base_dir,
                log=logging.getLogger(f"smartloc.plugin.{p.name}"),
            )
            for i, p in enumerate(parts)
        }
        keys = list(self._context)
        n_loc, n_mon = len(loaded.localizers), len(loaded.monitors)
        self.localizers = [
            self._build(p, self._context[keys[i]], Localizer, "localizer")
            for i, p in enumerate(loaded.localizers)
        ]
        self.monitors = [
            self._build(p, self._context[keys[n_loc + i]], Monitor, "monitor")
            for i, p in enumerate(loaded.monitors)
        ]
        self._declared_events = {p.name: frozenset(p.provided.spec.events) for p in loaded.monitors}
        self._net_events = frozenset(loaded.net.events)
        self._undeclared_warned: set[tuple[str, str]] = set()
        self.behaviours = [
            (
                self._build(p, self._context[keys[n_loc + n_mon + i]], Behaviour, "behaviour"),
                tuple(p.provided.spec.actions),
            )
            for i, p in enumerate(loaded.behaviours)
        ]
        self.control = RuntimeControl(
            sample_switch=self._switch_samples, region_seed=self._seed_region
        )
        self.marking: engine.Marking = engine.initial_marking(self.cnet)
        self.cycle = 0
        self._faults: list[Fault] = []
        self._logged_faults: set[str] = set()
        self._prev_odometry: Pose2D | None = None
        self._last_pose: Pose2D | None = None
        self._actions_cache: dict[engine.Marking, list[Mapping[str, ActionValue]]] = {}
        self._started = False
        self.start_step: engine.Step | None = None
        self._has_observer = {
            name: bool(getattr(registry.pm.hook, name).get_hookimpls())
            for name in (
                "smartloc_cycle_start",
                "smartloc_event_dispatched",
                "smartloc_transition_fired",
                "smartloc_cycle_end",
            )
        }

    # ----------------------------------------------------------------- construction

    def _build(self, part: ResolvedPart, ctx: SetupContext, protocol: type, kind: str) -> _Part:
        try:
            obj = part.provided.spec.create(part.options, ctx)
        except PluginError:
            raise
        except InputFileError as exc:  # a file its options name: keep the located problems
            raise type(exc)(
                exc.diagnostics,
                f"{kind} {part.name!r} (plugin {part.provided.plugin!r}) could not be created:"
                f" {exc.summary}",
            ) from exc
        except Exception as exc:
            raise PluginError(
                f"{kind} {part.name!r} (plugin {part.provided.plugin!r}) could not be created:"
                f" {type(exc).__name__}: {exc}"
            ) from exc
        if not isinstance(obj, protocol):
            missing = [m for m in dir(protocol) if not m.startswith("_") and not hasattr(obj, m)]
            raise PluginError(
                f"{kind} {part.name!r} (plugin {part.provided.plugin!r}) is not a"
                f" {protocol.__name__}: missing {', '.join(missing) or 'methods'} (hint: add"
                f" {'; '.join(_method_signature(protocol, m) for m in missing) or 'them'} to"
                f" {type(obj).__name__}; the {protocol.__name__} protocol is in docs/plugins.md,"
                " 'The parts plugins build')"
            )
        return _Part(part.name, part.provided.plugin, obj)

    # ----------------------------------------------------------------- helpers

    def _switch_samples(self, mode: SampleMode) -> None:
        for part in self.localizers:
            guarded(
                partial(part.obj.set_sample_mode, mode),
                kind="localizer",
                part=part.name,
                plugin=part.plugin,
                stage="set_sample_mode",
                faults=self._faults,
                logged=self._logged_faults,
            )

    def _seed_region(self, region: Region) -> tuple[str, ...]:
        seeded: list[str] = []
        for part in self.localizers:
            if not isinstance(part.obj, RegionSeedable):
                continue
            placed = self._call(
                part, "localizer", "seed_in_region", partial(part.obj.seed_in_region, region)
            )
            if placed is not None:
                seeded.append(part.name)
        return tuple(seeded)

    def _observe(self, hook: str, **kwargs: Any) -> None:
        if not self._has_observer[hook]:
            return
        try:
            getattr(self.registry.pm.hook, hook)(**kwargs)
        except Exception as exc:
            plugin = _culprit(exc, self.registry, hook)
            fault = Fault(
                "observer", hook, plugin, hook, f"{type(exc).__name__}: {exc}", raised_at(exc)
            )
            self._faults.append(fault)
            log_fault(fault, self._logged_faults)

    def _notify_step(self, cycle: int, step: engine.Step) -> None:
        for event, fired in step.by_event:
            self._observe("smartloc_event_dispatched", cycle=cycle, event=event, fired=fired)
            for t in fired:
                self._observe("smartloc_transition_fired", cycle=cycle, transition=t, event=event)

    def _actions(self, marking: engine.Marking) -> list[Mapping[str, ActionValue]]:
        cached = self._actions_cache.get(marking)
        if cached is not None:
            return cached
        merged: dict[str, ActionValue] = {}
        for place, tokens in zip(self.cnet.places, marking, strict=True):
            if tokens > 0:
                merged.update(self.loaded.net.actions.get(place, {}))
        per: list[Mapping[str, ActionValue]] = [
            {a: merged[a] for a in actions if a in merged} for _, actions in self.behaviours
        ]
        self._actions_cache[marking] = per
        return per

    def _apply_behaviours(self) -> None:
        for (part, _), actions in zip(self.behaviours, self._actions(self.marking), strict=True):
            guarded(
                partial(part.obj.apply, actions, self.control),
                kind="behaviour",
                part=part.name,
                plugin=part.plugin,
                stage="apply",
                faults=self._faults,
                logged=self._logged_faults,
            )

    def _call(self, part: _Part, kind: FaultKind, stage: str, fn: Callable[[], Any]) -> Any:
        return guarded(
            fn,
            kind=kind,
            part=part.name,
            plugin=part.plugin,
            stage=stage,
            faults=self._faults,
            logged=self._logged_faults,
        )

    def _mounted(self, frame: Frame) -> Frame:
        return with_laser_mounting(frame, self._laser_offset)

    def _check_declared(self, part: _Part, events: tuple[str, ...]) -> None:
        """Warn once per event a monitor raises but its spec does not declare."""
        declared = self._declared_events.get(part.name, frozenset())
        for event in events:
            if event in declared or (part.name, event) in self._undeclared_warned:
                continue
            self._undeclared_warned.add((part.name, event))
            _LOG.warning(
                "%s",
                _undeclared_event_message(
                    part.name, part.plugin, event, declared, self._net_events, self.cnet.net.name
                ),
            )

    def marking_dict(self, marking: engine.Marking | None = None) -> dict[str, int]:
        """A marking (default: the current one) as ``{place: tokens}``, marked places only."""
        m = self.marking if marking is None else marking
        return {p: int(n) for p, n in zip(self.cnet.places, m, strict=True) if n}

    # ----------------------------------------------------------------- the cycle

    def start(self) -> engine.Step:
        """Start-up: the closure of the initial marking, then its actions."""
        step = engine.start(self.cnet, bound=self.bound)
        self.marking = step.marking
        self.start_step = step
        self._notify_step(-1, step)
        self._apply_behaviours()
        self._faults.clear()
        self.control.said.clear()
        self._started = True
        return step

    def step(self, frame: Frame) -> CycleRecord:
        """Run one cycle on a frame.

        Args:
            frame: The sensor frame.

        Returns:
            The cycle's record.

        Raises:
            LivelockError: The net's closure does not terminate (a net error, not a plugin's).
        """
        if not self._started:
            self.start()
        frame = self._mounted(frame)
        cycle = self.cycle
        self.control.current_cycle = cycle
        self.control.said.clear()
        faults = self._faults
        faults.clear()
        self._observe("smartloc_cycle_start", cycle=cycle, frame=frame)

        motion = (
            _ZERO if self._prev_odometry is None else _between(self._prev_odometry, frame.odometry)
        )
        self._prev_odometry = frame.odometry
        for part in self.localizers:
            self._call(part, "localizer", "predict", partial(part.obj.predict, motion, frame))
        updated = self.control.update_enabled and frame.scan is not None
        if updated and frame.scan is not None:
            scan = frame.scan
            for part in self.localizers:
                if any(f.part == part.name and f.kind == "localizer" for f in faults):
                    continue  # it failed to predict: do not update a broken belief
                self._call(
                    part, "localizer", "update", partial(part.obj.update, scan, self.world_map)
                )
        estimates: dict[str, Estimate] = {}
        for part in self.localizers:
            if any(f.part == part.name and f.kind == "localizer" for f in faults):
                continue
            est = self._call(
                part,
                "localizer",
                "estimate",
                partial(_checked_estimate, part),
            )
            if est is not None:
                estimates[part.name] = est
        self.control.regions = {
            name: est.region for name, est in estimates.items() if est.region is not None
        }
        events: list[str] = []
        if any(f.kind == "localizer" for f in faults):
            events.append(LOCALIZER_FAULT)

        primary = estimates.get(self.loaded.primary)
        figures: dict[str, float] = dict(primary.figures) if primary is not None else {}
        for name, est in estimates.items():
            if name != self.loaded.primary:
                for key, value in est.figures.items():
                    figures[f"{name}.{key}"] = value
        predicted = None if self._last_pose is None else _compose(self._last_pose, motion)
        products: dict[str, object] = {}
        prev_marking = self.marking_dict()
        monitor_failed = False
        for part in self.monitors:
            view = CycleView(
                cycle=cycle,
                frame=frame,
                updated=updated,
                estimate=primary,
                estimates=estimates,
                figures=figures,
                predicted_pose=predicted,
                marking=prev_marking,
                world_map=self.world_map,
                products=products,
            )
            out = self._call(
                part,
                "monitor",
                "evaluate",
                partial(_checked_output, part, view),
            )
            if out is None:
                monitor_failed = True
                continue
            self._check_declared(part, out.events)
            events.extend(out.events)
            figures = {**figures, **out.figures}
        if monitor_failed:
            events.append(MONITOR_FAULT)

        step = engine.run_cycle(self.cnet, self.marking, events, bound=self.bound)
        self.marking = step.marking
        self._notify_step(cycle, step)
        self._apply_behaviours()

        requested = self.control.pose_source
        pose, cov, used = self._publish(requested, estimates)
        if pose is not None:
            self._last_pose = pose
        inputs: dict[str, Any] = {
            "odometry": list(frame.odometry),
            "n_beams": None if frame.scan is None else frame.scan.n_beams,
            "n_valid": None if frame.scan is None else int(np.count_nonzero(frame.scan.valid)),
            "sonar": len(frame.sonar),
            "truth": None if frame.truth is None else list(frame.truth),
        }
        record = CycleRecord(
            cycle=cycle,
            time=frame.time,
            inputs=inputs,
            updated=updated,
            update_next=self.control.update_enabled,
            figures=figures,
            events=tuple(events),
            fired=step.by_event,
            marking=self.marking_dict(),
            pose=None if pose is None else (pose.x, pose.y, pose.theta),
            pose_source=used,
            covariance=None if cov is None else tuple(tuple(float(v) for v in r) for r in cov),
            motion=None if self.control.motion is None else self.control.motion.to_json(),
            said=tuple(self.control.said),
            faults=tuple(f.to_json() for f in faults),
            extra={} if used == requested else {"pose_source_requested": requested},
        )
        self._observe("smartloc_cycle_end", cycle=cycle, record=record.to_json())
        self.cycle += 1
        return record

    def _publish(
        self, requested: PoseSource, estimates: Mapping[str, Estimate]
    ) -> tuple[Pose2D | None, Any, str]:
        odo_name = self.loaded.odometry
        if requested == "localizer":
            est = estimates.get(self.loaded.primary)
            if est is not None:
                if odo_name is not None and odo_name != self.loaded.primary:
                    for part in self.localizers:
                        if part.name == odo_name:
                            self._call(
                                part,
                                "localizer",
                                "anchor",
                                partial(part.obj.anchor, est.pose, est.covariance),
                            )
                return est.pose, est.covariance, "localizer"
            requested = "odometry"  # the localizer failed this cycle: fall back
        if requested == "odometry" and odo_name is not None:
            est = estimates.get(odo_name)
            if est is not None:
                return est.pose, est.covariance, "odometry"
        return None, None, "none"

    # ----------------------------------------------------------------- a whole run

    def header(self) -> RunHeader:
        """The run record's header (after :meth:`start`)."""
        if not self._started:
            self.start()
        assert self.start_step is not None
        return RunHeader(
            net=str(self.loaded.net_path),
            net_sha256=file_sha256(self.loaded.net_path),
            config=None if self.loaded.path is None else str(self.loaded.path),
            seed=self.seed,
            start_marking=self.marking_dict(self.start_step.marking),
            start_fired=self.start_step.fired,
        )

    def run(
        self,
        source: InputSource,
        *,
        steps: int | None = None,
        writer: RunWriter | None = None,
        keep_records: bool = False,
        on_cycle: Callable[[CycleRecord], None] | None = None,
    ) -> RunResult:
        """Run cycles over a source until it ends or ``steps`` cycles ran.

        Args:
            source: The input source; a :class:`~smartloc.sources.ClosedLoopSource` receives
                the requested motion after each cycle.
            steps: Stop after this many cycles (``None``: until the source ends).
            writer: Where the record lines go (the header is written first).
            keep_records: Return the records in the result.
            on_cycle: Called with each record (progress displays).

        Returns:
            What the run did.
        """
        if writer is not None:
            writer.header(self.header())
        elif not self._started:
            self.start()
        closed_loop = isinstance(source, ClosedLoopSource)
        records: list[CycleRecord] = []
        n_faults = 0
        n = 0
        t0 = time.perf_counter()
        frames: Iterator[Frame] = source.frames()
        try:
            while steps is None or n < steps:
                frame = next(frames, None)  # no frame is taken past the last step
                if frame is None:
                    break
                record = self.step(frame)
                n += 1
                n_faults += len(record.faults)
                if writer is not None:
                    writer.cycle(record)
                if keep_records:
                    records.append(record)
                if on_cycle is not None:
                    on_cycle(record)
                if closed_loop and self.control.motion is not None:
                    command = self.control.motion
                    cl: ClosedLoopSource = source  # type: ignore[assignment]
                    try:
                        cl.command(command)
                    except Exception as exc:
                        _LOG.warning("source: command %s failed: %s", command.mode, exc)
        finally:
            source.close()
        return RunResult(
            cycles=n,
            faults=n_faults,
            marking=self.marking_dict(),
            seconds=time.perf_counter() - t0,
            records=tuple(records),
        )
