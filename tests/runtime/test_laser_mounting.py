"""The config's sensors.laser.offset reaches every part when the scans carry no mounting."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from smartloc import hookimpl
from smartloc.hookspecs import CycleView, MonitorOutput, MonitorSpec, NoOptions
from smartloc.io.records import LaserScan
from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config, open_source
from smartloc.se2 import Pose2D
from smartloc.sources import Frame
from tests.runtime.conftest import write_config

GOOD = {"figures": {"v_s_mm2": 1e6, "reliability": 0.9, "corruption": 0.0}}


class Spy:
    def __init__(self) -> None:
        self.seen: list[Pose2D] = []

    def evaluate(self, view: CycleView) -> MonitorOutput:
        assert view.frame.scan is not None
        self.seen.append(view.frame.scan.laser_offset)
        return MonitorOutput()


class SpyPlugin:
    def __init__(self) -> None:
        self.spy = Spy()

    @hookimpl
    def smartloc_monitors(self) -> list[MonitorSpec[Any]]:
        return [MonitorSpec("spy", NoOptions, lambda o, c: self.spy)]


def _scan(offset: Pose2D) -> LaserScan:
    return LaserScan(0.0, np.full(5, 2.0), -math.pi / 4, math.pi / 8, 8.0, laser_offset=offset)


def _run(tmp_path: Path, offsets: list[Pose2D], config_offset: list[float]) -> list[Pose2D]:
    frames = [Frame(float(i), Pose2D(0.1 * i, 0.0, 0.0), _scan(o)) for i, o in enumerate(offsets)]
    path = write_config(
        tmp_path,
        [GOOD] * len(frames),
        frames=frames,
        monitors=[{"plugin": "smart_monitors"}, {"plugin": "spy"}],
        extra={"sensors": {"laser": {"offset": config_offset}}},
    )
    plugin = SpyPlugin()
    registry = build_registry(extra=[("spy_plugin", plugin)])
    loaded = load_config(path, registry)
    runtime = Runtime(loaded, registry)
    runtime.run(open_source(loaded, runtime))
    return plugin.spy.seen


def test_a_scan_without_mounting_gets_the_configs(tmp_path: Path) -> None:
    zero, own = Pose2D(0.0, 0.0, 0.0), Pose2D(0.25, 0.0, 0.0)
    seen = _run(tmp_path, [zero, own], [0.2, 0.05, 0.1])
    assert seen[0] == Pose2D(0.2, 0.05, 0.1)  # the config's
    assert seen[1] == own  # a scan's own mounting wins


def test_without_a_config_offset_scans_are_left_alone(tmp_path: Path) -> None:
    zero = Pose2D(0.0, 0.0, 0.0)
    assert _run(tmp_path, [zero], [0.0, 0.0, 0.0]) == [zero]
