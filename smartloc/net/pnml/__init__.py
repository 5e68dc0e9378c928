"""PNML files: a safe reader for the standard grammar and the PIPE/Jarp dialects, and a writer.

:func:`load_pnml` and :func:`dump_pnml` are the entry points; :func:`parse_pnml` also tells
which dialect was read and what was noticed on the way (see ``docs/pnml.md``).
"""

from __future__ import annotations

from smartloc.net.pnml.layout import layout
from smartloc.net.pnml.pipe_writer import dump_pipe, pipe_losses
from smartloc.net.pnml.reader import (
    PNML_NAMESPACE,
    PTNET_TYPE,
    Dialect,
    PnmlDocument,
    load_pnml,
    parse_pnml,
    read_pnml,
)
from smartloc.net.pnml.writer import WRITE_DIALECTS, dump_pnml, save_pnml

__all__ = [
    "PNML_NAMESPACE",
    "PTNET_TYPE",
    "WRITE_DIALECTS",
    "Dialect",
    "PnmlDocument",
    "dump_pipe",
    "dump_pnml",
    "layout",
    "load_pnml",
    "parse_pnml",
    "pipe_losses",
    "read_pnml",
    "save_pnml",
]
