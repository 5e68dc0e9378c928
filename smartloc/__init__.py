"""smartloc: indoor mobile-robot localization whose behaviour logic is a Petri net in a file.

The net model, file formats and token engine live in :mod:`smartloc.net` (usable alone as a
Petri-net library); the plugin hooks in :mod:`smartloc.hookspecs`; the command line in
:mod:`smartloc.cli`.

Plugins mark their hook implementations with :data:`smartloc.hookimpl`. The runtime API
(``Runtime``, ``load_config``, ``open_source``, ``build_registry``) is importable from here; it
is loaded on first use so ``import smartloc`` stays light.
"""

from __future__ import annotations

from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import pluggy

if TYPE_CHECKING:
    from smartloc.registry import build_registry
    from smartloc.runtime import Runtime, load_config, open_source

__all__ = [
    "Runtime",
    "__version__",
    "build_registry",
    "hookimpl",
    "load_config",
    "open_source",
]

__version__ = "0.1.0"

hookimpl = pluggy.HookimplMarker("smartloc")
"""Marks a plugin function as the implementation of the smartloc hook with the same name."""

_LAZY = MappingProxyType(
    {
        "Runtime": "smartloc.runtime",
        "load_config": "smartloc.runtime",
        "open_source": "smartloc.runtime",
        "build_registry": "smartloc.registry",
    }
)


def __getattr__(name: str) -> Any:
    """Load the runtime API on first use."""
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'smartloc' has no attribute {name!r}")
