from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from smartloc.hookspecs import CycleView, Estimate, SetupContext
from smartloc.io.records import LaserScan, SonarReading
from smartloc.se2 import Pose2D, between
from smartloc.sources import Frame
from smartloc_lem.lemset import save_lemset
from smartloc_lem.localizer import (
    LemLocalizer,
    LemLocalizerOptions,
    LemMonitor,
    LemMonitorOptions,
    create_localizer,
)


def _scan(t: float) -> LaserScan:
    return LaserScan(timestamp=t, ranges=np.full(5, 10.0), angle_min=-1.0, angle_increment=0.5,
                     max_range=10.0)  # fmt: skip


def _feed(loc: LemLocalizer, trial: Any) -> None:
    prev = trial.readings[0][1]
    for k, (ranges, odom) in enumerate(trial.readings):
        motion = Pose2D.from_array(between(prev, odom))
        prev = odom
        t = k / 24.0
        reading = SonarReading.even_ring(t, ranges, 5.0)
        loc.predict(motion, Frame(time=t, odometry=Pose2D.from_array(odom), sonar=(reading,)))
        if k % 12 == 11:
            loc.update(_scan(t), None)


def test_config_path_is_relative_to_the_config_and_the_filter_runs(
    tmp_path: Path, office_world: Any, office_lemset: Any
) -> None:
    from smartloc.bench.lem import TrialOptions, make_trials

    save_lemset(office_lemset, tmp_path / "office.npz")
    ctx = SetupContext(rng=np.random.default_rng(0), base_dir=tmp_path)
    loc = create_localizer(LemLocalizerOptions(lemset="office.npz", stable_cycles=2), ctx)
    trial = make_trials(office_world, 1, np.random.default_rng(4), TrialOptions())[0]
    _feed(loc, trial)
    assert loc.probability.sum() == pytest.approx(1.0)
    assert loc.final.sum() == pytest.approx(1.0)
    est = loc.estimate()
    f = est.figures
    assert f["lem_stable_cycles"] >= 1
    assert f["lem_p_best"] == pytest.approx(float(loc.final.max()))
    j = int(f["lem_best"])
    assert loc.subdivision() == office_lemset.ids[j]
    assert (est.pose.x, est.pose.y) == pytest.approx(tuple(office_lemset.centroids[j]))
    located = f["lem_p_best"] >= 0.5 and f["lem_stable_cycles"] >= 2
    assert f["lem_located"] == (1.0 if located else 0.0)


def test_anchor_puts_the_probability_on_the_holding_subdivision(office_lemset: Any) -> None:
    loc = LemLocalizer(LemLocalizerOptions(lemset="unused.npz"), office_lemset)
    j = office_lemset.index("E19")
    cx, cy = office_lemset.centroids[j]
    loc.anchor(Pose2D(float(cx), float(cy), 0.0), np.eye(3))
    assert loc.probability[j] == 1.0
    assert loc.subdivision() == "E19"


def _view(figures: dict[str, float]) -> CycleView:
    est = Estimate(pose=Pose2D(0, 0, 0), covariance=np.eye(3), figures=figures)
    return CycleView(cycle=0, frame=Frame(time=0.0, odometry=Pose2D(0, 0, 0)), updated=True,
                     estimate=est, estimates={"lem": est}, figures=figures, predicted_pose=None,
                     marking={})  # fmt: skip


def test_monitor_raises_subdivision_located_only_when_located() -> None:
    mon = LemMonitor(LemMonitorOptions())
    out = mon.evaluate(_view({"lem_located": 1.0, "lem_p_best": 0.8}))
    assert out.events == ("SubdivisionLocated",)
    assert out.figures["lem_p_best"] == 0.8
    assert mon.evaluate(_view({"lem_located": 0.0})).events == ()
    other = LemMonitor(LemMonitorOptions(localizer="other"))
    assert other.evaluate(_view({"lem_located": 1.0})).events == ()


def test_missing_lemset_is_a_user_error(tmp_path: Path) -> None:
    from smartloc.errors import LemSetFileError

    ctx = SetupContext(rng=np.random.default_rng(0), base_dir=tmp_path)
    with pytest.raises(LemSetFileError, match="smartloc lem build"):
        create_localizer(LemLocalizerOptions(lemset="nope.npz"), ctx)
