"""Scenario files: event cycles run through the engine, with the stable markings expected.

A scenario is a small YAML file (``nets/scenarios/*.yaml`` ship with smartloc)::

    format: 1
    name: locsucc
    description: The localizer converges; the robot switches to planned motion.
    net: ../smart_localization.yaml    # relative to this file, or a shipped net's name
    start: [P2, P3, P5, P10, P11]        # optional: stable marking after start-up
    cycles:
      - events: [LocSucc, NotObstacles]  # dispatched in this order, each followed by a closure
        expect: [P1, P4, P7, P10, P11]   # optional: places with one token, or {place: tokens}
        fired: [t1, t5, t7, t9]          # optional: transitions fired, in firing order

Cycle 0 of a run is always the start-up closure of the initial marking (it has no events and
may fire nothing); cycle ``i`` is the ``i``-th entry of ``cycles``. An expected marking is
compared exactly: every place not listed must be empty.

Example:
    >>> from smartloc.resources import bundled_nets_dir
    >>> result = run_scenario_file(bundled_nets_dir() / "scenarios" / "locsucc.yaml")
    >>> result.ok, result.cycles[1].marking
    (True, {'P1': 1, 'P4': 1, 'P7': 1, 'P10': 1, 'P11': 1})
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

from smartloc.errors import ConfigError, Diagnostic
from smartloc.filekinds import other_kind
from smartloc.net.compiled import CompiledNet, compile_net
from smartloc.net.engine import (
    DEFAULT_CLOSURE_BOUND,
    Marking,
    marking_to_dict,
    run_cycle,
    start,
)
from smartloc.net.model import Net
from smartloc.resources import bundled_nets_dir, find_bundled_net

__all__ = [
    "CycleResult",
    "Scenario",
    "ScenarioCycle",
    "ScenarioResult",
    "bundled_scenario_names",
    "find_scenario",
    "load_scenario",
    "resolve_scenario_net",
    "run_scenario",
    "run_scenario_file",
]


def _marking_spec(value: Any) -> Any:
    """``[P1, P4]`` -> ``{P1: 1, P4: 1}`` (a place listed twice holds two tokens)."""
    if isinstance(value, list | tuple):
        out: dict[Any, int] = {}
        for item in value:
            out[item] = out.get(item, 0) + 1
        return out
    return value


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class ScenarioCycle(_Model):
    """One runtime cycle of a scenario.

    Attributes:
        events: Events dispatched in order, each followed by a closure.
        expect: The stable marking expected after the cycle (``None``: not checked).
        fired: The transitions expected to fire, in order (``None``: not checked).
        note: Free text shown next to the cycle.
    """

    events: tuple[str, ...] = Field(
        default=(), description="Events of the cycle, in dispatch order."
    )
    expect: dict[str, int] | None = Field(
        None,
        description="Expected stable marking: list of places (one token each) or"
        " mapping place -> tokens (count); unlisted places must be empty.",
    )
    fired: tuple[str, ...] | None = Field(
        None, description="Expected fired transitions, in firing order."
    )
    note: str = Field("", description="Free text shown next to the cycle.")

    @field_validator("expect", mode="before")
    @classmethod
    def _expect_from_list(cls, value: Any) -> Any:
        return _marking_spec(value)


class Scenario(_Model):
    """A scenario file.

    Attributes:
        format: File format version; must be ``1``.
        name: Scenario name (defaults to the file stem).
        description: What the scenario shows.
        net: The net: a path relative to the scenario file, or a shipped net's name.
        start: Expected stable marking after start-up (``None``: not checked).
        cycles: The cycles, in order.
    """

    format: Literal[1] = Field(description="File format version; must be 1.")
    name: str = Field("", description="Scenario name.")
    description: str = Field("", description="What the scenario shows.")
    net: str | None = Field(
        None, description="Net file relative to this file, or a shipped net name."
    )
    start: dict[str, int] | None = Field(
        None, description="Expected stable marking after start-up (places or mapping)."
    )
    cycles: tuple[ScenarioCycle, ...] = Field(default=(), description="The cycles, in order.")

    @field_validator("start", mode="before")
    @classmethod
    def _start_from_list(cls, value: Any) -> Any:
        return _marking_spec(value)


@dataclass(frozen=True)
class CycleResult:
    """What one cycle did.

    Attributes:
        index: 0 for start-up, ``i`` for the ``i``-th scenario cycle.
        events: The events dispatched (empty for start-up).
        fired: Transitions fired, in order.
        by_event: Per event, the transitions its dispatch and closure fired.
        marking: The stable marking reached (marked places only).
        expected: The expected marking, when the scenario gives one.
        expected_fired: The expected firing sequence, when given.
        note: The cycle's note.
    """

    index: int
    events: tuple[str, ...]
    fired: tuple[str, ...]
    by_event: tuple[tuple[str | None, tuple[str, ...]], ...]
    marking: dict[str, int]
    expected: dict[str, int] | None = None
    expected_fired: tuple[str, ...] | None = None
    note: str = ""

    @property
    def ok(self) -> bool:
        """True when every expectation given holds."""
        return not self.problems()

    def problems(self) -> list[str]:
        """What differs from the expectations, in words (empty when all hold)."""
        out: list[str] = []
        if self.expected is not None and self.expected != self.marking:
            missing = [p for p in self.expected if p not in self.marking]
            extra = [p for p in self.marking if p not in self.expected]
            counts = [
                f"{p} holds {self.marking[p]} not {n}"
                for p, n in self.expected.items()
                if p in self.marking and self.marking[p] != n
            ]
            detail = []
            if missing:
                detail.append("missing " + ", ".join(missing))
            if extra:
                detail.append("unexpected " + ", ".join(extra))
            detail.extend(counts)
            out.append(
                f"marking {_fmt_marking(self.marking)}, expected {_fmt_marking(self.expected)}"
                f" ({'; '.join(detail)})"
            )
        if self.expected_fired is not None and self.expected_fired != self.fired:
            out.append(
                f"fired [{', '.join(self.fired)}], expected [{', '.join(self.expected_fired)}]"
            )
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping (``expected`` keys only when the scenario gave them)."""
        out: dict[str, Any] = {
            "cycle": self.index,
            "events": list(self.events),
            "fired": list(self.fired),
            "marking": dict(self.marking),
        }
        if self.expected is not None:
            out["expected"] = dict(self.expected)
        if self.expected_fired is not None:
            out["expected_fired"] = list(self.expected_fired)
        if self.expected is not None or self.expected_fired is not None:
            out["ok"] = self.ok
            out["problems"] = self.problems()
        return out


@dataclass(frozen=True)
class ScenarioResult:
    """A whole run: start-up (cycle 0) then each cycle.

    Attributes:
        name: Scenario name (empty for ad-hoc event lists).
        cycles: Cycle 0 (start-up) and the scenario's cycles.
        final: The last stable marking as an engine marking.
    """

    name: str
    cycles: tuple[CycleResult, ...]
    final: Marking

    @property
    def ok(self) -> bool:
        """True when every cycle meets its expectations."""
        return all(c.ok for c in self.cycles)

    def failures(self) -> list[str]:
        """One line per unmet expectation, naming the cycle and its events."""
        out: list[str] = []
        for c in self.cycles:
            where = (
                "cycle 0 (start-up)"
                if c.index == 0
                else f"cycle {c.index} (events {', '.join(c.events) or 'none'})"
            )
            out.extend(f"{where}: {p}" for p in c.problems())
        return out


def _fmt_marking(m: Mapping[str, int]) -> str:
    return "{" + ", ".join(p if n == 1 else f"{p}:{n}" for p, n in m.items()) + "}"


def _name_checks(net: Net) -> Any:
    places = set(net.place_ids)
    transitions = set(net.transition_ids)
    events = set(net.events)

    def hint(name: str, choices: Iterable[str]) -> str:
        import difflib

        close = difflib.get_close_matches(name, sorted(choices), n=3, cutoff=0.5)
        return f"did you mean {' or '.join(close)}?" if close else ""

    def check(scn: Scenario) -> list[Diagnostic]:
        out: list[Diagnostic] = []

        def marking(spec: Mapping[str, int] | None, path: tuple[str | int, ...]) -> None:
            for p, n in (spec or {}).items():
                if p not in places:
                    out.append(
                        Diagnostic(
                            f"the net has no place {p!r}",
                            path=(*path, p),
                            hint=hint(p, places) or f"places are {', '.join(net.place_ids)}",
                            element=p,
                        )
                    )
                elif n < 0:
                    out.append(Diagnostic(f"token count {n} is negative", path=(*path, p)))

        marking(scn.start, ("start",))
        for i, cyc in enumerate(scn.cycles):
            for j, e in enumerate(cyc.events):
                if e not in events:
                    out.append(
                        Diagnostic(
                            f"the net has no transition for event {e!r}",
                            path=("cycles", i, "events", j),
                            hint=hint(e, events) or f"events are {', '.join(net.events)}",
                        )
                    )
            marking(cyc.expect, ("cycles", i, "expect"))
            for j, t in enumerate(cyc.fired or ()):
                if t not in transitions:
                    out.append(
                        Diagnostic(
                            f"the net has no transition {t!r}",
                            path=("cycles", i, "fired", j),
                            hint=hint(t, transitions),
                            element=t,
                        )
                    )
        return out

    return check


def load_scenario(path: str | Path, *, net: Net | None = None) -> Scenario:
    """Read and validate a scenario file.

    Args:
        path: The YAML file.
        net: When given, every place, event and transition named must exist in it.

    Returns:
        The scenario (``name`` defaults to the file stem).

    Raises:
        ConfigError: The file is unreadable or invalid; each problem has its line and column.
    """
    from smartloc.yamlfile import load_yaml, validate_located

    p = Path(path)
    doc = load_yaml(p, error_cls=ConfigError, defer_duplicates=True)
    try:
        scn = validate_located(
            Scenario,
            doc,
            error_cls=ConfigError,
            checks=_name_checks(net) if net is not None else None,
        )
    except ConfigError as exc:  # a demo scenario, a net, a config: the first line says so
        wrong_kind = other_kind(doc.data, "net scenario", file=str(p))
        if wrong_kind is None:
            raise
        raise ConfigError([wrong_kind, *exc.diagnostics]) from None
    if not scn.name:
        scn = scn.model_copy(update={"name": p.stem})
    return scn


def bundled_scenario_names() -> tuple[str, ...]:
    """Names of the scenarios shipped in ``nets/scenarios`` (sorted)."""
    folder = bundled_nets_dir() / "scenarios"
    return tuple(sorted(f.stem for f in folder.glob("*.yaml")))


def find_scenario(name_or_path: str) -> Path:
    """A scenario file: an existing path, or the name of a shipped scenario.

    Args:
        name_or_path: ``crowd``, ``crowd.yaml`` or a path.

    Returns:
        The file's path.

    Raises:
        ConfigError: Neither a file nor a shipped scenario; lists the shipped ones.
    """
    p = Path(name_or_path)
    if p.is_file():
        return p
    folder = bundled_nets_dir() / "scenarios"
    for candidate in (folder / name_or_path, folder / f"{name_or_path}.yaml"):
        if candidate.is_file():
            return candidate
    import difflib

    names = bundled_scenario_names()
    close = difflib.get_close_matches(name_or_path, names, n=3, cutoff=0.5)
    raise ConfigError.single(
        f"no scenario file or shipped scenario named {name_or_path!r}",
        file=name_or_path,
        hint=(f"did you mean {' or '.join(close)}? " if close else "")
        + f"shipped scenarios: {', '.join(names) or 'none'}",
    )


def resolve_scenario_net(scenario: Scenario, scenario_path: str | Path) -> Path:
    """The net file a scenario names (relative to the scenario file, or a shipped net).

    Args:
        scenario: The scenario.
        scenario_path: Where it was read from.

    Returns:
        The net file.

    Raises:
        ConfigError: The scenario names no net, or a net that does not exist.
    """
    if scenario.net is None:
        raise ConfigError.single(
            "the scenario names no net",
            file=str(scenario_path),
            path=("net",),
            hint="add `net: <file relative to the scenario>` or pass the net explicitly",
        )
    candidate = Path(scenario_path).parent / scenario.net
    if candidate.is_file():
        return candidate
    shipped = find_bundled_net(scenario.net)
    if shipped is not None:
        return shipped
    raise ConfigError.single(
        f"net {scenario.net!r} not found (looked for {candidate} and a shipped net)",
        file=str(scenario_path),
        path=("net",),
        hint="give a path relative to the scenario file, e.g. ../smart_localization.yaml",
    )


def run_scenario(
    cnet: CompiledNet,
    cycles: Iterable[ScenarioCycle | Sequence[str]],
    *,
    name: str = "",
    expect_start: Mapping[str, int] | None = None,
    bound: int = DEFAULT_CLOSURE_BOUND,
) -> ScenarioResult:
    """Run start-up then each cycle through the engine.

    Args:
        cnet: The compiled net.
        cycles: Scenario cycles, or plain event lists (``[["LocSucc", "NotObstacles"]]``).
        name: Name recorded in the result.
        expect_start: Expected stable marking after start-up.
        bound: Closure bound of the engine.

    Returns:
        Cycle 0 (start-up) and one result per cycle, with the expectations attached.

    Raises:
        LivelockError: A closure did not terminate.
    """
    first = start(cnet, bound=bound)
    results = [
        CycleResult(
            index=0,
            events=(),
            fired=first.fired,
            by_event=first.by_event,
            marking=marking_to_dict(cnet, first.marking),
            expected=dict(expect_start) if expect_start is not None else None,
            note="start-up",
        )
    ]
    m = first.marking
    for i, cyc in enumerate(cycles, start=1):
        spec = cyc if isinstance(cyc, ScenarioCycle) else ScenarioCycle(events=tuple(cyc))
        step = run_cycle(cnet, m, spec.events, bound=bound)
        m = step.marking
        results.append(
            CycleResult(
                index=i,
                events=spec.events,
                fired=step.fired,
                by_event=step.by_event,
                marking=marking_to_dict(cnet, m),
                expected=spec.expect,
                expected_fired=spec.fired,
                note=spec.note,
            )
        )
    return ScenarioResult(name=name, cycles=tuple(results), final=m)


def run_scenario_file(path: str | Path, *, net: Net | None = None) -> ScenarioResult:
    """Load a scenario file and run it on its net (or on ``net`` when given).

    Args:
        path: The scenario file.
        net: A net to use instead of the one the scenario names.

    Returns:
        The run.

    Raises:
        ConfigError: The scenario or its net reference is invalid.
        NetFileError: The net file is invalid.
    """
    if net is None:
        from smartloc.net.io import load_net

        raw = load_scenario(path)
        net = load_net(resolve_scenario_net(raw, path))
    scn = load_scenario(path, net=net)
    return run_scenario(compile_net(net), scn.cycles, name=scn.name, expect_start=scn.start)
