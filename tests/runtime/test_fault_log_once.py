"""A part failing every cycle is warned about once; every cycle still records the fault."""

from __future__ import annotations

from typing import Any

import pytest

from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config, open_source
from smartloc.runtime.faults import Fault, log_fault
from tests.runtime.test_fault_location import GOOD, GlitchPlugin


def test_the_same_fault_every_cycle_is_one_warning(
    config_factory: Any, caplog: pytest.LogCaptureFixture
) -> None:
    path = config_factory(
        [GOOD] * 6,
        localizers=[{"plugin": "glitchy"}, {"plugin": "dead_reckoning"}],
    )
    registry = build_registry(extra=[("glitch_plugin", GlitchPlugin())])
    loaded = load_config(path, registry)
    runtime = Runtime(loaded, registry)
    with caplog.at_level("DEBUG", logger="smartloc.runtime"):
        result = runtime.run(open_source(loaded, runtime), keep_records=True)
    assert sum(1 for r in result.records if r.faults) == 5  # cycles 1..5 raise
    warnings = [r for r in caplog.records if r.levelname == "WARNING" and "encoder" in r.message]
    assert len(warnings) == 1
    assert warnings[0].message.endswith("(the same fault again is recorded, not logged)")
    debug = [r for r in caplog.records if r.levelname == "DEBUG" and "encoder" in r.message]
    assert len(debug) == 4


def test_a_different_fault_is_warned_about_too(caplog: pytest.LogCaptureFixture) -> None:
    logged: set[str] = set()
    a = Fault("localizer", "x", "p", "predict", "RuntimeError: a")
    b = Fault("localizer", "x", "p", "update", "RuntimeError: a")
    with caplog.at_level("WARNING", logger="smartloc.runtime"):
        for fault in (a, a, b):
            log_fault(fault, logged)
        log_fault(a)  # without a set: every time
    assert [r.message.split(":")[0] for r in caplog.records] == [
        "localizer x (plugin p) failed in predict",
        "localizer x (plugin p) failed in update",
        "localizer x (plugin p) failed in predict",
    ]
