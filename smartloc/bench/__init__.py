"""Benchmarks behind ``smartloc bench <name>``: each module holds one click ``command``.

Shared timing and the JSON result envelope live in :mod:`smartloc.bench._timing`.
"""

from __future__ import annotations

__all__: list[str] = []
