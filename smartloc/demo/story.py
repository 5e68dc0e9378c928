"""What happened in a demo run, read from its cycle records (the story and the bars).

Everything here is a pure function of the cycle records in their JSON form (the lines of
``cycles.jsonl``: ``cycle``, ``time``, ``events``, ``pose``, ``pose_source``, ``said``,
``updated``, ``inputs.truth``) and the scenario, so a finished run directory can be judged
again without running anything. Nothing reads place names: the story is told by what the
runtime did (events raised, where the published pose came from, whether the update ran, what
was said), so it holds for any net that drives the same actions.

Chapters:

- **start** — the first ``LocSucc``, the first absolute pose (``pose_source: localizer``) and
  the first *right* absolute pose (within ``judge.tolerance_m`` of the truth);
- **crowd** (one per scenario crowd) — while it stands (from its start time to its end): the
  first ``Obstacles``, the first "Please move back.", the first skipped update, the first
  odometry pose; then *normal again*
  (the first cycle after the crowd's end whose update ran) and *absolute again*; and the number
  of absolute poses published while the crowd stood round the robot that were wrong;
- **kidnap** (one per kidnapping) — the first cycle after it, its detection (the first
  ``NotLocSucc`` from then on) and its recovery (the first right absolute pose after the
  detection), with the cycles it took;
- **lem** (only for a run with a ``seed`` behaviour, e.g. ``nets/lem_then_mcl.yaml``: the LEM
  stage) — the first ``SubdivisionLocated`` and the subdivision LEM reported then (the
  ``lem_best`` figure of ``lem_monitor``), the first seeding and its subdivision (what the
  ``seed`` behaviour reports), each judged against the subdivision holding the true pose, the
  first ``LocSucc`` and the first right absolute pose after the seeding, and the wrong absolute
  poses before the first ``LocSucc``. This chapter also needs the world's subdivisions and the
  seedings (a :class:`LemContext`; ``summary.json`` keeps both, so it can be told again).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from smartloc.demo.scenario import DemoScenario
from smartloc.sim.geometry import point_in_polygon

__all__ = [
    "Check",
    "CrowdChapter",
    "KidnapChapter",
    "LemChapter",
    "LemContext",
    "StartChapter",
    "Story",
    "pose_error",
    "tell_story",
]

Record = Mapping[str, Any]


def pose_error(record: Record) -> float | None:
    """Distance between the published pose and the true pose, metres (``None``: either missing).

    Args:
        record: One cycle record (JSON form).
    """
    pose = record.get("pose")
    truth = (record.get("inputs") or {}).get("truth")
    if pose is None or truth is None:
        return None
    return math.hypot(float(pose[0]) - float(truth[0]), float(pose[1]) - float(truth[1]))


def _absolute(record: Record) -> bool:
    return record.get("pose_source") == "localizer"


def _right(record: Record, tolerance: float) -> bool:
    err = pose_error(record)
    return _absolute(record) and err is not None and err <= tolerance


def _first(records: Iterable[Record], test: Any) -> int | None:
    for r in records:
        if test(r):
            return int(r["cycle"])
    return None


@dataclass(frozen=True)
class Check:
    """One judged fact of the run.

    Attributes:
        name: Short identifier (``crowd[0].no_wrong_absolute``).
        ok: Whether it holds.
        detail: What was measured, for people.
    """

    name: str
    ok: bool
    detail: str

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready mapping."""
        return {"name": self.name, "ok": self.ok, "detail": self.detail}


@dataclass(frozen=True)
class StartChapter:
    """The robot starts lost and localizes.

    Attributes:
        first_locsucc: Cycle of the first ``LocSucc`` (``None``: never).
        first_absolute: Cycle of the first absolute pose.
        first_right_absolute: Cycle of the first absolute pose within the tolerance.
    """

    first_locsucc: int | None
    first_absolute: int | None
    first_right_absolute: int | None


@dataclass(frozen=True)
class CrowdChapter:
    """A crowd gathers and leaves (Fig. 9).

    Attributes:
        start_cycle: First cycle at or after the crowd's start time.
        end_cycle: First cycle at or after its end time (``None``: the run ended before).
        obstacles: First ``Obstacles`` while the crowd stands.
        move_back: First cycle that said "Please move back." (any message) while it stands.
        update_skipped: First cycle whose sensor update was skipped while it stands.
        odometry_pose: First cycle publishing the odometry pose while it stands.
        normal_again: First cycle from the crowd's end on whose update ran, before the next
            scripted event (``None``: none before it).
        absolute_again: First right absolute pose from ``normal_again`` on, before the next
            scripted event.
        absolute_during: Absolute poses published while the crowd stood.
        wrong_absolute_during: Of those, the ones off by more than the tolerance.
        max_error_during: Largest error of any published pose while the crowd stood, metres.
        said: The first message said while it stood (the net's text, e.g. "Please move
            back."), or ``None``.
    """

    start_cycle: int | None
    end_cycle: int | None
    obstacles: int | None
    move_back: int | None
    update_skipped: int | None
    odometry_pose: int | None
    normal_again: int | None
    absolute_again: int | None
    absolute_during: int
    wrong_absolute_during: int
    max_error_during: float | None
    said: str | None = None


@dataclass(frozen=True)
class KidnapChapter:
    """The robot is carried elsewhere; the net notices and localization recovers.

    Attributes:
        kidnap_cycle: First cycle after the kidnapping.
        absolute_before: Whether the cycle before it published an absolute pose (otherwise
            the detection is trivial: the robot was not localized when it was carried off).
        detected: First ``NotLocSucc`` from then on.
        recovered: First right absolute pose after the detection.
        cycles_to_recover: ``recovered - kidnap_cycle`` (``None``: not recovered).
        wrong_absolute_before_recovery: Wrong absolute poses between kidnapping and recovery.
    """

    kidnap_cycle: int | None
    absolute_before: bool
    detected: int | None
    recovered: int | None
    cycles_to_recover: int | None
    wrong_absolute_before_recovery: int


@dataclass(frozen=True)
class LemContext:
    """What the LEM chapter needs beyond the records.

    Attributes:
        subdivisions: The world's convex subdivisions ``(id, (K, 2) polygon)`` in the LEM
            set's order (``lem_best`` indexes them).
        seedings: ``(cycle, subdivision id)`` of every seeding, in order (the ``seed``
            behaviour's ``seedings``).
    """

    subdivisions: tuple[tuple[str, npt.NDArray[np.float64]], ...]
    seedings: tuple[tuple[int, str], ...]

    def holding(self, record: Record) -> str | None:
        """The subdivision holding the record's true position (``None``: none, or no truth)."""
        truth = (record.get("inputs") or {}).get("truth")
        if truth is None:
            return None
        point = [[float(truth[0]), float(truth[1])]]
        for sid, poly in self.subdivisions:
            if bool(point_in_polygon(point, poly)[0]):
                return sid
        return None

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready mapping (subdivision ids only; the polygons are the world's)."""
        return {
            "subdivisions": [sid for sid, _ in self.subdivisions],
            "seedings": [list(s) for s in self.seedings],
        }


@dataclass(frozen=True)
class LemChapter:
    """LEM locates the subdivision, MCL is seeded in it, LocSucc hands over.

    Attributes:
        located: First cycle raising ``SubdivisionLocated`` (``None``: never).
        located_region: The subdivision LEM reported at ``located``.
        located_truth: The subdivision holding the true pose at ``located``.
        seeded: Cycle of the first seeding (``None``: never, e.g. LocSucc came first).
        seeded_region: The subdivision MCL was seeded in.
        seeded_truth: The subdivision holding the true pose at ``seeded``.
        seedings: How many seedings the run had.
        locsucc_after_seeding: First ``LocSucc`` after ``seeded``.
        right_absolute_after_seeding: First right absolute pose after ``seeded``.
        first_locsucc: First ``LocSucc`` of the run.
        wrong_absolute_before_locsucc: Wrong absolute poses before ``first_locsucc``.
    """

    located: int | None
    located_region: str | None
    located_truth: str | None
    seeded: int | None
    seeded_region: str | None
    seeded_truth: str | None
    seedings: int
    locsucc_after_seeding: int | None
    right_absolute_after_seeding: int | None
    first_locsucc: int | None
    wrong_absolute_before_locsucc: int

    @property
    def located_right(self) -> bool | None:
        """Whether LEM's subdivision at ``located`` held the robot (``None``: not located)."""
        if self.located is None:
            return None
        return self.located_region is not None and self.located_region == self.located_truth

    @property
    def seeded_right(self) -> bool | None:
        """Whether MCL was seeded in the subdivision holding the robot (``None``: no seeding)."""
        if self.seeded is None:
            return None
        return self.seeded_region is not None and self.seeded_region == self.seeded_truth

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready mapping (with ``located_right`` and ``seeded_right``)."""
        return {
            **self.__dict__,
            "located_right": self.located_right,
            "seeded_right": self.seeded_right,
        }


@dataclass(frozen=True)
class Story:
    """The whole story of a run and its checks.

    Attributes:
        cycles: Cycles in the run.
        start: How the robot localized.
        crowds: One chapter per scenario crowd.
        kidnaps: One chapter per scenario kidnapping (in time order).
        absolute_cycles: Cycles publishing an absolute pose.
        wrong_absolute: Of those, the ones off by more than the tolerance.
        median_absolute_error_m: Median error of the absolute poses, metres.
        checks: The judged facts (the story happened, the bars hold).
        lem: The LEM stage (``None``: the run had none).
    """

    cycles: int
    start: StartChapter
    crowds: tuple[CrowdChapter, ...]
    kidnaps: tuple[KidnapChapter, ...]
    absolute_cycles: int
    wrong_absolute: int
    median_absolute_error_m: float | None
    checks: tuple[Check, ...] = field(default_factory=tuple)
    lem: LemChapter | None = None

    @property
    def ok(self) -> bool:
        """Whether every check holds."""
        return all(c.ok for c in self.checks)

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready mapping."""
        return {
            "cycles": self.cycles,
            "start": dict(self.start.__dict__),
            "crowds": [dict(c.__dict__) for c in self.crowds],
            "kidnaps": [dict(k.__dict__) for k in self.kidnaps],
            "absolute_cycles": self.absolute_cycles,
            "wrong_absolute": self.wrong_absolute,
            "median_absolute_error_m": self.median_absolute_error_m,
            "lem": None if self.lem is None else self.lem.to_json(),
            "ok": self.ok,
            "checks": [c.to_json() for c in self.checks],
        }


def _crowd_chapter(
    records: Sequence[Record], t0: float, t1: float, tolerance: float, until: float = math.inf
) -> CrowdChapter:
    after = [r for r in records if float(r["time"]) >= t0 - 1e-9]
    during = [r for r in after if float(r["time"]) <= t1 + 1e-9]
    # "normal again" counts only before the next scripted event (a kidnapping that carries
    # the robot away from the crowd must not pass for the crowd having left)
    ended = [r for r in after if t1 - 1e-9 <= float(r["time"]) < until - 1e-9]
    normal = _first(ended, lambda r: bool(r.get("updated")))
    absolute_during = [r for r in during if _absolute(r)]
    errors = [e for e in (pose_error(r) for r in during) if e is not None]
    return CrowdChapter(
        start_cycle=_first(after, lambda r: True),
        end_cycle=_first(ended, lambda r: True),
        obstacles=_first(during, lambda r: "Obstacles" in r.get("events", ())),
        move_back=_first(during, lambda r: bool(r.get("said"))),
        update_skipped=_first(during, lambda r: r.get("updated") is False),
        odometry_pose=_first(during, lambda r: r.get("pose_source") == "odometry"),
        normal_again=normal,
        absolute_again=None
        if normal is None
        else _first(
            (r for r in ended if int(r["cycle"]) >= normal), lambda r: _right(r, tolerance)
        ),
        absolute_during=len(absolute_during),
        wrong_absolute_during=sum(not _right(r, tolerance) for r in absolute_during),
        max_error_during=round(max(errors), 4) if errors else None,
        said=next((str(r["said"][0]) for r in during if r.get("said")), None),
    )


def _kidnap_chapter(
    records: Sequence[Record], time_s: float, until: float, tolerance: float
) -> KidnapChapter:
    after = [r for r in records if time_s - 1e-9 <= float(r["time"]) < until - 1e-9]
    start = _first(after, lambda r: True)
    detected = _first(after, lambda r: "NotLocSucc" in r.get("events", ()))
    recovered = (
        None
        if detected is None
        else _first(
            (r for r in after if int(r["cycle"]) > detected), lambda r: _right(r, tolerance)
        )
    )
    stop = recovered if recovered is not None else math.inf
    wrong = sum(_absolute(r) and not _right(r, tolerance) for r in after if int(r["cycle"]) < stop)
    before = [r for r in records if float(r["time"]) < time_s - 1e-9]
    return KidnapChapter(
        kidnap_cycle=start,
        absolute_before=bool(before) and _absolute(before[-1]),
        detected=detected,
        recovered=recovered,
        cycles_to_recover=None if recovered is None or start is None else recovered - start,
        wrong_absolute_before_recovery=wrong,
    )


def _lem_best(record: Record, context: LemContext) -> str | None:
    j = (record.get("figures") or {}).get("lem_best")
    if j is None or not 0 <= int(j) < len(context.subdivisions):
        return None
    return context.subdivisions[int(j)][0]


def _lem_chapter(records: Sequence[Record], context: LemContext, tolerance: float) -> LemChapter:
    by_cycle = {int(r["cycle"]): r for r in records}
    located = _first(records, lambda r: "SubdivisionLocated" in r.get("events", ()))
    seeded, seeded_region = context.seedings[0] if context.seedings else (None, None)
    after = [] if seeded is None else [r for r in records if int(r["cycle"]) > seeded]
    first_locsucc = _first(records, lambda r: "LocSucc" in r.get("events", ()))
    before = [r for r in records if first_locsucc is None or int(r["cycle"]) < first_locsucc]
    at_located = by_cycle.get(located) if located is not None else None
    at_seeded = by_cycle.get(seeded) if seeded is not None else None
    return LemChapter(
        located=located,
        located_region=None if at_located is None else _lem_best(at_located, context),
        located_truth=None if at_located is None else context.holding(at_located),
        seeded=seeded,
        seeded_region=seeded_region,
        seeded_truth=None if at_seeded is None else context.holding(at_seeded),
        seedings=len(context.seedings),
        locsucc_after_seeding=_first(after, lambda r: "LocSucc" in r.get("events", ())),
        right_absolute_after_seeding=_first(after, lambda r: _right(r, tolerance)),
        first_locsucc=first_locsucc,
        wrong_absolute_before_locsucc=sum(
            _absolute(r) and not _right(r, tolerance) for r in before
        ),
    )


def _lem_checks(lem: LemChapter) -> list[Check]:
    right = {None: "", True: " (right)", False: " (wrong)"}
    return [
        Check(
            "lem.located",
            lem.located is not None,
            f"SubdivisionLocated at cycle {lem.located}: {lem.located_region}"
            f"{right[lem.located_right]}, robot in {lem.located_truth}",
        ),
        Check(
            "lem.seeded",
            lem.seeded is not None,
            f"MCL seeded at cycle {lem.seeded} in {lem.seeded_region}"
            f"{right[lem.seeded_right]}, robot in {lem.seeded_truth}"
            if lem.seeded is not None
            else f"never seeded (first LocSucc at cycle {lem.first_locsucc}, before LEM located)",
        ),
        Check(
            "lem.locsucc_after_seeding",
            lem.locsucc_after_seeding is not None,
            f"LocSucc at cycle {lem.locsucc_after_seeding} after the seeding, right absolute"
            f" pose at {lem.right_absolute_after_seeding}",
        ),
        Check(
            "lem.no_absolute_before_locsucc",
            lem.wrong_absolute_before_locsucc == 0,
            f"{lem.wrong_absolute_before_locsucc} wrong absolute poses before the first LocSucc"
            f" (cycle {lem.first_locsucc})",
        ),
    ]


def _checks(story: Story, scenario: DemoScenario) -> tuple[Check, ...]:
    judge = scenario.judge
    out: list[Check] = []
    first = story.start.first_right_absolute
    out.append(
        Check(
            "start.localized",
            first is not None and first < judge.localize_within_cycles,
            f"first right absolute pose at cycle {first} (bar: within"
            f" {judge.localize_within_cycles} cycles)",
        )
    )
    for i, c in enumerate(story.crowds):
        name = f"crowd[{i}]"
        order = [c.obstacles, c.move_back, c.update_skipped, c.odometry_pose]
        happened = all(x is not None for x in order)
        out.append(
            Check(
                f"{name}.handled",
                happened,
                f"Obstacles at {c.obstacles}, {c.said or 'Please move back.'!r} at {c.move_back},"
                " update"
                f" skipped at {c.update_skipped}, odometry pose at {c.odometry_pose}",
            )
        )
        out.append(
            Check(
                f"{name}.no_wrong_absolute",
                c.wrong_absolute_during == 0,
                f"{c.wrong_absolute_during} of {c.absolute_during} absolute poses during the"
                f" crowd off by more than {judge.tolerance_m} m",
            )
        )
        out.append(
            Check(
                f"{name}.normal_again",
                c.normal_again is not None and c.absolute_again is not None,
                f"update running again at cycle {c.normal_again}, absolute again at"
                f" {c.absolute_again} (both before the next scripted event)",
            )
        )
    for i, k in enumerate(story.kidnaps):
        n = k.cycles_to_recover
        out.append(
            Check(
                f"kidnap[{i}].recovered",
                k.detected is not None and n is not None and n <= judge.recover_within_cycles,
                f"kidnapped at cycle {k.kidnap_cycle}, detected at {k.detected}, right absolute"
                f" pose again at {k.recovered} ({n} cycles; bar: within"
                f" {judge.recover_within_cycles})",
            )
        )
    if story.lem is not None:
        out.extend(_lem_checks(story.lem))
    return tuple(out)


def tell_story(
    records: Sequence[Record], scenario: DemoScenario, lem: LemContext | None = None
) -> Story:
    """Read the story of a run from its cycle records.

    Args:
        records: The cycle records in JSON form, in cycle order (header lines excluded).
        scenario: The scenario the run followed.
        lem: The subdivisions and seedings of a run with a LEM stage (``None``: no LEM
            chapter).

    Returns:
        The story with its checks.
    """
    tol = scenario.judge.tolerance_m
    start = StartChapter(
        first_locsucc=_first(records, lambda r: "LocSucc" in r.get("events", ())),
        first_absolute=_first(records, _absolute),
        first_right_absolute=_first(records, lambda r: _right(r, tol)),
    )
    events = sorted([k.time_s for k in scenario.kidnaps] + [c.time_s for c in scenario.crowds])

    def next_event(after: float) -> float:
        return next((t for t in events if t > after + 1e-9), math.inf)

    crowds = tuple(
        _crowd_chapter(
            records, c.time_s, c.time_s + c.duration_s, tol, next_event(c.time_s + c.duration_s)
        )
        for c in scenario.crowds
    )
    times = sorted(k.time_s for k in scenario.kidnaps)
    kidnaps = tuple(
        _kidnap_chapter(records, t, times[i + 1] if i + 1 < len(times) else math.inf, tol)
        for i, t in enumerate(times)
    )
    absolute = [r for r in records if _absolute(r)]
    errors = sorted(e for e in (pose_error(r) for r in absolute) if e is not None)
    median = None
    if errors:
        mid = len(errors) // 2
        median = errors[mid] if len(errors) % 2 else 0.5 * (errors[mid - 1] + errors[mid])
    story = Story(
        cycles=len(records),
        start=start,
        crowds=crowds,
        kidnaps=kidnaps,
        absolute_cycles=len(absolute),
        wrong_absolute=sum(not _right(r, tol) for r in absolute),
        median_absolute_error_m=None if median is None else round(median, 4),
        lem=None if lem is None else _lem_chapter(records, lem, tol),
    )
    return Story(**{**story.__dict__, "checks": _checks(story, scenario)})
