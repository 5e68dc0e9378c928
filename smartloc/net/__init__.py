"""Petri nets: model, YAML/PNML files, compiled index arrays and the token engine.

This subpackage imports nothing from the rest of smartloc, so it is usable alone as a
Petri-net library.
"""

from __future__ import annotations

from smartloc.net.compiled import CompiledNet, compile_net
from smartloc.net.io import load_net, save_net
from smartloc.net.model import Net, Place, Property, Transition
from smartloc.net.pnml import dump_pnml, load_pnml, parse_pnml
from smartloc.net.validate import check_net, ensure_valid
from smartloc.net.yaml_io import dump_net_yaml, load_net_yaml, parse_net_yaml

__all__ = [
    "CompiledNet",
    "Net",
    "Place",
    "Property",
    "Transition",
    "check_net",
    "compile_net",
    "dump_net_yaml",
    "dump_pnml",
    "ensure_valid",
    "load_net",
    "load_net_yaml",
    "load_pnml",
    "parse_net_yaml",
    "parse_pnml",
    "save_net",
]
