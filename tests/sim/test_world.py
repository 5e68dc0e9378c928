from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from smartloc.errors import ConfigError
from smartloc.sim.geometry import Shapes, cast_rays
from smartloc.sim.world import bundled_worlds, load_world

MINIMAL = """\
name: box
walls:
  - {kind: polyline, closed: true, points: [[0, 0], [6, 0], [6, 4], [0, 4]]}
robot: {start: [1, 1, 0]}
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "world.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_bundled_worlds_are_listed_and_load() -> None:
    assert {"exhibition_hall", "office_floor", "corridor"} <= set(bundled_worlds())
    for name in bundled_worlds():
        world = load_world(name)
        assert world.name == name
        assert world.source == f"bundled:{name}"


def test_exhibition_hall_is_the_kist_hall() -> None:
    hall = load_world("exhibition_hall")
    xmin, ymin, xmax, ymax = hall.bounds
    assert xmax - xmin == pytest.approx(10.0, abs=0.5)
    assert ymax - ymin == pytest.approx(35.0, abs=0.5)
    assert hall.model.people.max_count >= 30
    assert any(e.kind == "crowd" for e in hall.model.events)


def test_exhibition_hall_is_mostly_non_polygonal() -> None:
    """Most laser returns from free places come from curved surfaces, not straight walls."""
    hall = load_world("exhibition_hall")
    flat = Shapes(hall.shapes.segments, np.zeros((0, 5)), np.zeros((0, 3)))
    rng = np.random.default_rng(0)
    angles = np.linspace(-math.pi, math.pi, 361)
    curved = total = 0
    while total < 40 * 361:
        x, y = rng.uniform((0.5, 0.5), (9.5, 34.5))
        if hall.clearance_at(x, y) < 0.5:
            continue
        full, _ = cast_rays((x, y), angles, hall.shapes, 81.83)
        walls, _ = cast_rays((x, y), angles, flat, 81.83)
        curved += int(np.count_nonzero(full < walls - 1e-9))
        total += angles.size
    assert curved / total > 0.5


def test_minimal_world_has_defaults(tmp_path: Path) -> None:
    world = load_world(write(tmp_path, MINIMAL))
    assert world.cells == ()
    assert world.model.people.count == 0
    assert world.clearance_at(3.0, 2.0) == pytest.approx(2.0)


def test_unknown_key_is_located_with_a_did_you_mean(tmp_path: Path) -> None:
    path = write(
        tmp_path, MINIMAL.replace("robot: {start: [1, 1, 0]}", "robot: {strat: [1, 1, 0]}")
    )
    with pytest.raises(ConfigError) as err:
        load_world(path)
    text = str(err.value)
    assert f"{path}:4:" in text
    assert "start" in text


def test_wrong_kind_is_located(tmp_path: Path) -> None:
    bad = MINIMAL.replace("kind: polyline", "kind: spline")
    with pytest.raises(ConfigError) as err:
        load_world(write(tmp_path, bad))
    assert ":3:" in str(err.value)
    assert "spline" in str(err.value)


def test_semantic_errors_name_the_key_and_the_fix(tmp_path: Path) -> None:
    bad = MINIMAL.replace("robot: {start: [1, 1, 0]}", "robot: {start: [0.1, 1, 0]}") + (
        "routes:\n"
        "  - {id: r, kind: loop, waypoints: [[1, 2], [7, 2]]}\n"
        "  - {id: r, kind: wander, region: [[1, 1], [5, 1], [5, 3], [1, 3]]}\n"
        "events:\n"
        "  - {kind: kidnap, time_s: 3, to: [6, 2, 0]}\n"
        "  - {kind: crowd, time_s: 3, duration_s: 2, count: 2, distance_m: 0.4}\n"
        "goals: [[3, 2], [0, 0]]\n"
    )
    with pytest.raises(ConfigError) as err:
        load_world(write(tmp_path, bad))
    diags = err.value.diagnostics
    paths = {d.dotted_path for d in diags}
    assert paths == {
        "routes[1].id",
        "routes[0].waypoints",
        "robot.start",
        "goals[1]",
        "events[0].to",
        "events[1].distance_m",
    }
    assert all(d.line is not None and d.hint for d in diags)


def test_non_convex_given_subdivision_is_refused(tmp_path: Path) -> None:
    bad = MINIMAL + (
        "subdivisions:\n  - {id: E1, polygon: [[0, 0], [4, 0], [4, 1], [1, 1], [1, 3], [0, 3]]}\n"
        "  - {id: E1, polygon: [[4, 0], [6, 0], [6, 4], [4, 4]]}\n"
    )
    with pytest.raises(ConfigError, match="not convex") as err:
        load_world(write(tmp_path, bad))
    assert "used twice" in str(err.value)


def test_given_subdivisions_are_kept_counter_clockwise(tmp_path: Path) -> None:
    ok = MINIMAL + "subdivisions:\n  - {id: A, polygon: [[0, 4], [6, 4], [6, 0], [0, 0]]}\n"
    (cell,) = load_world(write(tmp_path, ok)).cells
    assert cell.id == "A" and cell.area == 24.0 and cell.centroid == (3.0, 2.0)


def test_self_intersecting_free_space_is_refused(tmp_path: Path) -> None:
    bad = MINIMAL + "subdivisions:\n  free_space: [[0, 0], [6, 4], [6, 0], [0, 4]]\n"
    with pytest.raises(ConfigError, match="crosses itself"):
        load_world(write(tmp_path, bad))


def test_missing_world_names_the_bundled_ones() -> None:
    with pytest.raises(ConfigError, match="exhibition_hall"):
        load_world("no_such_world")


def test_people_count_above_capacity_is_refused(tmp_path: Path) -> None:
    bad = MINIMAL + "people: {count: 5, max_count: 2}\n"
    with pytest.raises(ConfigError, match="max_count"):
        load_world(write(tmp_path, bad))
