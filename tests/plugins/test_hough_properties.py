"""Property tests of the Hough accumulator and the gate."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from smartloc.io.records import LaserScan
from smartloc_hough_gate.hough import HoughOptions, accumulate, detect_lines

points = st.lists(
    st.tuples(st.floats(-8, 8, allow_nan=False), st.floats(-8, 8, allow_nan=False)),
    min_size=1,
    max_size=60,
)


@settings(max_examples=60, deadline=None)
@given(pts=points, step=st.sampled_from([0.05, 0.1, 0.25]))
@example(pts=[(0.0, 0.35)], step=0.1)  # a tie that x * (1 / step) rounded into the next bin
def test_accumulator_equals_a_plain_loop(pts: list[tuple[float, float]], step: float) -> None:
    arr = np.asarray(pts, dtype=np.float64)
    opts = HoughOptions(rho_step_m=step)
    acc = accumulate(arr, opts)
    ref = np.zeros_like(acc.votes)
    half = (len(acc.rhos) - 1) // 2
    for x, y in arr:
        for t, th in enumerate(acc.thetas):
            ref[t, int(np.rint((x * math.cos(th) + y * math.sin(th)) / step)) + half] += 1
    np.testing.assert_array_equal(acc.votes, ref)
    assert int(acc.votes.sum()) == len(arr) * len(acc.thetas)


@settings(max_examples=40, deadline=None)
@given(
    ranges=st.lists(st.floats(0.05, 9.0), min_size=10, max_size=400),
    threshold=st.floats(5, 200),
)
def test_features_exceed_the_threshold_and_are_suppressed(
    ranges: list[float], threshold: float
) -> None:
    n = len(ranges)
    scan = LaserScan(0.0, np.asarray(ranges), -math.pi / 2, math.pi / (n - 1), 8.0)
    opts = HoughOptions(threshold_votes=threshold, scale_with_beams=False)
    result = detect_lines(scan, opts)
    assert result.polygonal == (result.max_votes > threshold)
    assert all(line.votes > threshold for line in result.lines)
    votes = [line.votes for line in result.lines]
    assert votes == sorted(votes, reverse=True)
    for i, a in enumerate(result.lines):
        for b in result.lines[i + 1 :]:
            dt = abs(round(math.degrees(a.theta - b.theta)))
            dr = abs(a.rho - b.rho)
            assert not (dt <= 5 and dr <= 0.2 + 1e-9)
