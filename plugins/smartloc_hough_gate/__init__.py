"""The Hough feature gate: polygonal vs non-polygonal surroundings (ALGORITHMS II.1).

The ``hough_gate`` monitor extracts Hough line features from each cycle's scan
(:func:`~smartloc_hough_gate.hough.detect_lines`) and raises ``Polygonal`` when at least one
feature has more votes than the threshold, ``NotPolygonal`` otherwise. The features are shared
with the monitors after it as ``view.products["hough_gate.lines"]`` (a
:class:`~smartloc_hough_gate.hough.HoughResult`); other plugins (e.g. the angle similarity of
MCL) can call :func:`detect_lines` directly.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from smartloc.hookspecs import CycleView, MonitorOutput, MonitorSpec, SetupContext, hookimpl
from smartloc_hough_gate.options import HoughOptions

if TYPE_CHECKING:
    from smartloc_hough_gate.hough import HoughLine, HoughResult, detect_lines

__all__ = [
    "PRODUCT_KEY",
    "HoughGate",
    "HoughLine",
    "HoughOptions",
    "HoughResult",
    "detect_lines",
    "smartloc_monitors",
]


def __getattr__(name: str) -> Any:
    """``HoughLine``, ``HoughResult`` and ``detect_lines`` load the numba kernels on first use."""
    if name in ("HoughLine", "HoughResult", "detect_lines"):
        from smartloc_hough_gate import hough

        return getattr(hough, name)
    raise AttributeError(f"module 'smartloc_hough_gate' has no attribute {name!r}")


#: Key of the shared features in ``CycleView.products``.
PRODUCT_KEY = "hough_gate.lines"


class HoughGate:
    """Raises Polygonal / NotPolygonal from the cycle's scan."""

    def __init__(self, options: HoughOptions) -> None:
        from smartloc_hough_gate.hough import detect_lines

        self.options = options
        self._detect = detect_lines

    def evaluate(self, view: CycleView) -> MonitorOutput:
        """Detect features; no event when the cycle has no scan."""
        scan = view.frame.scan
        if scan is None:
            return MonitorOutput()
        result: HoughResult = self._detect(scan, self.options)
        view.products[PRODUCT_KEY] = result
        return MonitorOutput(
            events=("Polygonal",) if result.polygonal else ("NotPolygonal",),
            figures={
                "hough_features": float(len(result.lines)),
                "hough_max_votes": float(result.max_votes),
                "hough_threshold": result.threshold,
            },
        )


def _create(options: HoughOptions, context: SetupContext) -> HoughGate:
    return HoughGate(options)


@hookimpl
def smartloc_monitors() -> list[MonitorSpec[Any]]:
    """The ``hough_gate`` monitor."""
    return [
        MonitorSpec(
            name="hough_gate",
            options_model=HoughOptions,
            create=_create,
            events=("Polygonal", "NotPolygonal"),
            description="Hough line features; Polygonal iff a peak exceeds T_H (II.1)",
        )
    ]
