"""describe_part: a part's options, events and actions as a config writer needs them."""

from __future__ import annotations

from typing import Any, Literal

import pytest
from pydantic import BaseModel, ConfigDict, Field

from smartloc import hookimpl
from smartloc.errors import UserError
from smartloc.hookspecs import CycleView, MonitorOutput, MonitorSpec
from smartloc.plugin_parts import describe_part, option_infos
from smartloc.registry import build_registry


class BatteryOptions(BaseModel):
    model_config = ConfigDict(extra="forbid")

    capacity_wh: float = Field(description="Battery capacity, Wh.")
    low_share: float = Field(0.2, gt=0, lt=1, description="Low below this share.")
    mode: Literal["time", "voltage"] = Field("time", description="How the charge is judged.")
    dock: tuple[float, float, float] | None = Field(None, description="[x m, y m, theta rad].")
    names: list[str] = Field(default_factory=lambda: ["a"], description="Labels.")


class Battery:
    def evaluate(self, view: CycleView) -> MonitorOutput:
        return MonitorOutput(events=("BatteryOk",))


class BatteryPlugin:
    @hookimpl
    def smartloc_monitors(self) -> list[MonitorSpec[Any]]:
        return [
            MonitorSpec(
                "battery",
                BatteryOptions,
                lambda o, c: Battery(),
                events=("LowBattery", "BatteryOk"),
                description="battery level -> LowBattery",
            )
        ]


def test_options_are_listed_with_type_default_and_meaning() -> None:
    rows = {o.name: o for o in option_infos(BatteryOptions)}
    assert list(rows) == ["capacity_wh", "low_share", "mode", "dock", "names"]
    assert rows["capacity_wh"].required and rows["capacity_wh"].default is None
    assert (rows["low_share"].type, rows["low_share"].default) == ("float", 0.2)
    assert rows["mode"].type == "Literal['time', 'voltage']"
    assert rows["dock"].type == "tuple[float, float, float] | None"
    assert rows["names"].default == ["a"]  # from the default factory
    assert rows["dock"].description == "[x m, y m, theta rad]."


def test_a_third_party_monitor_is_described_with_its_events() -> None:
    registry = build_registry(extra=[("battery_plugin", BatteryPlugin())])
    (part,) = describe_part(registry, "battery")
    assert (part.kind, part.plugin) == ("monitor", "battery_plugin")
    assert part.events == ("LowBattery", "BatteryOk")
    data = part.to_json()
    assert data["events"] == ["LowBattery", "BatteryOk"]
    assert "actions" not in data


def test_a_builtin_behaviour_lists_its_action_words() -> None:
    (part,) = describe_part(build_registry(), "motion")
    assert part.kind == "behaviour" and part.actions == ("motion",)
    assert part.values == {"motion": ("random", "planned", "stop")}


def test_an_unknown_name_gets_a_did_you_mean() -> None:
    with pytest.raises(UserError, match=r"did you mean 'smart_monitors'\?"):
        describe_part(build_registry(), "smart_monitor")
