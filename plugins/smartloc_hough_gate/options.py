"""Options of the Hough gate: :class:`smartloc.features.hough_options.HoughOptions`."""

from __future__ import annotations

from smartloc.features.hough_options import HoughOptions

__all__ = ["HoughOptions"]
