"""Helpers for runtime tests: robot configs written into tmp_path."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from smartloc.io.records import LaserScan
from smartloc.se2 import Pose2D
from smartloc.sources import Frame, write_frames_jsonl

BEHAVIOURS = [{"plugin": p} for p in ("motion", "pose_source", "update_gate", "speech", "samples")]


def corridor_scan(n: int = 181) -> LaserScan:
    ang = np.linspace(-math.pi / 2, math.pi / 2, n)
    s = np.sin(ang)
    with np.errstate(divide="ignore"):
        r = np.where(np.abs(s) > 1e-6, 1.5 / np.abs(np.where(np.abs(s) > 1e-6, s, 1.0)), 8.0)
    return LaserScan(0.0, np.minimum(r, 8.0), -math.pi / 2, math.pi / (n - 1), 8.0)


def write_config(
    folder: Path,
    rows: Sequence[dict[str, Any]],
    *,
    frames: Sequence[Frame] | None = None,
    localizers: list[dict[str, Any]] | None = None,
    monitors: list[dict[str, Any]] | None = None,
    extra: dict[str, Any] | None = None,
    with_scans: bool = False,
) -> Path:
    """A config replaying ``rows`` of figures over frames moving 0.1 m per cycle."""
    (folder / "figures.yaml").write_text(
        yaml.safe_dump({"format": 1, "cycles": list(rows)}), encoding="utf-8"
    )
    if frames is None:
        scan = corridor_scan() if with_scans else None
        frames = [Frame(float(i), Pose2D(0.1 * i, 0.0, 0.0), scan) for i in range(len(rows))]
    write_frames_jsonl(folder / "frames.jsonl", frames)
    config: dict[str, Any] = {
        "format": 1,
        "net": "smart_localization",
        "source": {"plugin": "recorded", "options": {"path": "frames.jsonl"}},
        "localizers": localizers
        if localizers is not None
        else [
            {"plugin": "replay_figures", "options": {"path": "figures.yaml"}},
            {"plugin": "dead_reckoning"},
        ],
        "monitors": monitors if monitors is not None else [{"plugin": "smart_monitors"}],
        "behaviours": BEHAVIOURS,
    }
    config.update(extra or {})
    path = folder / "robot.yaml"
    path.write_text(yaml.safe_dump(config, sort_keys=False), encoding="utf-8")
    return path


@pytest.fixture
def config_factory(tmp_path: Path) -> Any:
    def make(rows: Sequence[dict[str, Any]], **kwargs: Any) -> Path:
        return write_config(tmp_path, rows, **kwargs)

    return make


REPO = Path(__file__).resolve().parents[2]


def shipped_net_path() -> Path:
    """The shipped smart-localization net file."""
    from smartloc.resources import find_bundled_net

    path = find_bundled_net("smart_localization")
    assert path is not None
    return path


@pytest.fixture
def paper_run(tmp_path: Path) -> Path:
    """The run record of configs/scripted_paper.yaml, written into tmp_path."""
    from smartloc.registry import build_registry
    from smartloc.runtime import Runtime, RunWriter, load_config, open_source

    registry = build_registry()
    loaded = load_config(REPO / "configs" / "scripted_paper.yaml", registry)
    runtime = Runtime(loaded, registry)
    out = tmp_path / "run.jsonl"
    with RunWriter(out) as writer:
        runtime.run(open_source(loaded, runtime), writer=writer)
    return out
