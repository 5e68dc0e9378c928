"""The story reader on hand-built cycle records (every expected cycle worked out by hand)."""

from __future__ import annotations

from typing import Any

import pytest

from smartloc.demo import DemoScenario, pose_error, tell_story


def _record(
    cycle: int,
    *,
    events: tuple[str, ...] = ("NotLocSucc",),
    source: str = "none",
    error: float = 0.0,
    said: tuple[str, ...] = (),
    updated: bool = True,
) -> dict[str, Any]:
    truth = [2.0, 3.0, 0.0]
    pose = None if source == "none" else [2.0 + error, 3.0, 0.0]
    return {
        "cycle": cycle,
        "time": cycle / 10,
        "events": list(events),
        "pose": pose,
        "pose_source": source,
        "said": list(said),
        "updated": updated,
        "inputs": {"truth": truth},
    }


SCENARIO = DemoScenario.model_validate(
    {
        "format": 1,
        "duration_s": 5.0,
        "crowds": [{"time_s": 1.0, "duration_s": 1.0, "count": 4}],
        "kidnaps": [{"time_s": 3.0, "to": [1.0, 1.0, 0.0]}],
    }
)


def _paper_like_run() -> list[dict[str, Any]]:
    """0-4 lost; 5-9 localized; 10-20 crowd; 21-29 normal; 30 kidnap; 33 found again."""
    out = [_record(c) for c in range(5)]
    ok = {"events": ("LocSucc", "NotObstacles"), "source": "localizer", "error": 0.1}
    out += [_record(c, **ok) for c in range(5, 10)]  # type: ignore[arg-type]
    out.append(_record(10, events=("LocSucc", "NotObstacles"), source="localizer", error=0.2))
    out.append(_record(11, events=("NotLocSucc", "NotObstacles"), source="odometry"))
    crowded = ("NotLocSucc", "Obstacles")
    out.append(_record(12, events=crowded, source="odometry", said=("Please move back.",)))
    out += [
        _record(c, events=("NotLocSucc", "Obstacles"), source="odometry", updated=False)
        for c in range(13, 21)
    ]
    out += [
        _record(c, events=("NotLocSucc", "NotObstacles"), source="odometry") for c in range(21, 24)
    ]
    out += [_record(c, **ok) for c in range(24, 30)]  # type: ignore[arg-type]
    out.append(_record(30, events=("NotLocSucc", "NotObstacles"), source="odometry", error=4.0))
    out.append(_record(31, events=("LocSucc", "NotObstacles"), source="localizer", error=3.0))
    out.append(_record(32, events=("NotLocSucc", "NotObstacles"), source="odometry", error=4.0))
    out += [_record(c, **ok) for c in range(33, 50)]  # type: ignore[arg-type]
    return out


def test_pose_error_is_the_planar_distance_to_the_truth() -> None:
    assert pose_error(_record(0, source="localizer", error=0.3)) == pytest.approx(0.3)
    assert pose_error(_record(0)) is None
    assert pose_error({"pose": [0, 0, 0], "inputs": {"truth": None}}) is None


def test_the_chapters_of_a_paper_like_run() -> None:
    story = tell_story(_paper_like_run(), SCENARIO)
    assert (story.start.first_locsucc, story.start.first_right_absolute) == (5, 5)
    (crowd,) = story.crowds
    assert (crowd.start_cycle, crowd.end_cycle) == (10, 20)
    assert (crowd.obstacles, crowd.move_back, crowd.update_skipped) == (12, 12, 13)
    assert crowd.odometry_pose == 11
    assert (crowd.normal_again, crowd.absolute_again) == (21, 24)
    assert (crowd.absolute_during, crowd.wrong_absolute_during) == (1, 0)
    (kidnap,) = story.kidnaps
    assert kidnap.kidnap_cycle == 30 and kidnap.absolute_before
    assert (kidnap.detected, kidnap.recovered, kidnap.cycles_to_recover) == (30, 33, 3)
    assert kidnap.wrong_absolute_before_recovery == 1  # cycle 31, 3 m off
    assert story.wrong_absolute == 1
    assert story.absolute_cycles == 5 + 1 + 6 + 1 + 17
    assert story.ok, [c for c in story.checks if not c.ok]


def test_a_wrong_absolute_pose_in_the_crowd_fails_its_check() -> None:
    records = _paper_like_run()
    records[15] = _record(15, events=("LocSucc", "Obstacles"), source="localizer", error=0.8)
    story = tell_story(records, SCENARIO)
    assert story.crowds[0].wrong_absolute_during == 1
    assert story.crowds[0].max_error_during == pytest.approx(0.8)
    failed = [c.name for c in story.checks if not c.ok]
    assert failed == ["crowd[0].no_wrong_absolute"]


def test_slow_localization_and_slow_recovery_fail_the_bars() -> None:
    scenario = SCENARIO.model_copy(
        update={
            "judge": SCENARIO.judge.model_copy(
                update={"localize_within_cycles": 5, "recover_within_cycles": 2}
            )
        }
    )
    story = tell_story(_paper_like_run(), scenario)
    failed = {c.name for c in story.checks if not c.ok}
    assert failed == {"start.localized", "kidnap[0].recovered"}
    assert not story.ok
    assert story.to_json()["ok"] is False


def test_a_run_that_never_localizes() -> None:
    records = [_record(c) for c in range(50)]
    story = tell_story(records, SCENARIO)
    assert story.start.first_locsucc is None
    assert story.crowds[0].obstacles is None
    assert story.kidnaps[0].recovered is None and story.kidnaps[0].cycles_to_recover is None
    assert story.median_absolute_error_m is None
    assert not story.ok


def test_a_crowd_that_only_leaves_with_the_kidnapping_fails_normal_again() -> None:
    """The update restarts only once the robot is carried off at cycle 30: that is no recovery."""
    run = _paper_like_run()
    stuck = ("NotLocSucc", "Obstacles")
    for c in range(21, 30):
        run[c] = _record(c, events=stuck, source="odometry", updated=False)
    story = tell_story(run, SCENARIO)
    (crowd,) = story.crowds
    assert crowd.normal_again is None and crowd.absolute_again is None
    check = next(c for c in story.checks if c.name == "crowd[0].normal_again")
    assert not check.ok and not story.ok
    # updates running again before the kidnapping, but no right absolute pose before it
    for c in range(24, 30):
        run[c] = _record(c, events=("NotLocSucc", "NotObstacles"), source="odometry")
    story = tell_story(run, SCENARIO)
    assert story.crowds[0].normal_again == 24 and story.crowds[0].absolute_again is None
    assert not next(c for c in story.checks if c.name == "crowd[0].normal_again").ok
