"""The ``lem`` estimate exposes the located subdivision (id and polygon) as its region."""

from __future__ import annotations

from typing import Any

import numpy as np

from smartloc.se2 import Pose2D, between
from smartloc.sources import Frame
from smartloc_lem.localizer import LemLocalizer, LemLocalizerOptions


def _run(lemset: Any, world: Any, **options: Any) -> LemLocalizer:
    from smartloc.bench.lem import TrialOptions, make_trials
    from smartloc.io.records import LaserScan, SonarReading

    loc = LemLocalizer(LemLocalizerOptions(lemset="unused.npz", **options), lemset)
    trial = make_trials(world, 1, np.random.default_rng(4), TrialOptions())[0]
    prev = trial.readings[0][1]
    scan = LaserScan(0.0, np.full(5, 10.0), -1.0, 0.5, 10.0)
    for k, (ranges, odom) in enumerate(trial.readings):
        motion = Pose2D.from_array(between(prev, odom))
        prev = odom
        reading = SonarReading.even_ring(k / 24.0, ranges, 5.0)
        frame = Frame(time=k / 24.0, odometry=Pose2D.from_array(odom), sonar=(reading,))
        loc.predict(motion, frame)
        if k % 12 == 11:
            loc.update(scan, None)
    return loc


def test_located_estimate_carries_the_subdivision_id_and_polygon(
    office_world: Any, office_lemset: Any
) -> None:
    loc = _run(office_lemset, office_world, locate_threshold=1e-6, stable_cycles=1)
    est = loc.estimate()
    assert est.figures["lem_located"] == 1.0
    assert est.region is not None
    j = int(est.figures["lem_best"])
    assert est.region.id == office_lemset.ids[j] == loc.subdivision()
    assert np.array_equal(est.region.polygon, office_lemset.polygons[j])


def test_no_region_while_not_located(office_world: Any, office_lemset: Any) -> None:
    loc = _run(office_lemset, office_world, locate_threshold=1.0, stable_cycles=10_000)
    est = loc.estimate()
    assert est.figures["lem_located"] == 0.0 and est.region is None
