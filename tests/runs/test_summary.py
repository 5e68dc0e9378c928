"""Run figures from cycle records whose errors are known by construction."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from smartloc.runs.summary import error_series, summarize_cycles


def _cycle(i: int, source: str, pose, truth) -> dict:
    return {
        "cycle": i,
        "time": float(i),
        "pose": pose,
        "pose_source": source,
        "inputs": {"truth": truth},
        "events": ["LocSucc"] if source == "localizer" else ["NotLocSucc"],
        "marking": {},
    }


def test_errors_only_over_absolute_poses_and_wrong_ones_counted() -> None:
    truth = [0.0, 0.0, 0.0]
    cycles = [
        _cycle(0, "none", None, truth),
        _cycle(1, "odometry", [3.0, 0.0, 0.0], truth),  # far off, but relative: not counted
        _cycle(2, "localizer", [0.1, 0.0, math.radians(2.0)], truth),
        _cycle(3, "localizer", [0.0, 0.2, math.radians(-4.0)], truth),
        _cycle(4, "localizer", [0.6, 0.0, 0.0], truth),  # wrong: > 0.5 m
    ]
    s = summarize_cycles(cycles)
    assert s["converged_after_scans"] == 3
    assert s["error_at_convergence_m"] == pytest.approx(0.1)
    assert s["wrong_absolute_poses"] == 1
    assert s["absolute_poses"] == 3
    assert s["position_error_m"]["median"] == pytest.approx(0.2)
    assert s["position_error_m"]["max"] == pytest.approx(0.6)
    assert s["heading_error_deg"]["max"] == pytest.approx(4.0)
    assert s["pose_source_share"] == {"localizer": 0.6, "none": 0.2, "odometry": 0.2}
    assert s["events"] == {"LocSucc": 3, "NotLocSucc": 2}


def test_heading_error_wraps_around_pi() -> None:
    cycles = [_cycle(0, "localizer", [0.0, 0.0, math.pi - 0.01], [0.0, 0.0, -math.pi + 0.01])]
    assert error_series(cycles).heading_deg[0] == pytest.approx(math.degrees(0.02))


def test_never_converged_and_no_truth_give_nulls() -> None:
    cycles = [_cycle(i, "none", None, None) for i in range(3)]
    s = summarize_cycles(cycles)
    assert s["converged_after_scans"] is None
    assert s["wrong_absolute_poses"] is None
    assert s["position_error_m"] is None
    assert s["has_truth"] is False


_SOURCES = ("localizer", "odometry", "none")


@given(
    st.lists(
        st.tuples(
            st.sampled_from(_SOURCES),
            st.floats(-50, 50),
            st.floats(-50, 50),
            st.booleans(),
        ),
        min_size=1,
        max_size=40,
    )
)
def test_summary_invariants(rows: list[tuple[str, float, float, bool]]) -> None:
    cycles = [
        _cycle(
            i,
            source,
            None if source == "none" else [dx, dy, 0.0],
            [0.0, 0.0, 0.0] if known else None,
        )
        for i, (source, dx, dy, known) in enumerate(rows)
    ]
    s = summarize_cycles(cycles)
    assert sum(s["pose_source_share"].values()) == pytest.approx(1.0)
    absolute = [c for c in cycles if c["pose_source"] == "localizer"]
    assert s["absolute_poses"] == len(absolute)
    if s["has_truth"]:
        expected = sum(
            1
            for c in absolute
            if c["inputs"]["truth"] is not None and math.hypot(*c["pose"][:2]) > 0.5
        )
        assert s["wrong_absolute_poses"] == expected
    else:
        assert s["wrong_absolute_poses"] is None
    if absolute:
        assert cycles[s["converged_after_scans"] - 1]["pose_source"] == "localizer"
        assert all(
            c["pose_source"] != "localizer" for c in cycles[: s["converged_after_scans"] - 1]
        )
    else:
        assert s["converged_after_scans"] is None
    if s["position_error_m"] is not None:
        e = s["position_error_m"]
        assert 0 <= e["median"] <= e["p95"] <= e["max"]
