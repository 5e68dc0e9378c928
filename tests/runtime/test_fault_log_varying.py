"""A fault whose message changes every cycle is still warned about once.

The once-only warning keyed faults by their whole description, message included, so an
exception carrying the cycle's values (``index 412 is out of bounds``) warned every cycle.
The same exception type raised at the same line is the same fault; every record still
holds the full message.
"""

from __future__ import annotations

from typing import Any

import pytest

from smartloc import hookimpl
from smartloc.hookspecs import LocalizerSpec
from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config, open_source
from smartloc.runtime.faults import Fault, log_fault
from tests.runtime.test_fault_location import GOOD, GlitchOptions, Glitchy


class Counting(Glitchy):
    """Raises in predict from the second cycle with the call count in the message."""

    def predict(self, motion: Any, frame: Any) -> None:
        self.calls += 1
        if self.calls >= 2:
            raise IndexError(f"index {400 + self.calls} is out of bounds")


class CountingPlugin:
    @hookimpl
    def smartloc_localizers(self) -> list[LocalizerSpec[Any]]:
        return [LocalizerSpec("counting", GlitchOptions, lambda o, c: Counting(o))]


def test_a_message_with_the_cycles_values_is_one_warning(
    config_factory: Any, caplog: pytest.LogCaptureFixture
) -> None:
    path = config_factory(
        [GOOD] * 6, localizers=[{"plugin": "counting"}, {"plugin": "dead_reckoning"}]
    )
    registry = build_registry(extra=[("counting_plugin", CountingPlugin())])
    loaded = load_config(path, registry)
    runtime = Runtime(loaded, registry)
    with caplog.at_level("WARNING", logger="smartloc.runtime"):
        result = runtime.run(open_source(loaded, runtime), keep_records=True)
    errors = [f["error"] for r in result.records for f in r.to_json()["faults"]]
    assert errors == [f"IndexError: index {400 + k} is out of bounds" for k in range(2, 7)]
    warnings = [r for r in caplog.records if "out of bounds" in r.message]
    assert len(warnings) == 1


def test_another_line_or_type_is_another_fault(caplog: pytest.LogCaptureFixture) -> None:
    logged: set[str] = set()
    here = "plugin.py:10 in predict"
    faults = [
        Fault("localizer", "x", "p", "predict", "IndexError: index 1", here),
        Fault("localizer", "x", "p", "predict", "IndexError: index 2", here),  # same way
        Fault("localizer", "x", "p", "predict", "IndexError: index 3", "plugin.py:11 in predict"),
        Fault("localizer", "x", "p", "predict", "KeyError: 'a'", here),
        Fault("localizer", "x", "p", "update", "bad pose", ""),  # malformed output: by text
        Fault("localizer", "x", "p", "update", "bad pose", ""),
        Fault("localizer", "x", "p", "update", "bad covariance", ""),
    ]
    with caplog.at_level("WARNING", logger="smartloc.runtime"):
        for fault in faults:
            log_fault(fault, logged)
    warned = [r.message.split(" (the same")[0] for r in caplog.records]
    assert warned == [faults[i].describe() for i in (0, 2, 3, 4, 6)]
