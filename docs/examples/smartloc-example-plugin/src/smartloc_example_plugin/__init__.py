"""An example third-party smartloc plugin: one localizer and one monitor.

Registered through ``[project.entry-points.smartloc]`` in this package's ``pyproject.toml``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from smartloc import hookimpl
from smartloc.hookspecs import (
    CycleView,
    Estimate,
    LocalizerSpec,
    MonitorOutput,
    MonitorSpec,
    SampleMode,
    SetupContext,
)
from smartloc.io.records import LaserScan
from smartloc.se2 import Pose2D, compose
from smartloc.sources import Frame

__all__ = ["ProximityMonitor", "WheelOdometry", "smartloc_localizers", "smartloc_monitors"]


class WheelOdometryOptions(BaseModel):
    """Options of ``wheel_odometry``."""

    model_config = ConfigDict(extra="forbid")

    start: tuple[float, float, float] = Field((0.0, 0.0, 0.0), description="[x m, y m, th rad]")
    drift_per_metre: float = Field(0.02, ge=0, description="Std. deviation growth, m per m.")
    v_s_mm2: float = Field(1.0e6, gt=0, description="Spread reported to the monitors, mm².")
    reliability: float = Field(0.9, ge=0, le=1, description="Reliability reported, fraction.")


class WheelOdometry:
    """Chains the odometry from a start pose; sigma grows with the distance travelled."""

    def __init__(self, options: WheelOdometryOptions) -> None:
        self.options = options
        self.pose = Pose2D(*options.start)
        self.travelled = 0.0

    def predict(self, motion: Pose2D, frame: Frame) -> None:
        self.pose = Pose2D.from_array(compose(self.pose.as_array(), motion.as_array()))
        self.travelled += math.hypot(motion.x, motion.y)

    def update(self, scan: LaserScan, world_map: Any) -> None:
        """Wheel odometry ignores the laser."""

    def estimate(self) -> Estimate:
        sigma = self.options.drift_per_metre * self.travelled
        return Estimate(
            pose=self.pose,
            covariance=np.diag([sigma**2, sigma**2, (0.5 * sigma) ** 2]),
            figures={
                "v_s_mm2": self.options.v_s_mm2,
                "reliability": self.options.reliability,
                "travelled_m": self.travelled,
            },
        )

    def set_sample_mode(self, mode: SampleMode) -> None:
        """No samples to switch."""

    def anchor(self, pose: Pose2D, covariance: Any) -> None:
        self.pose = Pose2D(*pose)
        self.travelled = 0.0


class ProximityOptions(BaseModel):
    """Options of ``proximity``."""

    model_config = ConfigDict(extra="forbid")

    distance: float = Field(0.8, gt=0, description="A beam is 'close' below this range, m.")
    share: float = Field(0.3, gt=0, le=1, description="Obstacles when more beams are close.")


class ProximityMonitor:
    """Obstacles when more than ``share`` of the valid beams are closer than ``distance``."""

    def __init__(self, options: ProximityOptions) -> None:
        self.options = options

    def evaluate(self, view: CycleView) -> MonitorOutput:
        scan = view.frame.scan
        if scan is None or not scan.valid.any():
            return MonitorOutput()
        close = float(np.mean(scan.ranges[scan.valid] < self.options.distance))
        event = "Obstacles" if close > self.options.share else "NotObstacles"
        return MonitorOutput(events=(event,), figures={"close_share": close})


@hookimpl
def smartloc_localizers() -> list[LocalizerSpec[Any]]:
    """The ``wheel_odometry`` localizer."""

    def create(options: WheelOdometryOptions, context: SetupContext) -> WheelOdometry:
        return WheelOdometry(options)

    return [LocalizerSpec("wheel_odometry", WheelOdometryOptions, create, "example localizer")]


@hookimpl
def smartloc_monitors() -> list[MonitorSpec[Any]]:
    """The ``proximity`` monitor."""

    def create(options: ProximityOptions, context: SetupContext) -> ProximityMonitor:
        return ProximityMonitor(options)

    return [
        MonitorSpec(
            "proximity",
            ProximityOptions,
            create,
            events=("Obstacles", "NotObstacles"),
            description="close beams -> Obstacles",
        )
    ]
