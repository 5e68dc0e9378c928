"""The bars of ``smartloc bench demo`` (smartloc/bench/demo.py) on hand-made per-seed rows."""

from __future__ import annotations

from typing import Any

from smartloc.bench.demo import judge_runs


def _row(localized: int | None, wrong: int, kidnap: list[int | None]) -> dict[str, Any]:
    return {
        "localized_at": localized,
        "localize_within": 40,
        "crowd_wrong_absolute": wrong,
        "kidnap_cycles": kidnap,
        "recover_within": 60,
    }


def test_eighteen_of_twenty_pass() -> None:
    rows = [_row(10, 0, [5]) for _ in range(18)] + [_row(None, 0, [None]), _row(40, 0, [61])]
    bars = judge_runs(rows)
    assert bars["localize"] == {"seeds_ok": 18, "seeds": 20, "required": 18, "ok": True}
    assert bars["kidnap"]["seeds_ok"] == 18 and bars["kidnap"]["ok"]
    assert bars["crowd"]["ok"] and bars["ok"]


def test_seventeen_of_twenty_fail() -> None:
    rows = [_row(10, 0, [5]) for _ in range(17)] + [_row(45, 0, [70]) for _ in range(3)]
    bars = judge_runs(rows)
    assert not bars["localize"]["ok"] and not bars["kidnap"]["ok"] and not bars["ok"]


def test_one_wrong_absolute_pose_in_any_crowd_fails() -> None:
    rows = [_row(1, 0, [1]) for _ in range(19)] + [_row(1, 1, [1])]
    bars = judge_runs(rows)
    assert bars["crowd"] == {"wrong_absolute_poses": 1, "required": 0, "ok": False}
    assert not bars["ok"]


def test_required_counts_scale_with_the_number_of_seeds() -> None:
    assert judge_runs([_row(1, 0, [1])])["localize"]["required"] == 1
    assert judge_runs([_row(1, 0, [1])] * 10)["localize"]["required"] == 9
    assert judge_runs([_row(1, 0, [])] * 3)["kidnap"] == {
        "seeds_ok": 0,
        "seeds": 0,
        "required": 0,
        "ok": True,
    }
