"""PNML import and export of nets (the entry points :mod:`smartloc.net.io` dispatches to).

The implementation lives in :mod:`smartloc.net.pnml`: a safe reader for the ISO/IEC 15909-2
P/T grammar and the PIPE and Jarp dialects, and a writer of the standard grammar with smartloc's
``toolspecific`` extensions. See ``docs/pnml.md``.
"""

from __future__ import annotations

from smartloc.net.pnml import (
    PNML_NAMESPACE,
    PTNET_TYPE,
    Dialect,
    PnmlDocument,
    dump_pnml,
    load_pnml,
    parse_pnml,
    read_pnml,
    save_pnml,
)

__all__ = [
    "PNML_NAMESPACE",
    "PTNET_TYPE",
    "Dialect",
    "PnmlDocument",
    "dump_pnml",
    "load_pnml",
    "parse_pnml",
    "read_pnml",
    "save_pnml",
]
