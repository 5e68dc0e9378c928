"""Scan features shared by localizers, monitors and map building (Hough line features).

``smartloc.features.hough`` compiles numba kernels on import; import it where it is used.
"""

from __future__ import annotations

from smartloc.features.hough_options import HoughOptions

__all__ = ["HoughOptions"]
