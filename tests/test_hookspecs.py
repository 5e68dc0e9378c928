"""The hook specifications: project name, markers, one docstring with the exact signature."""

from __future__ import annotations

import inspect

import pluggy

import smartloc
from smartloc import hookspecs

HOOKS = [
    "smartloc_localizers",
    "smartloc_monitors",
    "smartloc_behaviours",
    "smartloc_sources",
    "smartloc_cycle_start",
    "smartloc_event_dispatched",
    "smartloc_transition_fired",
    "smartloc_cycle_end",
]


def hook_names() -> list[str]:
    return [n for n in dir(hookspecs) if n.startswith("smartloc_")]


def test_every_hook_is_known_and_marked() -> None:
    assert sorted(hook_names()) == sorted(HOOKS)
    for name in HOOKS:
        fn = getattr(hookspecs, name)
        assert hasattr(fn, "smartloc_spec"), name


def test_docstring_states_the_exact_signature() -> None:
    for name in HOOKS:
        fn = getattr(hookspecs, name)
        doc = " ".join(inspect.getdoc(fn).split())  # type: ignore[union-attr]
        signature = f"{name}{inspect.signature(fn)}".replace("'", "")
        assert f"Signature: ``{signature}``" in doc, (name, signature)


def test_hookimpl_marker_is_shared_and_uses_the_project_name() -> None:
    assert smartloc.hookimpl is hookspecs.hookimpl
    assert hookspecs.PROJECT_NAME == "smartloc"
    pm = pluggy.PluginManager("smartloc")
    pm.add_hookspecs(hookspecs)

    class P:
        @smartloc.hookimpl
        def smartloc_monitors(self) -> list[object]:
            return []

    pm.register(P())
    assert pm.hook.smartloc_monitors() == [[]]
