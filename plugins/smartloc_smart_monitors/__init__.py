"""Smart-localization monitors of seed 001 (ALGORITHMS II.5): v(s), reliability, corruption.

Each cycle the ``smart_monitors`` monitor raises one of ``LocSucc`` / ``NotLocSucc`` and, when
the corruption ratio is known, one of ``Obstacles`` / ``NotObstacles``:

- ``LocSucc ⇔ v(s) < v_threshold_mm2 ∧ reliability ≥ reliability_min`` [S; τ_rel G];
- ``Obstacles ⇔ corruption > corruption_max ∧ ¬(reliability ≥ reliability_min)`` [S; τ_c and
  the conjunction G]; with ``crowd_near_m`` set, Obstacles also needs a share of at least
  ``crowd_near_share`` of the valid beams to read under ``crowd_near_m`` [G, off by default].
  That evidence does not depend on any pose: after a kidnapping the corruption ratio at the
  (now wrong) odometry pose is high too, but nobody stands round the robot, so the update is
  not skipped and the filter can find the robot again.

The figures come from the localizer when it reports them (``v_s_mm2``, ``reliability``,
``corruption``, e.g. the figures-replay localizer or MCL); otherwise the monitor computes them:
v(s) = (1/N) Σ ‖p_i − p̄‖² over the samples, in mm² (and m²) [S]; reliability = fraction of
valid beams with ``|z − ẑ(x̂)| < tolerance·ẑ(x̂)`` at the estimate x̂; corruption = the fraction
with ``|z − ẑ(x_odo)| ≥ tolerance·ẑ(x_odo)`` at the odometry-predicted pose [S def, G details],
ray-cast in the run's map.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field

from smartloc.hookspecs import CycleView, MonitorOutput, MonitorSpec, SetupContext, hookimpl
from smartloc.io.records import LaserScan
from smartloc.se2 import Pose2D, compose
from smartloc_smart_monitors.update_timeout import update_timeout_spec

__all__ = [
    "SmartMonitorOptions",
    "SmartMonitors",
    "beam_agreement",
    "decide",
    "near_share",
    "sample_spread_mm2",
    "smartloc_monitors",
]

FloatArray = npt.NDArray[np.float64]


class SmartMonitorOptions(BaseModel):
    """Thresholds of the smart-localization events (the paper's values as defaults)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    v_threshold_mm2: float = Field(
        3.0e7, gt=0, description="Local iff v(s) < this, mm² (3e7 mm² = 30 m²) [S]."
    )
    reliability_min: float = Field(
        0.5, ge=0, le=1, description="Success needs reliability ≥ this, fraction [G]."
    )
    corruption_max: float = Field(
        0.5, ge=0, le=1, description="Obstacles needs corruption > this, fraction [G]."
    )
    obstacles_need_failure: bool = Field(
        True, description="Obstacles only when reliability is below reliability_min [G]."
    )
    tolerance: float = Field(
        0.10, gt=0, lt=1, description="A beam agrees when |z − ẑ| < tolerance·ẑ [G]."
    )
    corruption_mode: Literal["all", "front"] = Field(
        "all", description="Count every disagreeing beam, or only z < ẑ (people in front)."
    )
    raycast_method: Literal["auto", "exact", "edt", "lut"] = Field(
        "auto", description="Ray caster used when the figures must be computed."
    )
    crowd_near_m: float | None = Field(
        None,
        gt=0,
        description="Obstacles also needs beams closer than this, metres (None: the paper's "
        "rule alone) [G].",
    )
    crowd_near_share: float = Field(
        0.3,
        ge=0,
        le=1,
        description="With crowd_near_m: the share of valid beams that must read closer, "
        "fraction [G].",
    )


def near_share(scan: LaserScan, near_m: float) -> float:
    """Fraction of the scan's valid beams that read closer than ``near_m`` metres (0 if none)."""
    valid = scan.valid
    n = int(np.count_nonzero(valid))
    if n == 0:
        return 0.0
    return float(np.count_nonzero(scan.ranges[valid] < near_m)) / n


def sample_spread_mm2(samples: FloatArray) -> float:
    """v(s) = (1/N) Σ ‖p_i − p̄‖² of sample positions given in metres, returned in mm²."""
    xy = np.asarray(samples, dtype=np.float64)[:, :2] * 1000.0
    return float(np.sum(np.var(xy, axis=0)))


def beam_agreement(
    measured: FloatArray,
    expected: FloatArray,
    max_range: float,
    tolerance: float,
    mode: Literal["all", "front"] = "all",
) -> tuple[float, float]:
    """Fractions of the usable beams that agree and that are corrupted.

    A beam is usable when the measurement returned (finite, positive, below ``max_range``)
    and the expected range is positive and finite.

    Args:
        measured: ``(B,)`` measured ranges, metres.
        expected: ``(B,)`` ranges ray-cast in the map, metres.
        max_range: The sensor's maximum range.
        tolerance: Relative tolerance (0.10 in the paper).
        mode: ``all`` counts every disagreeing beam as corrupted; ``front`` only those that
            are shorter than expected (an obstacle in front).

    Returns:
        ``(agreeing fraction, corrupted fraction)``; ``(0, 0)`` when no beam is usable.
    """
    z = np.asarray(measured, dtype=np.float64)
    zh = np.asarray(expected, dtype=np.float64)
    usable = np.isfinite(z) & (z > 0) & (z < max_range) & np.isfinite(zh) & (zh > 0)
    n = int(np.count_nonzero(usable))
    if n == 0:
        return 0.0, 0.0
    err = np.abs(z[usable] - zh[usable])
    agree = err < tolerance * zh[usable]
    bad = ~agree
    if mode == "front":
        bad &= z[usable] < zh[usable]
    return float(np.count_nonzero(agree)) / n, float(np.count_nonzero(bad)) / n


def decide(figures: dict[str, float], options: SmartMonitorOptions) -> tuple[str, ...]:
    """The events for a cycle's figures (see the module docstring for the rules).

    Args:
        figures: Must hold ``v_s_mm2`` and ``reliability`` for a success; ``corruption`` for a
            crowd decision (without it neither Obstacles nor NotObstacles is raised);
            ``near_share`` when ``options.crowd_near_m`` is set (missing: 0, no crowd).
        options: Thresholds.

    Returns:
        ``(LocSucc|NotLocSucc[, Obstacles|NotObstacles])``.
    """
    v = figures.get("v_s_mm2")
    rel = figures.get("reliability")
    reliable = rel is not None and rel >= options.reliability_min
    success = v is not None and v < options.v_threshold_mm2 and reliable
    events: list[str] = ["LocSucc" if success else "NotLocSucc"]
    corr = figures.get("corruption")
    if corr is not None:
        crowded = corr > options.corruption_max and not (
            options.obstacles_need_failure and reliable
        )
        if options.crowd_near_m is not None:
            crowded = crowded and figures.get("near_share", 0.0) >= options.crowd_near_share
        events.append("Obstacles" if crowded else "NotObstacles")
    return tuple(events)


class SmartMonitors:
    """The v(s) / reliability / corruption monitor."""

    def __init__(self, options: SmartMonitorOptions, context: SetupContext) -> None:
        self.options = options
        self._context = context
        self._raycaster: Any = None

    def _expected(self, scan: LaserScan, pose: Pose2D, world_map: Any) -> FloatArray:
        if self._raycaster is None:
            from smartloc.maps.raycast import make_raycaster

            self._raycaster = make_raycaster(world_map, self.options.raycast_method)
        laser = compose(np.asarray(pose, dtype=np.float64), np.asarray(scan.laser_offset))
        out = self._raycaster.ranges(laser[None, :], scan.angles, scan.max_range)
        row: FloatArray = np.asarray(out, dtype=np.float64)[0]
        return row

    def evaluate(self, view: CycleView) -> MonitorOutput:
        """Compute the missing figures, then decide the events."""
        figures: dict[str, float] = {}
        known = view.figures
        est = view.estimate
        if "v_s_mm2" in known:
            figures["v_s_mm2"] = float(known["v_s_mm2"])
        elif est is not None and est.samples is not None and len(est.samples):
            figures["v_s_mm2"] = sample_spread_mm2(est.samples)
        if "v_s_mm2" in figures:
            figures["v_s_m2"] = figures["v_s_mm2"] / 1e6
        scan = view.frame.scan
        can_cast = scan is not None and view.world_map is not None
        for key in ("reliability", "corruption"):
            if key in known:
                figures[key] = float(known[key])
        if can_cast and scan is not None:
            if "reliability" not in figures and est is not None:
                rel, _ = beam_agreement(
                    scan.ranges,
                    self._expected(scan, est.pose, view.world_map),
                    scan.max_range,
                    self.options.tolerance,
                )
                figures["reliability"] = rel
            if "corruption" not in figures and view.predicted_pose is not None:
                _, corr = beam_agreement(
                    scan.ranges,
                    self._expected(scan, view.predicted_pose, view.world_map),
                    scan.max_range,
                    self.options.tolerance,
                    self.options.corruption_mode,
                )
                figures["corruption"] = corr
        if scan is not None and self.options.crowd_near_m is not None:
            figures["near_share"] = near_share(scan, self.options.crowd_near_m)
        return MonitorOutput(events=decide(figures, self.options), figures=figures)


def _create(options: SmartMonitorOptions, context: SetupContext) -> SmartMonitors:
    return SmartMonitors(options, context)


@hookimpl
def smartloc_monitors() -> list[MonitorSpec[Any]]:
    """The ``smart_monitors`` and ``update_timeout`` monitors."""
    return [
        MonitorSpec(
            name="smart_monitors",
            options_model=SmartMonitorOptions,
            create=_create,
            events=("LocSucc", "NotLocSucc", "Obstacles", "NotObstacles"),
            description="v(s), reliability, corruption -> LocSucc/NotLocSucc/Obstacles/...",
        ),
        update_timeout_spec(),
    ]
