"""update_timeout: UpdateTimeout after after_s seconds of skipped update in frame time."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.hookspecs import CycleView, MonitorOutput
from smartloc.io.records import LaserScan
from smartloc.registry import build_registry
from smartloc.se2 import Pose2D
from smartloc.sources import Frame
from smartloc_smart_monitors.update_timeout import (
    SKIPPED_FIGURE,
    UPDATE_TIMEOUT_EVENT,
    UpdateTimeoutMonitor,
    UpdateTimeoutOptions,
)
from tests.conftest import REPO


def _view(time: float, updated: bool, scan: bool = True) -> CycleView:
    laser = LaserScan(time, np.full(3, 2.0), -math.pi / 4, math.pi / 4, 8.0) if scan else None
    return CycleView(
        cycle=int(time),
        frame=Frame(time=time, odometry=Pose2D(0.0, 0.0, 0.0), scan=laser),
        updated=updated and scan,
        estimate=None,
        estimates={},
        figures={},
        predicted_pose=None,
        marking={},
    )


def _run(after_s: float, cycles: list[tuple[float, bool, bool]]) -> list[MonitorOutput]:
    monitor = UpdateTimeoutMonitor(UpdateTimeoutOptions(after_s=after_s))
    return [monitor.evaluate(_view(t, updated, scan)) for t, updated, scan in cycles]


def test_it_raises_after_after_s_of_skipped_update_and_not_before() -> None:
    seen = _run(
        2.0,
        [
            (0.0, True, True),
            (1.0, False, True),  # skipped from here
            (1.5, False, False),  # no scan: neither counts nor resets
            (2.0, False, True),
            (2.999, False, True),  # 1.999 s: not yet
            (3.0, False, True),  # 2 s skipped: raised, counting again from here
            (4.0, False, True),
            (5.0, False, True),  # 2 s more: raised again
            (5.5, True, True),  # updated: reset
            (6.0, False, True),
            (7.9, False, True),
        ],
    )
    assert [(o.events, o.figures.get(SKIPPED_FIGURE)) for o in seen] == [
        ((), 0.0),
        ((), 0.0),
        ((), None),
        ((), 1.0),
        ((), pytest.approx(1.999)),
        ((UPDATE_TIMEOUT_EVENT,), 2.0),
        ((), 1.0),
        ((UPDATE_TIMEOUT_EVENT,), 2.0),
        ((), 0.0),
        ((), 0.0),
        ((), pytest.approx(1.9)),
    ]


def test_an_update_resets_the_count() -> None:
    cycles = [(float(t), t % 3 == 0, True) for t in range(30)]  # updated every third second
    assert all(not o.events for o in _run(2.5, cycles))
    assert max(o.figures[SKIPPED_FIGURE] for o in _run(2.5, cycles)) == 1.0


def test_frame_time_going_back_starts_the_count_again() -> None:
    seen = _run(2.0, [(10.0, False, True), (11.5, False, True), (0.0, False, True)])
    assert [o.figures[SKIPPED_FIGURE] for o in seen] == [0.0, 1.5, 0.0]
    seen = _run(2.0, [(10.0, False, True), (0.0, False, True), (1.0, False, True)])
    assert all(not o.events for o in seen)


def test_the_count_is_in_frame_time_not_in_cycles() -> None:
    fast = [(0.1 * i, False, True) for i in range(101)]  # 10 Hz: 10 s over 100 cycles
    raised = [i for i, o in enumerate(_run(10.0, fast)) if o.events]
    assert raised == [100]


@settings(max_examples=200, deadline=None)
@given(
    after_s=st.floats(0.1, 5.0),
    steps=st.lists(
        st.tuples(st.floats(0.01, 2.0), st.booleans(), st.booleans()), min_size=1, max_size=60
    ),
)
def test_it_raises_at_the_first_cycle_that_reaches_after_s_of_a_skipped_streak(
    after_s: float, steps: list[tuple[float, bool, bool]]
) -> None:
    """Reference: a streak of skipped cycles with a scan, anchored at its first cycle or at the
    last raise, raises exactly at the first cycle at least ``after_s`` after the anchor."""
    times = np.cumsum([dt for dt, _, _ in steps])
    cycles = [(float(t), updated, scan) for t, (_, updated, scan) in zip(times, steps, strict=True)]
    seen = _run(after_s, cycles)
    anchor: float | None = None
    for (t, updated, scan), out in zip(cycles, seen, strict=True):
        if not scan:
            assert out == MonitorOutput()
            continue
        if updated:
            anchor = None
            assert out.events == () and out.figures == {SKIPPED_FIGURE: 0.0}
            continue
        anchor = t if anchor is None else anchor
        due = t - anchor >= after_s
        assert out.events == ((UPDATE_TIMEOUT_EVENT,) if due else ())
        assert out.figures[SKIPPED_FIGURE] == pytest.approx(t - anchor)
        if due:
            anchor = t


def test_its_options_are_validated() -> None:
    for bad in (0, -1.0, math.inf, math.nan):
        with pytest.raises(ValueError, match="after_s"):
            UpdateTimeoutOptions(after_s=bad)
    with pytest.raises(ValueError, match=r"Extra inputs are not permitted"):
        UpdateTimeoutOptions.model_validate({"after": 3})
    assert UpdateTimeoutOptions().after_s == 10.0


def test_it_is_a_built_in_monitor_declaring_its_event() -> None:
    monitor = build_registry().monitors["update_timeout"]
    assert monitor.spec.events == (UPDATE_TIMEOUT_EVENT,)
    assert monitor.spec.options_model is UpdateTimeoutOptions


def test_docs_plugins_documents_it_with_its_options() -> None:
    text = (REPO / "docs" / "plugins.md").read_text(encoding="utf-8")
    (section,) = re.findall(r"\n### `update_timeout` \(monitor[^\n]*\n(.*?)(?=\n##)", text, re.S)
    for field in UpdateTimeoutOptions.model_fields:
        assert f"`{field}`" in section
    assert "`UpdateTimeout`" in section and "smart_localization_timeout" in section
