"""The figures of a run: pose errors against the truth, convergence, wrong absolute poses.

Computed from the cycle records alone (the published pose, its source and the frame's truth),
so ``smartloc run``, ``smartloc replay`` and the demo summarise the same way:

- ``position_error_m`` and ``heading_error_deg``: ``{median, p95, max}`` over the cycles that
  published an *absolute* pose (``pose_source == "localizer"``) and know the truth;
- ``converged_after_scans``: how many scans the run took until its first absolute pose (the
  cycle number plus one), ``None`` if it never published one;
- ``wrong_absolute_poses``: absolute poses farther than ``wrong_threshold_m`` (0.5 m) from the
  truth — the number that must be zero;
- ``pose_source_share``: the fraction of cycles per pose source (localizer, odometry, none).
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

__all__ = ["WRONG_THRESHOLD_M", "ErrorSeries", "error_series", "summarize_cycles"]

#: An absolute pose farther than this from the truth is wrong, metres.
WRONG_THRESHOLD_M = 0.5

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class ErrorSeries:
    """Per-cycle errors of the published pose.

    Attributes:
        position_m: ``(C,)`` distance to the truth, metres (NaN without pose or truth).
        heading_deg: ``(C,)`` absolute heading error, degrees (NaN likewise).
        absolute: ``(C,)`` True where the cycle published an absolute (localizer) pose.
    """

    position_m: FloatArray
    heading_deg: FloatArray
    absolute: npt.NDArray[np.bool_]


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def error_series(cycles: Sequence[Mapping[str, Any]]) -> ErrorSeries:
    """Errors of every cycle's published pose against the truth stored in its inputs."""
    n = len(cycles)
    pos = np.full(n, np.nan)
    head = np.full(n, np.nan)
    absolute = np.zeros(n, dtype=bool)
    for i, c in enumerate(cycles):
        absolute[i] = c.get("pose_source") == "localizer"
        pose = c.get("pose")
        truth = (c.get("inputs") or {}).get("truth")
        if pose is None or truth is None:
            continue
        pos[i] = math.hypot(pose[0] - truth[0], pose[1] - truth[1])
        head[i] = abs(math.degrees(_wrap(pose[2] - truth[2])))
    return ErrorSeries(position_m=pos, heading_deg=head, absolute=absolute)


def _stats(values: FloatArray) -> dict[str, float] | None:
    v = values[np.isfinite(values)]
    if v.size == 0:
        return None
    return {
        "median": float(np.median(v)),
        "p95": float(np.percentile(v, 95)),
        "max": float(np.max(v)),
    }


def summarize_cycles(
    cycles: Sequence[Mapping[str, Any]], *, wrong_threshold_m: float = WRONG_THRESHOLD_M
) -> dict[str, Any]:
    """The run's figures (see the module docstring) from its cycle records.

    Args:
        cycles: The cycle records as JSON mappings (``CycleRecord.to_json()``).
        wrong_threshold_m: Distance above which an absolute pose counts as wrong, metres.

    Returns:
        A JSON-ready mapping: ``cycles``, ``has_truth``, ``position_error_m``,
        ``heading_error_deg`` (``None`` without truth or absolute poses),
        ``converged_after_scans``, ``error_at_convergence_m``, ``wrong_absolute_poses``
        (``None`` without truth), ``max_error_after_convergence_m``, ``pose_source_share``,
        ``events``.
    """
    n = len(cycles)
    series = error_series(cycles)
    has_truth = any((c.get("inputs") or {}).get("truth") is not None for c in cycles)
    first_abs = np.flatnonzero(series.absolute)
    converged = int(first_abs[0]) + 1 if first_abs.size else None
    abs_pos = np.where(series.absolute, series.position_m, np.nan)
    abs_head = np.where(series.absolute, series.heading_deg, np.nan)
    wrong: int | None = None
    if has_truth:
        wrong = int(np.count_nonzero(np.nan_to_num(abs_pos, nan=0.0) > wrong_threshold_m))
    sources = Counter(str(c.get("pose_source", "none")) for c in cycles)
    events: Counter[str] = Counter()
    for c in cycles:
        events.update(c.get("events", ()))
    at_conv = None
    if converged is not None and math.isfinite(series.position_m[converged - 1]):
        at_conv = float(series.position_m[converged - 1])
    return {
        "cycles": n,
        "has_truth": has_truth,
        "position_error_m": _stats(abs_pos),
        "heading_error_deg": _stats(abs_head),
        "absolute_poses": int(series.absolute.sum()),
        "converged_after_scans": converged,
        "error_at_convergence_m": at_conv,
        "wrong_absolute_poses": wrong,
        "wrong_threshold_m": wrong_threshold_m,
        "pose_source_share": {k: v / n for k, v in sorted(sources.items())} if n else {},
        "events": dict(sorted(events.items())),
    }
