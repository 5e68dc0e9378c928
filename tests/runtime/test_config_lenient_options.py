"""A third-party options model without extra="forbid" still gets its config typos reported."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from pydantic import BaseModel, ConfigDict, Field

from smartloc import hookimpl
from smartloc.errors import ConfigError
from smartloc.hookspecs import CycleView, MonitorOutput, MonitorSpec
from smartloc.registry import build_registry
from smartloc.runtime import load_config

GOOD = {"figures": {"v_s_mm2": 1e6, "reliability": 0.9, "corruption": 0.0}}


class LenientOptions(BaseModel):
    """pydantic's default: unknown keys ignored."""

    low_after_s: float = Field(600.0, gt=0, description="Time until low, s.")


class AllowingOptions(BaseModel):
    """Unknown keys kept on purpose."""

    model_config = ConfigDict(extra="allow")

    low_after_s: float = 600.0


class Battery:
    def __init__(self, options: Any) -> None:
        self.options = options

    def evaluate(self, view: CycleView) -> MonitorOutput:
        return MonitorOutput()


class BatteryPlugin:
    @hookimpl
    def smartloc_monitors(self) -> list[MonitorSpec[Any]]:
        return [
            MonitorSpec("lenient", LenientOptions, lambda o, c: Battery(o)),
            MonitorSpec("allowing", AllowingOptions, lambda o, c: Battery(o)),
        ]


def _load(config_factory: Any, monitor: dict[str, Any]) -> Any:
    path: Path = config_factory([GOOD], monitors=[{"plugin": "smart_monitors"}, monitor])
    return load_config(path, build_registry(extra=[("battery_plugin", BatteryPlugin())]))


def test_a_misspelt_option_of_a_lenient_model_is_a_located_error(config_factory: Any) -> None:
    with pytest.raises(ConfigError) as info:
        _load(config_factory, {"plugin": "lenient", "options": {"low_after": 5}})
    (diag,) = info.value.diagnostics
    assert diag.path == ("monitors", 1, "options", "low_after")
    assert "unknown key 'low_after'" in diag.message
    assert "did you mean 'low_after_s'?" in diag.hint
    assert diag.line is not None


def test_the_part_still_gets_an_instance_of_its_own_model(config_factory: Any) -> None:
    loaded = _load(config_factory, {"plugin": "lenient", "options": {"low_after_s": 5}})
    options = loaded.monitors[1].options
    assert type(options) is LenientOptions and options.low_after_s == 5.0


def test_a_model_that_allows_extra_keys_keeps_them(config_factory: Any) -> None:
    loaded = _load(config_factory, {"plugin": "allowing", "options": {"colour": "red"}})
    assert loaded.monitors[1].options.model_extra == {"colour": "red"}
