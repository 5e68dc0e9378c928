"""The gate's line detector: :mod:`smartloc.features.hough`, re-exported for plugin users."""

from __future__ import annotations

from smartloc.features.hough import (
    HoughAccumulator,
    HoughLine,
    HoughResult,
    accumulate,
    detect_lines,
    scan_points,
    threshold_for,
)
from smartloc.features.hough_options import HoughOptions

__all__ = [
    "HoughAccumulator",
    "HoughLine",
    "HoughOptions",
    "HoughResult",
    "accumulate",
    "detect_lines",
    "scan_points",
    "threshold_for",
]
