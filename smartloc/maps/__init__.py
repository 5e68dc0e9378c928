"""Occupancy grid maps: the grid, map file formats, ray casting and the likelihood field.

The grid (:mod:`smartloc.maps.grid`) is imported here; ray casting
(:mod:`smartloc.maps.raycast`) and the likelihood field (:mod:`smartloc.maps.likelihood`) load
numba and scipy, so import them from their modules when needed.
"""

from __future__ import annotations

from smartloc.maps.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid

__all__ = ["FREE", "OCCUPIED", "UNKNOWN", "OccupancyGrid"]
