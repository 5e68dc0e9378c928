"""The ``seed`` behaviour with regions of weighted parts (LEM's ``region: posterior``)."""

from __future__ import annotations

import logging

import numpy as np
import pytest
from pydantic import ValidationError

from smartloc.hookspecs import Region, SetupContext
from smartloc_behaviours import SeedBehaviour, SeedOptions
from smartloc_lem.localizer import SubdivisionPosterior
from tests.plugins.test_behaviours_seed import ACT, ROOM_A, ROOM_B, _Control

ROOM_C = np.array([[0.5, 6.0], [4.5, 6.0], [4.5, 9.0], [0.5, 9.0]])


def _posterior(*ids: str) -> SubdivisionPosterior:
    rooms = {"a": ROOM_A, "b": ROOM_B, "c": ROOM_C}
    parts = tuple(Region(i, rooms[i]) for i in ids)
    return SubdivisionPosterior(
        ids[0], rooms[ids[0]], parts=parts, part_weights=np.linspace(1.0, 0.5, len(ids))
    )


def _behaviour(**options: object) -> SeedBehaviour:
    ctx = SetupContext(rng=np.random.default_rng(0), log=logging.getLogger("test.seed"))
    return SeedBehaviour(SeedOptions(reseed_on_change=True, **options), ctx)  # type: ignore[arg-type]


def test_best_leaves_parts_reseeds_only_when_the_best_is_no_seeded_part() -> None:
    control = _Control(regions={"lem": _posterior("a", "b")})
    behaviour = _behaviour(reseed_when="best_leaves_parts")
    behaviour.apply(ACT, control)
    control.regions = {"lem": _posterior("b", "a")}  # the best moved to a seeded part
    behaviour.apply(ACT, control)
    assert control.seeded == ["a"]
    control.regions = {"lem": _posterior("c", "b")}  # a best outside the seeded parts
    behaviour.apply(ACT, control)
    assert control.seeded == ["a", "c"]
    control.regions = {"lem": _posterior("a", "c")}  # a was seeded before, but not last
    behaviour.apply(ACT, control)
    assert control.seeded == ["a", "c", "a"]
    assert [s[1] for s in behaviour.seedings] == ["a", "c", "a"]
    assert behaviour.seeded_parts == [("a", "b"), ("c", "b"), ("a", "c")]


def test_best_changes_reseeds_on_every_new_best_even_inside_the_parts() -> None:
    control = _Control(regions={"lem": _posterior("a", "b")})
    behaviour = _behaviour()
    behaviour.apply(ACT, control)
    control.regions = {"lem": _posterior("b", "a")}
    behaviour.apply(ACT, control)
    assert control.seeded == ["a", "b"]


def test_a_plain_region_is_its_own_one_part() -> None:
    control = _Control(regions={"lem": Region("a", ROOM_A)})
    behaviour = _behaviour(reseed_when="best_leaves_parts")
    behaviour.apply(ACT, control)
    behaviour.apply(ACT, control)
    control.regions = {"lem": Region("b", ROOM_B)}
    behaviour.apply(ACT, control)
    assert control.seeded == ["a", "b"]
    assert behaviour.seeded_parts == [("a",), ("b",)]


def test_reseed_when_is_checked() -> None:
    with pytest.raises(ValidationError, match="reseed_when"):
        SeedOptions(reseed_when="sometimes")  # type: ignore[arg-type]
