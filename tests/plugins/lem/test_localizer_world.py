"""The ``lem`` localizer's LEM set built from a world, and its matching cadence."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from pydantic import ValidationError

from smartloc.errors import PluginError
from smartloc.hookspecs import SetupContext
from smartloc.io.records import LaserScan, SonarReading
from smartloc.se2 import Pose2D
from smartloc.sources import Frame
from smartloc_lem.localizer import LemLocalizer, LemLocalizerOptions, create_localizer


def _scan(t: float) -> LaserScan:
    return LaserScan(timestamp=t, ranges=np.full(5, 10.0), angle_min=-1.0, angle_increment=0.5,
                     max_range=10.0)  # fmt: skip


def test_exactly_one_of_lemset_and_world() -> None:
    with pytest.raises(ValidationError, match="exactly one of 'lemset'"):
        LemLocalizerOptions()
    with pytest.raises(ValidationError, match="exactly one of 'lemset'"):
        LemLocalizerOptions(lemset="office.npz", world="office_floor")
    assert LemLocalizerOptions(world="office_floor").lemset is None


def test_world_option_builds_the_lemset_as_lem_build_does(
    office_lemset: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``world:`` goes through the builder of ``smartloc lem build`` with ``build_seed``."""
    import smartloc.bench.lem as bench_lem

    calls: list[tuple[str, int]] = []

    def builder(world: Any, seed: int = 0, options: Any = None) -> Any:
        calls.append((world.name, seed))
        assert options is None  # the default LemOptions, as `lem build` without options
        return office_lemset

    monkeypatch.setattr(bench_lem, "lemset_for_world", builder)
    ctx = SetupContext(rng=np.random.default_rng(0))
    loc = create_localizer(LemLocalizerOptions(world="office_floor", build_seed=4), ctx)
    assert calls == [("office_floor", 4)]
    assert loc.lemset is office_lemset and len(loc.lemset) == 26


def test_world_without_subdivisions_is_refused_with_a_hint(tmp_path: Path) -> None:
    ctx = SetupContext(rng=np.random.default_rng(0), base_dir=tmp_path)
    with pytest.raises(PluginError, match=r"no convex subdivisions.*'lemset'"):
        create_localizer(LemLocalizerOptions(world="exhibition_hall"), ctx)


def _steps(loc: LemLocalizer, seconds: float, monkeypatch: pytest.MonkeyPatch) -> list[float]:
    """Feed a still robot with a sonar ring at 10 Hz; the times at which the filter matched."""
    import smartloc_lem.localizer as module
    from smartloc_lem.match import match as real

    stepped: list[float] = []

    def counting(*args: Any, **kwargs: Any) -> Any:
        stepped.append(round(t, 3))
        return real(*args, **kwargs)

    monkeypatch.setattr(module, "match", counting)
    ring = np.full(16, 2.0)
    for k in range(round(seconds * 10)):
        t = k / 10
        reading = SonarReading.even_ring(t, ring, 5.0)
        frame = Frame(time=t, odometry=Pose2D(0, 0, 0), sonar=(reading,))
        loc.predict(Pose2D(0.0, 0.0, 0.0), frame)
        loc.update(_scan(t), None)
    return stepped


def test_update_every_s_steps_once_per_period_after_the_first_reading(
    office_lemset: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    every = LemLocalizer(LemLocalizerOptions(world="x", update_every_s=1.0), office_lemset)
    assert _steps(every, 4.2, monkeypatch) == [1.0, 2.0, 3.0, 4.0]
    always = LemLocalizer(LemLocalizerOptions(world="x"), office_lemset)
    assert _steps(always, 1.0, monkeypatch) == [k / 10 for k in range(10)]  # the default
