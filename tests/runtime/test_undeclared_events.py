"""A monitor raising an event its MonitorSpec does not declare is warned about, once."""

from __future__ import annotations

from typing import Any

import pytest

from smartloc import hookimpl
from smartloc.hookspecs import CycleView, MonitorOutput, MonitorSpec, NoOptions
from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config, open_source

GOOD = {"figures": {"v_s_mm2": 1e6, "reliability": 0.9, "corruption": 0.0}}


class TypoMonitor:
    """Declares LowBattery, raises the misspelt LowBatt (and the declared one, every cycle)."""

    def evaluate(self, view: CycleView) -> MonitorOutput:
        return MonitorOutput(events=("LowBatt", "LowBattery"))


class TypoPlugin:
    @hookimpl
    def smartloc_monitors(self) -> list[MonitorSpec[Any]]:
        return [
            MonitorSpec("battery", NoOptions, lambda o, c: TypoMonitor(), events=("LowBattery",))
        ]


def _run(config_factory: Any, caplog: Any) -> list[str]:
    path = config_factory(
        [GOOD] * 3, monitors=[{"plugin": "smart_monitors"}, {"plugin": "battery"}]
    )
    registry = build_registry(extra=[("battery_plugin", TypoPlugin())])
    loaded = load_config(path, registry)
    runtime = Runtime(loaded, registry)
    with caplog.at_level("WARNING", logger="smartloc.runtime"):
        result = runtime.run(open_source(loaded, runtime), keep_records=True)
    assert result.cycles == 3
    # the event is still dispatched and recorded: the warning changes nothing in the run
    assert all("LowBatt" in r.events for r in result.records)
    return [m for m in caplog.messages if "does not declare" in m]


def test_an_undeclared_event_is_warned_once_with_a_did_you_mean(
    config_factory: Any, caplog: pytest.LogCaptureFixture
) -> None:
    warned = _run(config_factory, caplog)
    assert len(warned) == 1  # three cycles, one warning
    message = warned[0]
    assert "monitor battery (plugin battery_plugin) raised event 'LowBatt'" in message
    assert "declared: LowBattery" in message
    assert "labels no transition of net smart_localization, so it changes nothing" in message
    assert "did you mean 'LowBattery'?" in message
    assert "MonitorSpec(events=...)" in message


def test_declared_events_are_not_warned_about(
    config_factory: Any, caplog: pytest.LogCaptureFixture
) -> None:
    # smart_monitors raises only what it declares, and LowBattery is declared
    warned = _run(config_factory, caplog)
    assert not any("'LowBattery'" in m.split("raised event")[1][:14] for m in warned)
    assert not any("smart_monitors" in m for m in warned)
