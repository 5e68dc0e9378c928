"""The plugin manager: entry points, refusal of mismatched hook implementations, tracing."""

from __future__ import annotations

import os
import subprocess
import sys
from typing import Any

import pytest

from smartloc import hookimpl
from smartloc.errors import PluginError
from smartloc.hookspecs import LocalizerSpec, NoOptions
from smartloc.registry import build_registry

BUILTINS = {"behaviours", "dead_reckoning", "hough_gate", "replay", "smart_monitors"}


def test_builtins_come_through_the_entry_point_group() -> None:
    registry = build_registry()
    infos = {i.name: i for i in registry.plugins()}
    assert set(infos) >= BUILTINS
    for name in BUILTINS:
        assert infos[name].distribution == "smartloc"
        assert infos[name].version
    assert infos["hough_gate"].monitors == ("hough_gate",)
    assert infos["hough_gate"].hooks == ("smartloc_monitors",)
    assert infos["replay"].localizers == ("replay_figures",)
    assert infos["replay"].sources == ("recorded",)
    assert set(infos["behaviours"].behaviours) == {
        "motion",
        "pose_source",
        "samples",
        "seed",
        "speech",
        "update_gate",
    }
    assert registry.localizer("dead_reckoning").plugin == "dead_reckoning"


def test_no_entry_points_no_plugins() -> None:
    registry = build_registry(entry_points=False)
    assert registry.plugins() == []
    with pytest.raises(PluginError, match="no plugin provides a localizer named 'mcl'"):
        registry.localizer("mcl")


class WrongArgument:
    @hookimpl
    def smartloc_cycle_start(self, cycle: int, scan: Any) -> None:
        pass


class UnknownHook:
    @hookimpl
    def smartloc_localisers(self) -> list[Any]:
        return []


class NotASpec:
    @hookimpl
    def smartloc_localizers(self) -> list[Any]:
        return ["mcl"]


class Twice:
    @hookimpl
    def smartloc_localizers(self) -> list[Any]:
        return [LocalizerSpec("dead_reckoning", NoOptions, lambda o, c: None)]  # type: ignore[arg-type,return-value]


def test_mismatched_hookimpl_is_refused_naming_plugin_hook_and_argument() -> None:
    with pytest.raises(PluginError) as err:
        build_registry(entry_points=False, extra=[("wrong_arg", WrongArgument())])
    text = str(err.value)
    assert "wrong_arg" in text and "smartloc_cycle_start" in text and "scan" in text


def test_unknown_hook_name_is_refused() -> None:
    with pytest.raises(PluginError) as err:
        build_registry(entry_points=False, extra=[("typo", UnknownHook())])
    assert "typo" in str(err.value) and "smartloc_localisers" in str(err.value)


def test_malformed_specs_and_duplicate_names_are_refused() -> None:
    with pytest.raises(PluginError, match="returned str, expected LocalizerSpec"):
        build_registry(entry_points=False, extra=[("bad", NotASpec())])
    with pytest.raises(
        PluginError, match="provided twice: by plugin 'dead_reckoning' and by 'twice'"
    ):
        build_registry(extra=[("twice", Twice())])


def test_blocked_plugins_are_not_loaded() -> None:
    registry = build_registry(block=["hough_gate"])
    assert "hough_gate" not in registry.monitors
    assert "smart_monitors" in registry.monitors


def test_trace_env_var_traces_hook_calls() -> None:
    code = (
        "from smartloc.registry import build_registry\n"
        "r = build_registry(entry_points=False)\n"
        "r.pm.hook.smartloc_cycle_end(cycle=0, record={})\n"
    )
    env = {**os.environ, "SMARTLOC_TRACE_HOOKS": "1"}
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True
    )
    assert "smartloc_cycle_end" in out.stderr
    quiet = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env={**os.environ, "SMARTLOC_TRACE_HOOKS": "0"},
        check=True,
    )
    assert "smartloc_cycle_end" not in quiet.stderr
