"""``smartloc bench cycle`` runs and reports its figures (timing itself is not asserted)."""

from __future__ import annotations

import math

from smartloc.bench.cycle import corridor_scan, run_cycle_bench


def test_cycle_bench_reports_overhead_hough_and_bars() -> None:
    result = run_cycle_bench(cycles=20, repeat=5, seed=1)
    assert result["name"] == "cycle"
    r = result["results"]
    assert r["cycle"]["cycles"] == 20
    assert r["cycle"]["observer_calls"] > 4 * 20  # all four observer hooks were called
    assert r["cycle_with_hough"]["monitors"] == ["smart_monitors", "hough_gate"]
    assert set(r["bars"]) == {"cycle_overhead_median_us", "hough_361_median_us"}
    overhead = r["cycle"]["overhead"]["median_us"]
    total = r["cycle"]["total_with_localizer"]["median_us"]
    assert 0 < overhead <= total


def test_corridor_scan_has_the_papers_walls() -> None:
    scan = corridor_scan(361, seed=0)
    assert scan.n_beams == 361
    # the beam straight to the right (0°) hits the wall at x = 1.3 m, to the left at 1.8 m
    assert math.isclose(scan.ranges[0], 1.3, abs_tol=0.05)
    assert math.isclose(scan.ranges[-1], 1.8, abs_tol=0.05)
