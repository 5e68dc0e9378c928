"""docs/plugins.md documents every hook with its exact signature and every built-in option."""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest

from smartloc import hookspecs
from smartloc.registry import build_registry

PAGE = Path(__file__).resolve().parents[2] / "docs" / "plugins.md"

#: Built-in parts documented on the page (other engineers' plugins have their own pages).
BUILTIN_PARTS = {
    "localizers": ["dead_reckoning", "replay_figures"],
    "monitors": ["hough_gate", "smart_monitors"],
    "behaviours": ["motion", "pose_source", "update_gate", "speech", "samples", "seed"],
    "sources": ["recorded"],
}


def _hooks() -> list[str]:
    return sorted(n for n in dir(hookspecs) if n.startswith("smartloc_"))


@pytest.mark.parametrize("name", _hooks())
def test_every_hook_is_on_the_page_with_its_exact_signature(name: str) -> None:
    text = PAGE.read_text(encoding="utf-8")
    signature = f"{name}{inspect.signature(getattr(hookspecs, name))}".replace("'", "")
    assert f"`{signature}`" in text, f"docs/plugins.md lacks the hook {signature}"


def test_every_builtin_option_is_documented() -> None:
    text = PAGE.read_text(encoding="utf-8")
    registry = build_registry()
    tables = {
        "localizers": registry.localizers,
        "monitors": registry.monitors,
        "behaviours": registry.behaviours,
        "sources": registry.sources,
    }
    for kind, names in BUILTIN_PARTS.items():
        for name in names:
            assert f"`{name}`" in text, f"{kind[:-1]} {name} is not on docs/plugins.md"
            model = tables[kind][name].spec.options_model
            for field in model.model_fields:
                assert f"`{field}`" in text, f"option {field} of {name} is not documented"
