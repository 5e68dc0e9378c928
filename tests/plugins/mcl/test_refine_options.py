"""The refinement options no other test exercised: ``modes``, ``beams``, the normals' options."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.plugins.mcl.test_refine import OFFSET, TRUTH, _filter, _refiner, _scan, _step


def test_modes_tracking_refines_only_while_tracking() -> None:
    every = _filter({"method": "agreement", "modes": "all"})
    tracking = _filter({"method": "agreement", "modes": "tracking"})
    for mcl in (every, tracking):
        _step(mcl, 0)
        assert mcl.mode == "tracking"
        assert "reliability_published" in mcl.estimate().figures
        mcl.set_sample_mode("global")
        assert mcl.mode == "global"
        _step(mcl, 1)
    assert "reliability_published" in every.estimate().figures
    figures = tracking.estimate().figures
    assert "reliability_published" not in figures and "refine_shift_m" not in figures


@pytest.mark.parametrize("beams", [12, 45])
def test_beams_counts_the_agreement_on_that_many_beams(beams: int) -> None:
    scan = _scan(TRUTH, np.random.default_rng(3))
    start = TRUTH + np.array([0.12, -0.08, math.radians(1.5)])
    result = _refiner(beams=beams).refine(start, scan.ranges, scan.angles, OFFSET, 30.0, 0.1)
    # shares of at most `beams` counted beams: k / n with n <= beams
    for share in (result.agreement_before, result.agreement_after):
        assert any(abs(share * n - round(share * n)) < 1e-9 for n in range(1, beams + 1))
    assert result.agreement_after >= result.agreement_before
    assert math.hypot(*(result.pose[:2] - TRUTH[:2])) < 0.05


@pytest.mark.parametrize(
    "options",
    [{"normal_smoothing_cells": 0.0}, {"normal_smoothing_cells": 2.5}, {"max_incidence_deg": 60}],
)
def test_the_normals_options_keep_the_guarantees(options: dict[str, float]) -> None:
    scan = _scan(TRUTH, np.random.default_rng(5))
    start = TRUTH + np.array([-0.1, 0.1, math.radians(-1.0)])
    # a tight tolerance: at the perturbed pose fewer than half of the beams agree
    result = _refiner(**options).refine(start, scan.ranges, scan.angles, OFFSET, 30.0, 0.02)
    assert result.agreement_before < 0.5
    assert result.agreement_after >= 0.97
    assert math.hypot(*(result.pose[:2] - start[:2])) <= 0.3 + 1e-9
    assert abs(result.pose[2] - start[2]) <= math.radians(3.0) + 1e-9
    assert math.hypot(*(result.pose[:2] - TRUTH[:2])) < 0.03
