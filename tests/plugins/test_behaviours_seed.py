"""The ``seed`` behaviour: MCL's samples inside the subdivision the LEM localizer located."""

from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pytest

from smartloc.errors import PluginError
from smartloc.hookspecs import Region, RegionControl, SetupContext
from smartloc.maps.grid import OccupancyGrid
from smartloc.runtime.cycle import RuntimeControl
from smartloc.sim.geometry import point_in_polygon
from smartloc.sources import MotionCommand
from smartloc_behaviours import SeedBehaviour, SeedOptions
from smartloc_mcl import MclOptions, MonteCarloLocalizer

ROOM_B = np.array([[5.5, 0.5], [9.5, 0.5], [9.5, 5.5], [5.5, 5.5]])
ROOM_A = np.array([[0.5, 0.5], [4.5, 0.5], [4.5, 5.5], [0.5, 5.5]])


def _grid() -> OccupancyGrid:
    occ = np.zeros((120, 200), dtype=bool)
    occ[0, :] = occ[-1, :] = True
    occ[:, 0] = occ[:, -1] = True
    occ[:, 100] = True  # a wall between room A (x < 5 m) and room B
    occ[50:70, 100] = False  # its door
    return OccupancyGrid.from_masks(occ, 0.05)


def _ctx() -> SetupContext:
    return SetupContext(rng=np.random.default_rng(0), log=logging.getLogger("test.seed"))


@dataclass
class _Control:
    """A RegionControl that records what the behaviour asked for."""

    regions: dict[str, Region] = field(default_factory=dict)
    seeded: list[str] = field(default_factory=list)
    current: int = 0

    @property
    def cycle(self) -> int:
        return self.current

    def request_motion(self, command: MotionCommand) -> None:
        raise AssertionError("not used")

    def set_update(self, enabled: bool) -> None:
        raise AssertionError("not used")

    def set_pose_source(self, source: Any) -> None:
        raise AssertionError("not used")

    def set_sample_mode(self, mode: Any) -> None:
        raise AssertionError("not used")

    def say(self, text: str) -> None:
        raise AssertionError("not used")

    def located_regions(self) -> Mapping[str, Region]:
        return dict(self.regions)

    def seed_in_region(self, region: Region) -> tuple[str, ...]:
        self.seeded.append(region.id)
        return ("mcl",)


ACT = {"seed": "located_subdivision"}


def test_seeds_real_mcl_inside_the_located_subdivision_through_the_runtime_control() -> None:
    grid = _grid()
    mcl = MonteCarloLocalizer(
        MclOptions(global_samples=2000, tracking_samples=300),
        SetupContext(rng=np.random.default_rng(7), world_map=grid),
    )
    before = point_in_polygon(mcl.particles[:, :2], ROOM_B).mean()
    assert 0.2 < before < 0.7  # global: samples all over the map

    def seed(region: Region) -> tuple[str, ...]:
        mcl.seed_in_region(region)
        return ("mcl",)

    control = RuntimeControl(sample_switch=mcl.set_sample_mode, region_seed=seed)
    assert isinstance(control, RegionControl)
    control.regions = {"lem": Region("room_b", ROOM_B)}
    behaviour = SeedBehaviour(SeedOptions(), _ctx())
    behaviour.apply(ACT, control)
    assert len(mcl.particles) == 2000
    assert point_in_polygon(mcl.particles[:, :2], ROOM_B).all()
    assert behaviour.seedings == [(-1, "room_b", ("mcl",))]


def test_seeds_once_per_appearance_and_again_after_the_place_was_left() -> None:
    control = _Control(regions={"lem": Region("a", ROOM_A)})
    behaviour = SeedBehaviour(SeedOptions(), _ctx())
    behaviour.apply(ACT, control)
    control.regions = {"lem": Region("b", ROOM_B)}
    behaviour.apply(ACT, control)  # still the same marked place: no reseeding
    assert control.seeded == ["a"]
    behaviour.apply({}, control)
    behaviour.apply(ACT, control)
    assert control.seeded == ["a", "b"]


def test_waits_for_a_located_region_and_warns_once(caplog: pytest.LogCaptureFixture) -> None:
    control = _Control()
    behaviour = SeedBehaviour(SeedOptions(), _ctx())
    with caplog.at_level(logging.WARNING, logger="test.seed"):
        behaviour.apply(ACT, control)
        behaviour.apply(ACT, control)
    assert control.seeded == []
    assert len([r for r in caplog.records if "no localizer" in r.message]) == 1
    control.regions = {"lem": Region("a", ROOM_A)}
    control.current = 5
    behaviour.apply(ACT, control)
    assert control.seeded == ["a"] and behaviour.seedings == [(5, "a", ("mcl",))]


def test_a_named_localizer_is_the_only_region_source() -> None:
    control = _Control(regions={"other": Region("x", ROOM_A)})
    behaviour = SeedBehaviour(SeedOptions(localizer="lem"), _ctx())
    behaviour.apply(ACT, control)
    assert control.seeded == []
    control.regions["lem"] = Region("b", ROOM_B)
    behaviour.apply(ACT, control)
    assert control.seeded == ["b"]


def test_bad_value_and_plain_control_are_clear_errors() -> None:
    behaviour = SeedBehaviour(SeedOptions(), _ctx())
    with pytest.raises(PluginError, match="located_subdivision"):
        behaviour.apply({"seed": "everywhere"}, _Control())

    class Plain:
        cycle = 0

    with pytest.raises(PluginError, match="RegionControl"):
        behaviour.apply(ACT, Plain())  # type: ignore[arg-type]


def test_reseed_on_change_seeds_again_only_when_another_region_is_located() -> None:
    control = _Control(regions={"lem": Region("a", ROOM_A)})
    behaviour = SeedBehaviour(SeedOptions(reseed_on_change=True), _ctx())
    behaviour.apply(ACT, control)
    behaviour.apply(ACT, control)  # the same region: nothing
    control.regions = {}
    behaviour.apply(ACT, control)  # none located this cycle: the seeding stands
    assert control.seeded == ["a"]
    control.regions = {"lem": Region("b", ROOM_B)}
    behaviour.apply(ACT, control)
    behaviour.apply(ACT, control)
    assert control.seeded == ["a", "b"]
    control.regions = {"lem": Region("a", ROOM_A)}
    behaviour.apply(ACT, control)
    assert control.seeded == ["a", "b", "a"]
    assert [s[1] for s in behaviour.seedings] == ["a", "b", "a"]
