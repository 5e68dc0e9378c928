"""The too-large-crowd problem is written once for a world file and a demo scenario."""

from __future__ import annotations

from smartloc.sim.world import crowd_too_large


def test_in_a_world_file() -> None:
    d = crowd_too_large(12, 8, ("events", 0, "count"))
    assert d.message == "a crowd of 12 people, but the world holds at most 8 (people.max_count)"
    assert d.hint == "gather 8 people or fewer, or raise people.max_count"
    assert d.path == ("events", 0, "count")


def test_in_a_scenario_for_a_named_world() -> None:
    d = crowd_too_large(12, 8, ("crowds", 1, "count"), "my_lab")
    assert d.message == (
        "a crowd of 12 people, but world 'my_lab' holds at most 8 (its people.max_count)"
    )
    assert d.hint == "gather 8 people or fewer, or raise people.max_count in the world"
    assert d.path == ("crowds", 1, "count")
