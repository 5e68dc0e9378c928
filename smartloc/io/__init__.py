"""Reading and writing robot data: CARMEN and CMU laser logs, TUM trajectories."""

from __future__ import annotations

from smartloc.io.records import LaserScan, OdometryReading, TruePose

__all__ = ["LaserScan", "OdometryReading", "TruePose"]
