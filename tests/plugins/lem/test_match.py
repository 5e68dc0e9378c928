"""LEM on the simulated office floor: a small CI version of the benchmark's 200-trial bar."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from smartloc.bench.lem import TrialOptions, make_trials, trial_points
from smartloc_lem.match import match
from smartloc_lem.template import Features, centred_raster


@pytest.fixture(scope="module")
def office_results(office_world: Any, office_lemset: Any) -> list[tuple[int, Any]]:
    trials = make_trials(office_world, 30, np.random.default_rng(11), TrialOptions())
    out = []
    for tr in trials:
        pts, rr = trial_points(tr, 48)
        out.append((tr.truth, match(office_lemset, pts, rr)))
    return out


def test_step_figures_are_probabilities(office_results: list[tuple[int, Any]]) -> None:
    for _truth, m in office_results:
        for v in (m.p_rpt, m.p_2d, m.p_dir):
            assert np.all((v >= 0) & (v <= 1))
        assert m.single.sum() == pytest.approx(1.0)
        assert m.likelihood.sum() == pytest.approx(1.0)


def test_issue_bar_top1_ninety_percent(office_results: list[tuple[int, Any]]) -> None:
    """The issue's bar on 30 CI trials (the benchmark runs 200, docs/lem.md)."""
    top1 = np.mean([m.best == t for t, m in office_results])
    assert top1 >= 0.9


def test_the_papers_tlems_stay_selectable_and_score_far_lower(
    office_world: Any, office_results: list[tuple[int, Any]]
) -> None:
    """``tlem_source="walls"`` (one TLEM per subdivision) on the same 30 trials."""
    from smartloc.bench.lem import lemset_for_world
    from smartloc_lem.lemset import LemOptions

    walls = lemset_for_world(office_world, 0, LemOptions(tlem_source="walls"))
    assert len(walls.views) == len(walls)
    trials = make_trials(office_world, 30, np.random.default_rng(11), TrialOptions())
    literal = []
    for tr, (truth, _m) in zip(trials, office_results, strict=True):
        assert tr.truth == truth
        pts, rr = trial_points(tr, 48)
        literal.append(match(walls, pts, rr).best == truth)
    views = np.mean([m.best == t for t, m in office_results])
    assert np.mean(literal) < 0.5 < views


def test_the_tlem_itself_matches_its_subdivision_at_any_heading(
    office_world: Any, office_lemset: Any
) -> None:
    """A CLEM that is exactly the TLEM seen from a turned robot is recognised (no sensor).

    Every room-sized subdivision (at least 1 m²) of the floor is recognised
    at three headings, and the heading of three differently shaped ones (a narrow office, the
    chamfered office, the small store room) is recovered. The 1 m x 0.2 m door sills are left
    out: the reflex-corner cut makes ten geometrically identical ones, which no local-map
    matcher can tell apart.
    """
    from smartloc.se2 import inverse, transform_points
    from smartloc_lem.rpt import ring_profile, rpt_probability
    from smartloc_lem.twodsm import profiles, two_dsm

    ls = office_lemset
    rooms = [c.id for c in office_world.cells if c.area >= 1.0]
    assert len(rooms) == 16
    for name in rooms:
        j = ls.index(name)
        for heading in (0.4, 2.2, -2.0):
            pose = np.array([*ls.centroids[j], heading])
            caps = ls.features[j].capsules.copy()
            caps[:, 0:2] = transform_points(inverse(pose), caps[:, 0:2])
            caps[:, 3:5] = transform_points(inverse(pose), caps[:, 3:5])
            raster, _ = centred_raster(Features([], caps), ls.options.template, (0.0, 0.0))
            rows, cols = profiles(raster)
            dsm = two_dsm(rows, cols, ls.rows, ls.cols)
            p = rpt_probability(ring_profile(raster), ls.ring) * dsm.p2d
            assert ls.ids[int(np.argmax(p))] == name
            if name in ("E2", "E4", "E19"):
                err = (-dsm.angle[j] - heading + np.pi) % (2 * np.pi) - np.pi
                assert abs(err) < np.radians(8)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.integers(min_value=0, max_value=2**32 - 1),
    st.integers(min_value=3, max_value=400),
)
def test_any_point_set_gives_probabilities_and_own_views(
    office_lemset: Any, seed: int, count: int
) -> None:
    """Invariants of a step on arbitrary points: rates in [0, 1], distributions sum to 1, each
    subdivision's best template is one of its own, and the pooled rate is that template's."""
    rng = np.random.default_rng(seed)
    pts = rng.uniform(-5.0, 5.0, (count, 2))
    ranges = np.hypot(pts[:, 0], pts[:, 1])
    m = match(office_lemset, pts, ranges)
    views = office_lemset.views
    assert np.array_equal(views.owner[m.view], np.arange(len(office_lemset)))
    for v in (m.p_rpt, m.p_2d, m.p_dir):
        assert np.all((v >= 0) & (v <= 1 + 1e-6))
    assert m.single.sum() == pytest.approx(1.0)
    assert m.likelihood.sum() == pytest.approx(1.0)
    pooled = m.p_rpt * m.p_2d
    if pooled.sum() > 0:
        assert m.likelihood == pytest.approx(pooled / pooled.sum(), abs=1e-9)
