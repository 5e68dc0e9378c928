"""A failing monitor demotes the robot: the localizer's pose is not published unchecked.

Without a monitor's verdict no LocSucc/NotLocSucc may come, the marking would stay, and a
robot in P7 would go on publishing the localizer's pose as absolute. The runtime raises
``MonitorFault`` after the other monitors' events; the shipped nets route it like NotLocSucc
(t13m: P1 -> P2, then t6 and t10), and the next cycle with LocSucc and no fault promotes again.
"""

from __future__ import annotations

from typing import Any

import pytest
from pydantic import BaseModel, ConfigDict, Field

from smartloc import hookimpl
from smartloc.hookspecs import CycleView, MonitorOutput, MonitorSpec
from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config, open_source
from smartloc.runtime.record import CycleRecord
from tests.runtime.conftest import BEHAVIOURS

#: Figures smart_monitors reads as a successful match in an empty corridor (LocSucc).
GOOD = {"figures": {"v_s_mm2": 1e6, "reliability": 0.9, "corruption": 0.0}}
ABSOLUTE = {"P1": 1, "P4": 1, "P7": 1, "P10": 1, "P11": 1}
ODOMETRY = {"P2": 1, "P3": 1, "P6": 1, "P10": 1, "P11": 1}


class FailingOptions(BaseModel):
    model_config = ConfigDict(extra="forbid")
    fail_cycles: list[int] = Field(default_factory=list, description="Cycles that raise.")


class FailingMonitor:
    """Raises nothing but an exception, and only in the chosen cycles."""

    def __init__(self, options: FailingOptions) -> None:
        self.fail_cycles = frozenset(options.fail_cycles)

    def evaluate(self, view: CycleView) -> MonitorOutput:
        if view.cycle in self.fail_cycles:
            raise OSError("sonar ring not answering")
        return MonitorOutput(events=())


class FailingPlugin:
    @hookimpl
    def smartloc_monitors(self) -> list[MonitorSpec[Any]]:
        return [MonitorSpec("failing", FailingOptions, lambda o, c: FailingMonitor(o))]


def _run(config_factory: Any, net: str, fail_cycles: list[int], n: int) -> list[CycleRecord]:
    path = config_factory(
        [GOOD] * n,
        monitors=[
            {"plugin": "smart_monitors"},
            {"plugin": "failing", "options": {"fail_cycles": fail_cycles}},
        ],
        # lem_then_mcl's P14 asks for the seed behaviour (never marked here: no LEM runs)
        extra={"net": net, "behaviours": [*BEHAVIOURS, {"plugin": "seed"}]},
    )
    registry = build_registry(extra=[("failing_plugin", FailingPlugin())])
    loaded = load_config(path, registry)
    runtime = Runtime(loaded, registry)
    result = runtime.run(open_source(loaded, runtime), keep_records=True)
    assert result.cycles == n  # the robot did not stop
    return list(result.records)


def _core(marking: dict[str, int]) -> dict[str, int]:
    """The smart-localization places P1..P12 (the LEM stage's P13..P15 left out)."""
    return {p: k for p, k in marking.items() if int(p[1:]) <= 12}


SHIPPED = ["smart_localization", "smart_localization_timeout", "lem_then_mcl"]


@pytest.mark.parametrize("net", SHIPPED)
def test_a_failing_monitor_takes_the_pose_source_off_the_localizer(
    config_factory: Any, net: str
) -> None:
    records = _run(config_factory, net, fail_cycles=[2, 3], n=6)
    assert [r.pose_source for r in records] == [
        "localizer",
        "localizer",
        "odometry",
        "odometry",
        "localizer",
        "localizer",
    ]
    assert _core(records[1].marking) == ABSOLUTE
    fault = records[2]
    # smart_monitors still said LocSucc; the fault, raised last, overrides it
    assert fault.events == ("LocSucc", "NotObstacles", "MonitorFault")
    assert ("MonitorFault", ("t13m", "t6", "t10")) in fault.fired
    assert _core(fault.marking) == ODOMETRY
    assert fault.faults[0]["kind"] == "monitor" and fault.faults[0]["part"] == "failing"
    assert "OSError: sonar ring not answering" in fault.faults[0]["error"]
    # dead reckoning from the last absolute fix (x = 0.1 at cycle 1) by 0.1 m per cycle
    assert fault.pose is not None and fault.pose[0] == pytest.approx(0.2)
    # while it keeps failing, each LocSucc is taken back in the same cycle
    assert records[3].events[-1] == "MonitorFault" and _core(records[3].marking) == ODOMETRY
    # the fault stops: the next LocSucc promotes again
    assert records[4].faults == () and "MonitorFault" not in records[4].events
    assert _core(records[4].marking) == ABSOLUTE


def test_a_monitor_fault_in_the_first_cycle_never_publishes_the_localizer(
    config_factory: Any,
) -> None:
    records = _run(config_factory, "smart_localization", fail_cycles=[0], n=2)
    first = records[0]
    assert first.events == ("LocSucc", "NotObstacles", "MonitorFault")
    # LocSucc is dispatched first, so t13m demotes the P7 it reached in the same cycle
    assert "P1" not in first.marking and "P7" not in first.marking
    assert first.pose_source != "localizer"
    # P6, not P5 (docs/runtime.md): dead reckoning's own pose, no absolute fix behind it
    assert first.marking == {"P2": 1, "P3": 1, "P6": 1, "P10": 1, "P11": 1}
    assert first.pose_source == "odometry"
    assert records[1].pose_source == "localizer" and "P7" in records[1].marking
