"""Reading and writing robot data: CARMEN and CMU laser logs, TUM trajectories."""

from __future__ import annotations

from smartloc.io.carmen import iter_carmen, read_carmen, write_carmen
from smartloc.io.cmu import read_cmu
from smartloc.io.records import LaserScan, OdometryReading, TruePose
from smartloc.io.robot_log import RobotLog, read_log, summarize_log
from smartloc.io.tum import Trajectory, read_tum, write_tum

__all__ = [
    "LaserScan",
    "OdometryReading",
    "RobotLog",
    "Trajectory",
    "TruePose",
    "iter_carmen",
    "read_carmen",
    "read_cmu",
    "read_log",
    "read_tum",
    "summarize_log",
    "write_carmen",
    "write_tum",
]
