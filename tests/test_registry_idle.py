"""A plugin whose functions lack the @smartloc.hookimpl mark is pointed out, not ignored."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pluggy
import pytest
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.errors import ConfigError
from smartloc.registry import build_registry
from smartloc.runtime import load_config

GOOD = {"figures": {"v_s_mm2": 1e6, "reliability": 0.9, "corruption": 0.0}}

wrong_mark = pluggy.HookimplMarker("smartlock")  # another project's marker: pluggy ignores it


class Unmarked:
    def smartloc_localizers(self) -> list[Any]:  # no @hookimpl at all
        return []

    @wrong_mark
    def smartloc_monitors(self) -> list[Any]:
        return []


def test_idle_plugins_names_the_unmarked_hook_functions() -> None:
    registry = build_registry(extra=[("battery", Unmarked())])
    assert registry.idle_plugins() == {"battery": ("smartloc_localizers", "smartloc_monitors")}
    assert build_registry().idle_plugins() == {}  # every built-in implements its hooks


def test_a_config_naming_its_part_says_the_plugin_implements_no_hook(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from tests.runtime.conftest import write_config

    path = write_config(tmp_path, [GOOD], monitors=[{"plugin": "battery"}])
    with pytest.raises(ConfigError) as info:
        load_config(path, build_registry(extra=[("battery", Unmarked())]))
    (diag,) = info.value.diagnostics
    assert diag.message == "no plugin provides a monitor named 'battery'"
    assert "plugin 'battery' (smartloc_localizers, smartloc_monitors not marked)" in diag.hint
    assert "from smartloc import hookimpl" in diag.hint


def test_smartloc_plugins_warns_about_it(monkeypatch: pytest.MonkeyPatch) -> None:
    import smartloc.registry as registry_module

    real = registry_module.build_registry
    monkeypatch.setattr(
        registry_module, "build_registry", lambda: real(extra=[("battery", Unmarked())])
    )
    text = CliRunner().invoke(main, ["plugins"])
    assert text.exit_code == 0, text.output
    assert "warning: plugin battery implements no hook: smartloc_localizers," in text.output
    data = json.loads(CliRunner().invoke(main, ["plugins", "--format", "json"]).output)
    assert data["without_hooks"] == {"battery": ["smartloc_localizers", "smartloc_monitors"]}
