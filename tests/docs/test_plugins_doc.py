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
    "monitors": ["hough_gate", "smart_monitors", "update_timeout"],
    "behaviours": ["motion", "pose_source", "update_gate", "speech", "samples", "seed"],
    "sources": ["recorded"],
}


#: Built-in parts whose options are documented on a page of their own (tested there).
OWN_PAGES = {"mcl": "mcl.md", "lem": "lem.md", "lem_monitor": "lem.md", "simulator": "simulator.md"}


def test_every_registered_builtin_part_has_its_page() -> None:
    """A part added to a built-in plugin is listed above, so its options are checked somewhere."""
    registry = build_registry()
    registered = {
        name
        for table in (registry.localizers, registry.monitors, registry.behaviours, registry.sources)
        for name in table
    }
    listed = {name for names in BUILTIN_PARTS.values() for name in names} | set(OWN_PAGES)
    assert registered <= listed, f"not documented anywhere: {sorted(registered - listed)}"
    for name, page in OWN_PAGES.items():
        text = (PAGE.parent / page).read_text(encoding="utf-8")
        assert f"`{name}`" in text, f"{name} is not on docs/{page}"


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
