"""A part's options are validated once when the model already refuses unknown keys.

The unknown-key check (``_strict``) validated every options model twice, the strict model's
validators included, although for an ``extra="forbid"`` model the strict model is the model
itself: a validator that reads a file or builds a table ran twice per config load.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, field_validator

from smartloc import hookimpl
from smartloc.hookspecs import CycleView, MonitorOutput, MonitorSpec
from smartloc.registry import build_registry
from smartloc.runtime import load_config

GOOD = {"figures": {"v_s_mm2": 1e6, "reliability": 0.9, "corruption": 0.0}}


class _Quiet:
    def __init__(self, options: Any) -> None:
        self.options = options

    def evaluate(self, view: CycleView) -> MonitorOutput:
        return MonitorOutput()


def _counting_plugin(calls: list[float], extra: Literal["forbid", "ignore"]) -> object:
    class CountedOptions(BaseModel):
        model_config = ConfigDict(extra=extra)

        after_s: float = 1.0

        @field_validator("after_s")
        @classmethod
        def _count(cls, value: float) -> float:
            calls.append(value)
            return value

    class Plugin:
        @hookimpl
        def smartloc_monitors(self) -> list[MonitorSpec[Any]]:
            return [MonitorSpec("counted", CountedOptions, lambda o, c: _Quiet(o))]

    return Plugin()


def _load(config_factory: Any, plugin: object) -> Any:
    monitor = {"plugin": "counted", "options": {"after_s": 2.0}}
    path: Path = config_factory([GOOD], monitors=[{"plugin": "smart_monitors"}, monitor])
    return load_config(path, build_registry(extra=[("counting", plugin)]))


def test_a_forbidding_model_is_validated_once(config_factory: Any) -> None:
    calls: list[float] = []
    loaded = _load(config_factory, _counting_plugin(calls, "forbid"))
    assert loaded.monitors[1].options.after_s == 2.0
    assert calls == [2.0]


def test_a_lenient_model_is_checked_for_typos_then_built(config_factory: Any) -> None:
    calls: list[float] = []
    loaded = _load(config_factory, _counting_plugin(calls, "ignore"))
    assert loaded.monitors[1].options.after_s == 2.0
    assert calls == [2.0, 2.0]  # the strict copy's check, then the part's own instance
