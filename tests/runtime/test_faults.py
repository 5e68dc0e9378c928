"""Fault isolation: a failing plugin becomes a fault event the shipped net routes."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from pydantic import BaseModel, ConfigDict

from smartloc import hookimpl
from smartloc.errors import PluginOutputError
from smartloc.hookspecs import (
    Estimate,
    LocalizerSpec,
    MonitorOutput,
    MonitorSpec,
    NoOptions,
    SetupContext,
)
from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config, open_source
from smartloc.runtime.faults import check_estimate, check_monitor_output
from smartloc.se2 import Pose2D

GOOD = {"figures": {"v_s_mm2": 1e6, "reliability": 0.9, "corruption": 0.0}}


class FlakyOptions(BaseModel):
    model_config = ConfigDict(extra="forbid")
    fail_from: int = 2
    mode: str = "raise"


class Flaky:
    """Good estimates, then (from cycle fail_from) an exception or a malformed estimate."""

    def __init__(self, options: FlakyOptions) -> None:
        self.options = options
        self.cycle = -1

    def predict(self, motion: Pose2D, frame: Any) -> None:
        self.cycle += 1
        if self.options.mode == "raise" and self.cycle >= self.options.fail_from:
            raise RuntimeError("laser driver returned garbage")

    def update(self, scan: Any, world_map: Any) -> None:
        pass

    def estimate(self) -> Estimate:
        bad = self.cycle >= self.options.fail_from
        if bad and self.options.mode == "nan":
            return Estimate(Pose2D(math.nan, 0.0, 0.0), np.eye(3))
        if bad and self.options.mode == "shape":
            return Estimate(Pose2D(1.0, 2.0, 0.0), np.eye(2))
        figures = {"v_s_mm2": 1e6, "reliability": 0.9, "corruption": 0.0}
        return Estimate(Pose2D(1.0 + self.cycle, 2.0, 0.0), np.eye(3) * 0.01, figures=figures)

    def set_sample_mode(self, mode: str) -> None:
        pass

    def anchor(self, pose: Pose2D, covariance: Any) -> None:
        pass


class BrokenMonitor:
    def evaluate(self, view: Any) -> MonitorOutput:
        raise ZeroDivisionError("division by zero in a monitor")


class FlakyPlugin:
    @hookimpl
    def smartloc_localizers(self) -> list[LocalizerSpec[Any]]:
        return [LocalizerSpec("flaky", FlakyOptions, lambda o, c: Flaky(o))]

    @hookimpl
    def smartloc_monitors(self) -> list[MonitorSpec[Any]]:
        return [MonitorSpec("broken", NoOptions, lambda o, c: BrokenMonitor())]


class BadObserver:
    @hookimpl
    def smartloc_cycle_end(self, cycle: int, record: Any) -> None:
        raise KeyError("observer bug")


def _run(config_factory: Any, mode: str, n: int = 5, monitors: Any = None, extra: Any = ()):
    rows = [GOOD] * n
    path: Path = config_factory(
        rows,
        localizers=[
            {"plugin": "flaky", "options": {"fail_from": 2, "mode": mode}},
            {"plugin": "dead_reckoning"},
        ],
        monitors=monitors,
    )
    registry = build_registry(extra=[("flaky_plugin", FlakyPlugin()), *extra])
    loaded = load_config(path, registry)
    runtime = Runtime(loaded, registry)
    return runtime.run(open_source(loaded, runtime), keep_records=True)


@pytest.mark.parametrize("mode", ["raise", "nan", "shape"])
def test_localizer_fault_routes_the_shipped_net_to_dead_reckoning(
    config_factory: Any, mode: str
) -> None:
    result = _run(config_factory, mode)
    records = result.records
    assert result.cycles == 5  # the robot did not stop
    assert records[1].marking == {"P1": 1, "P4": 1, "P7": 1, "P10": 1, "P11": 1}
    assert records[1].pose_source == "localizer"
    fault_cycle = records[2]
    assert fault_cycle.events[0] == "LocalizerFault"
    assert ("LocalizerFault", ("t13", "t6", "t10")) in fault_cycle.fired
    assert fault_cycle.marking == {"P2": 1, "P3": 1, "P6": 1, "P10": 1, "P11": 1}
    assert fault_cycle.pose_source == "odometry"
    # dead reckoning continues from the last absolute fix (x = 2 at cycle 1) by 0.1 m/cycle
    assert fault_cycle.pose is not None
    assert fault_cycle.pose[0] == pytest.approx(2.1)
    fault = fault_cycle.faults[0]
    assert fault["part"] == "flaky" and fault["plugin"] == "flaky_plugin"
    expected = {"raise": "laser driver returned garbage", "nan": "not finite", "shape": "3x3"}
    assert expected[mode] in fault["error"]
    assert all(r.faults for r in records[2:])


def test_failing_monitor_raises_monitor_fault_and_the_run_goes_on(config_factory: Any) -> None:
    result = _run(
        config_factory,
        "raise",
        n=3,
        monitors=[{"plugin": "broken"}, {"plugin": "smart_monitors"}],
    )
    first = result.records[0]
    assert first.events == ("LocSucc", "NotObstacles", "MonitorFault")
    assert first.faults[0]["kind"] == "monitor"
    assert "ZeroDivisionError" in first.faults[0]["error"]
    assert result.cycles == 3


def test_observer_fault_names_the_plugin(config_factory: Any, caplog: Any) -> None:
    with caplog.at_level("WARNING", logger="smartloc.runtime"):
        result = _run(config_factory, "raise", n=2, extra=[("bad_observer", BadObserver())])
    assert result.cycles == 2
    assert any("plugin bad_observer" in m and "observer bug" in m for m in caplog.messages)


def test_check_estimate_rejects_malformed_output() -> None:
    ok = Estimate(Pose2D(0, 0, 0), np.eye(3))
    assert check_estimate(ok, "x").pose == Pose2D(0, 0, 0)
    cases = [
        ("not an estimate", "not Estimate"),
        (Estimate(Pose2D(0, 0, math.inf), np.eye(3)), "not finite"),
        (Estimate(Pose2D(0, 0, 0), np.full((3, 3), np.nan)), "not finite"),
        (Estimate(Pose2D(0, 0, 0), np.array([[1, 2, 0], [0, 1, 0], [0, 0, 1.0]])), "symmetric"),
        (Estimate(Pose2D(0, 0, 0), -np.eye(3)), "non-negative"),
        (Estimate(Pose2D(0, 0, 0), np.eye(3), samples=np.zeros((4, 2))), "(N, 3)"),
        (
            Estimate(Pose2D(0, 0, 0), np.eye(3), samples=np.zeros((4, 3)), weights=np.ones(3)),
            "matching",
        ),
        (Estimate(Pose2D(0, 0, 0), np.eye(3), figures={"v": math.nan}), "finite number"),
    ]
    for value, needle in cases:
        with pytest.raises(PluginOutputError, match=None) as err:
            check_estimate(value, "localizer x")
        assert needle in str(err.value)


def test_check_monitor_output_rejects_malformed_output() -> None:
    with pytest.raises(PluginOutputError, match="not MonitorOutput"):
        check_monitor_output(("LocSucc",), "m")
    with pytest.raises(PluginOutputError, match="sequence of event names"):
        check_monitor_output(MonitorOutput(events="LocSucc"), "m")  # type: ignore[arg-type]
    assert check_monitor_output(MonitorOutput(("A",), {"f": 1}), "m").figures == {"f": 1.0}


def test_context_gives_each_part_its_own_seeded_generator(config_factory: Any) -> None:
    seen: list[SetupContext] = []

    class Spy:
        @hookimpl
        def smartloc_monitors(self) -> list[MonitorSpec[Any]]:
            def create(o: NoOptions, ctx: SetupContext) -> Any:
                seen.append(ctx)
                return BrokenMonitor()

            return [MonitorSpec("spy", NoOptions, create)]

    path = config_factory([GOOD], monitors=[{"plugin": "spy"}, {"plugin": "spy", "name": "spy2"}])
    registry = build_registry(extra=[("spy", Spy())])
    loaded = load_config(path, registry)
    Runtime(loaded, registry, seed=3)
    Runtime(loaded, registry, seed=3)
    a, b, a2, b2 = (ctx.rng.random() for ctx in seen)
    assert a == a2 and b == b2 and a != b
