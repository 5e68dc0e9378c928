"""A plugin that raises is recorded with the line that raised (a plugin author's first need)."""

from __future__ import annotations

import inspect
import math
from typing import Any

import numpy as np
import pytest
from pydantic import BaseModel, ConfigDict

from smartloc import hookimpl
from smartloc.hookspecs import Estimate, LocalizerSpec
from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config, open_source
from smartloc.runtime.faults import Fault, raised_at
from smartloc.se2 import Pose2D

GOOD = {"figures": {"v_s_mm2": 1e6, "reliability": 0.9, "corruption": 0.0}}


class GlitchOptions(BaseModel):
    model_config = ConfigDict(extra="forbid")
    mode: str = "raise"


class Glitchy:
    """Raises in predict from the second cycle (mode raise), or returns a NaN pose (nan)."""

    def __init__(self, options: GlitchOptions) -> None:
        self.options = options
        self.calls = 0

    def predict(self, motion: Pose2D, frame: Any) -> None:
        self.calls += 1
        if self.options.mode == "raise" and self.calls >= 2:
            raise RuntimeError("encoder glitch")  # the line the fault must name

    def update(self, scan: Any, world_map: Any) -> None:
        """Ignores the laser."""

    def estimate(self) -> Estimate:
        x = math.nan if self.options.mode == "nan" and self.calls >= 2 else 1.0
        return Estimate(Pose2D(x, 2.0, 0.0), np.eye(3) * 0.01, figures=GOOD["figures"])

    def set_sample_mode(self, mode: str) -> None:
        """No samples."""

    def anchor(self, pose: Pose2D, covariance: Any) -> None:
        """Nothing to anchor."""


class GlitchPlugin:
    @hookimpl
    def smartloc_localizers(self) -> list[LocalizerSpec[Any]]:
        return [LocalizerSpec("glitchy", GlitchOptions, lambda o, c: Glitchy(o))]


def _faults(config_factory: Any, mode: str) -> list[dict[str, str]]:
    path = config_factory(
        [GOOD] * 3,
        localizers=[
            {"plugin": "glitchy", "options": {"mode": mode}},
            {"plugin": "dead_reckoning"},
        ],
    )
    registry = build_registry(extra=[("glitch_plugin", GlitchPlugin())])
    loaded = load_config(path, registry)
    runtime = Runtime(loaded, registry)
    result = runtime.run(open_source(loaded, runtime), keep_records=True)
    return [dict(f) for r in result.records for f in r.faults]


def _raise_line() -> int:
    lines, first = inspect.getsourcelines(Glitchy.predict)
    return first + next(i for i, text in enumerate(lines) if "raise RuntimeError" in text)


def test_an_exception_is_recorded_with_the_file_and_line_that_raised(
    config_factory: Any,
) -> None:
    faults = _faults(config_factory, "raise")
    assert faults, "the glitch must be recorded"
    first = faults[0]
    assert first["error"] == "RuntimeError: encoder glitch"
    assert first["where"] == f"{__file__}:{_raise_line()} in predict"


def test_malformed_output_has_no_location(config_factory: Any) -> None:
    faults = _faults(config_factory, "nan")
    assert faults and "not finite" in faults[0]["error"]
    assert "where" not in faults[0]  # the check's own line would mislead


def test_describe_names_the_location() -> None:
    try:
        raise ValueError("bad")
    except ValueError as exc:
        where = raised_at(exc)
    assert where.startswith(f"{__file__}:") and where.endswith(
        " in test_describe_names_the_location"
    )
    fault = Fault("localizer", "glitchy", "glitch_plugin", "predict", "ValueError: bad", where)
    assert fault.describe().endswith(f"ValueError: bad (at {where})")
    assert Fault("monitor", "m", "p", "evaluate", "bad output").to_json() == {
        "kind": "monitor",
        "part": "m",
        "plugin": "p",
        "stage": "evaluate",
        "error": "bad output",
    }


@pytest.mark.parametrize("exc", [RuntimeError("no traceback")])
def test_an_exception_never_raised_has_no_location(exc: BaseException) -> None:
    assert raised_at(exc) == ""
