"""Occupancy grid maps: the grid, map file formats, ray casting and the likelihood field.

The grid (:mod:`smartloc.maps.grid`) and :func:`load_map` are imported here; ray casting
(:mod:`smartloc.maps.raycast`), the likelihood field (:mod:`smartloc.maps.likelihood`) and maps
from logs (:mod:`smartloc.maps.from_scans`) load numba and scipy, so import them from their
modules when needed. See ``docs/maps.md``.
"""

from __future__ import annotations

from smartloc.maps.formats import load_map, map_format
from smartloc.maps.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid

__all__ = ["FREE", "OCCUPIED", "UNKNOWN", "OccupancyGrid", "load_map", "map_format"]
