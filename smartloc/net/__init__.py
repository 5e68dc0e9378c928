"""Petri nets: model, YAML/PNML files, compiled index arrays and the token engine.

This subpackage imports nothing from the rest of smartloc, so it is usable alone as a
Petri-net library.
"""

from __future__ import annotations

from smartloc.net.compiled import CompiledNet, compile_net
from smartloc.net.model import Net, Place, Property, Transition

__all__ = [
    "CompiledNet",
    "Net",
    "Place",
    "Property",
    "Transition",
    "compile_net",
]
