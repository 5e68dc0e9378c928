"""A scripted run of nets/lem_then_mcl.yaml through the runtime with the real MCL.

The figures of the primary localizer are scripted (``replay_figures``: not localized for four
cycles, then localized); a small test localizer plays the LEM localizer (its region is located
from cycle 2 on) so ``lem_monitor`` raises ``SubdivisionLocated``; the real ``mcl`` localizer
runs on a two-room map and must be seeded inside the located room exactly once.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from pydantic import BaseModel, ConfigDict, Field

from smartloc.errors import PluginOutputError
from smartloc.hookspecs import Estimate, LocalizerSpec, Region, SampleMode, SetupContext, hookimpl
from smartloc.io.records import LaserScan
from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.image_map import grid_to_image, write_image
from smartloc.registry import build_registry
from smartloc.runtime import load_config, prepare_run
from smartloc.runtime.faults import check_estimate
from smartloc.se2 import Pose2D
from smartloc.sim.geometry import point_in_polygon
from smartloc.sources import Frame, write_frames_jsonl
from smartloc_mcl import MonteCarloLocalizer
from tests.runtime.conftest import BEHAVIOURS, corridor_scan

ROOM_B = [[5.5, 0.5], [9.5, 0.5], [9.5, 5.5], [5.5, 5.5]]
NOT_LOC = {"figures": {"v_s_mm2": 1e6, "reliability": 0.1, "corruption": 0.0}}
LOC = {"figures": {"v_s_mm2": 1e6, "reliability": 0.9, "corruption": 0.0}}


class ScriptedRegionOptions(BaseModel):
    """Options of the test's region localizer."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    located_from: int = Field(description="First update (0-based) that locates the region.")
    polygon: list[list[float]] = Field(description="The region's polygon, metres.")


class ScriptedRegion:
    """Plays the ``lem`` localizer: a region located from a given update on."""

    def __init__(self, options: ScriptedRegionOptions) -> None:
        self.options = options
        self.updates = 0

    def predict(self, motion: Pose2D, frame: Frame) -> None:
        del motion, frame

    def update(self, scan: LaserScan, world_map: Any) -> None:
        del scan, world_map
        self.updates += 1

    def estimate(self) -> Estimate:
        located = self.updates > self.options.located_from
        poly = np.asarray(self.options.polygon, dtype=np.float64)
        cx, cy = poly.mean(axis=0)
        return Estimate(
            pose=Pose2D(float(cx), float(cy), 0.0),
            covariance=np.diag([1.0, 1.0, 0.1]),
            figures={"lem_located": 1.0 if located else 0.0, "lem_p_best": 0.9},
            region=Region("room_b", poly) if located else None,
        )

    def set_sample_mode(self, mode: SampleMode) -> None:
        del mode

    def anchor(self, pose: Pose2D, covariance: Any) -> None:
        del pose, covariance


class _Plugin:
    @hookimpl
    def smartloc_localizers(self) -> Sequence[LocalizerSpec[Any]]:
        def create(options: ScriptedRegionOptions, context: SetupContext) -> ScriptedRegion:
            del context
            return ScriptedRegion(options)

        return [LocalizerSpec("scripted_region", ScriptedRegionOptions, create, "test")]


def _two_rooms() -> OccupancyGrid:
    occ = np.zeros((120, 200), dtype=bool)
    occ[0, :] = occ[-1, :] = True
    occ[:, 0] = occ[:, -1] = True
    occ[:, 100] = True
    occ[50:70, 100] = False  # the door
    return OccupancyGrid.from_masks(occ, 0.05)


def _config(folder: Path, rows: list[dict[str, Any]]) -> Path:
    write_image(folder / "rooms.png", grid_to_image(_two_rooms()))
    (folder / "figures.yaml").write_text(
        yaml.safe_dump({"format": 1, "cycles": rows}), encoding="utf-8"
    )
    scan = corridor_scan()
    frames = [Frame(float(i), Pose2D(2.0 + 0.05 * i, 3.0, 0.0), scan) for i in range(len(rows))]
    write_frames_jsonl(folder / "frames.jsonl", frames)
    config = {
        "format": 1,
        "net": "lem_then_mcl",
        "map": "rooms.png",
        "map_resolution": 0.05,
        "source": {"plugin": "recorded", "options": {"path": "frames.jsonl"}},
        "localizers": [
            {"plugin": "replay_figures", "options": {"path": "figures.yaml"}},
            {"plugin": "mcl", "options": {"global_samples": 600, "tracking_samples": 100}},
            {
                "plugin": "scripted_region",
                "name": "lem",
                "options": {"located_from": 2, "polygon": ROOM_B},
            },
            {"plugin": "dead_reckoning"},
        ],
        "monitors": [{"plugin": "smart_monitors"}, {"plugin": "lem_monitor"}],
        "behaviours": [*BEHAVIOURS, {"plugin": "seed"}],
    }
    path = folder / "robot.yaml"
    path.write_text(yaml.safe_dump(config, sort_keys=False), encoding="utf-8")
    return path


def test_lem_located_seeds_mcl_inside_the_room_then_locsucc_hands_over(tmp_path: Path) -> None:
    rows = [NOT_LOC] * 5 + [LOC] * 2
    registry = build_registry(extra=[("test_region", _Plugin())])
    loaded = load_config(_config(tmp_path, rows), registry)
    runtime, source = prepare_run(loaded, registry)
    runtime.start()
    mcl = next(p.obj for p in runtime.localizers if p.name == "mcl")
    seed = next(p.obj for p, _ in runtime.behaviours if p.name == "seed")
    assert isinstance(mcl, MonteCarloLocalizer)
    records = []
    after_seeding: list[tuple[bool, int]] = []
    for i, frame in enumerate(source.frames()):
        rec = runtime.step(frame)
        records.append(rec)
        if i == 2:  # the cycle SubdivisionLocated fired t14: the behaviours seeded at its end
            inside = bool(point_in_polygon(mcl.particles[:, :2], ROOM_B).all())
            after_seeding.append((inside, len(mcl.particles)))
    assert [r.faults for r in records] == [()] * len(rows)
    stage = [next(p for p in ("P13", "P14", "P15") if p in r.marking) for r in records]
    assert stage == ["P13", "P13", "P14", "P14", "P14", "P15", "P15"]
    assert ("SubdivisionLocated", ("t14",)) in records[2].fired
    assert after_seeding == [(True, 600)]  # all global samples inside the located room
    assert [(c, region) for c, region, _ in seed.seedings] == [(2, "room_b")]
    assert seed.seedings[0][2] == ("mcl",)
    # never absolute before the first LocSucc (cycle 5)
    assert [r.pose_source for r in records[:5]] == ["none"] * 5
    assert records[5].pose_source == "localizer" and "P7" in records[5].marking
    source.close()


def test_the_runtime_keeps_a_valid_region_and_refuses_a_malformed_one() -> None:
    base = {"pose": Pose2D(1.0, 2.0, 0.0), "covariance": np.eye(3)}
    est = check_estimate(Estimate(**base, region=Region("room_b", np.array(ROOM_B))), "lem")
    assert est.region is not None and est.region.id == "room_b"
    assert est.region.polygon.shape == (4, 2)
    bad = Region("room_b", np.array([[0.0, 0.0], [1.0, np.nan], [2.0, 0.0]]))
    with pytest.raises(PluginOutputError, match="region polygon"):
        check_estimate(Estimate(**base, region=bad), "lem")
    with pytest.raises(PluginOutputError, match="non-empty id"):
        check_estimate(Estimate(**base, region=Region("", np.array(ROOM_B))), "lem")
