"""PNML files: a safe reader for the standard grammar and the PIPE/Jarp dialects, and a writer.

:func:`load_pnml` and :func:`dump_pnml` are the entry points; :func:`parse_pnml` also tells
which dialect was read and what was noticed on the way (see ``docs/pnml.md``).
"""

from __future__ import annotations

from smartloc.net.pnml.reader import (
    PNML_NAMESPACE,
    PTNET_TYPE,
    Dialect,
    PnmlDocument,
    load_pnml,
    parse_pnml,
    read_pnml,
)
from smartloc.net.pnml.writer import dump_pnml, layout, save_pnml

__all__ = [
    "PNML_NAMESPACE",
    "PTNET_TYPE",
    "Dialect",
    "PnmlDocument",
    "dump_pnml",
    "layout",
    "load_pnml",
    "parse_pnml",
    "read_pnml",
    "save_pnml",
]
