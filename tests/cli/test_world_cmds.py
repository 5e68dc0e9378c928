from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main


def test_world_list_json_names_the_bundled_worlds() -> None:
    r = CliRunner().invoke(main, ["world", "list", "--format", "json"])
    assert r.exit_code == 0, r.output
    worlds = {w["name"]: w for w in json.loads(r.output)["worlds"]}
    assert {"exhibition_hall", "office_floor", "corridor"} <= set(worlds)
    assert worlds["office_floor"]["subdivisions"] >= 17
    assert worlds["exhibition_hall"]["max_people"] >= 30


def test_world_list_text_is_a_table() -> None:
    r = CliRunner().invoke(main, ["world", "list"])
    assert r.exit_code == 0
    assert "office_floor" in r.output and "cells" in r.output


def test_world_render_writes_a_png(tmp_path: Path) -> None:
    out = tmp_path / "office.png"
    r = CliRunner().invoke(main, ["world", "render", "office_floor", "-o", str(out)])
    assert r.exit_code == 0, r.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_world_render_draws_a_trajectory(tmp_path: Path) -> None:
    tum = tmp_path / "t.tum"
    tum.write_text("0 4 7 0 0 0 0 1\n1 6 7 0 0 0 0 1\n", encoding="utf-8")
    out = tmp_path / "run.svg"
    r = CliRunner().invoke(
        main,
        ["world", "render", "office_floor", "-o", str(out), "--trajectory", str(tum),
         "--format", "json"],
    )  # fmt: skip
    assert r.exit_code == 0, r.output
    assert json.loads(r.output)["output"] == str(out)
    assert "<svg" in out.read_text(encoding="utf-8")


def test_world_check_reports_located_errors_and_exits_2(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "name: box\nwalls:\n  - {kind: circle, center: [1, 1], radius: -2}\n"
        "robot: {start: [3, 3, 0]}\n",
        encoding="utf-8",
    )
    r = CliRunner().invoke(main, ["world", "check", str(bad)])
    assert r.exit_code == 2
    assert f"{bad}:3:" in r.output
    assert "Traceback" not in r.output


def test_world_check_ok(tmp_path: Path) -> None:
    r = CliRunner().invoke(main, ["world", "check", "corridor", "--format", "json"])
    assert r.exit_code == 0
    assert json.loads(r.output)["ok"] is True


def test_world_map_writes_a_ros_map_that_reads_back(tmp_path: Path) -> None:
    from smartloc.maps.ros_map import read_ros_map
    from smartloc.sim.rasterize import rasterize_world
    from smartloc.sim.world import load_world

    out = tmp_path / "office.yaml"
    r = CliRunner().invoke(
        main, ["world", "map", "office_floor", "-o", str(out), "--format", "json"]
    )
    assert r.exit_code == 0, r.output
    grid = read_ros_map(out)
    expected = rasterize_world(load_world("office_floor"))
    assert grid.shape == expected.shape
    assert (grid.occupied == expected.occupied).all() and (grid.unknown == expected.unknown).all()
    again = CliRunner().invoke(main, ["world", "map", "office_floor", "-o", str(out)])
    assert again.exit_code == 2  # refuses to overwrite without --overwrite


def test_committed_world_schema_is_current_and_validates_the_bundled_worlds(
    repo_root: Path,
) -> None:
    import jsonschema
    import yaml

    r = CliRunner().invoke(main, ["world", "schema"])
    assert r.exit_code == 0
    committed = (repo_root / "docs" / "world.schema.json").read_text(encoding="utf-8")
    assert r.output == committed, "run: smartloc world schema -o docs/world.schema.json"
    schema = json.loads(committed)
    from smartloc.sim.world import bundled_worlds_dir

    for path in sorted(bundled_worlds_dir().glob("*.yaml")):
        jsonschema.validate(yaml.safe_load(path.read_text(encoding="utf-8")), schema)
    with __import__("pytest").raises(jsonschema.ValidationError):
        jsonschema.validate({"name": "x", "walls": [{"kind": "spline"}], "robot": {}}, schema)


def test_world_render_snapshot_at_a_time(tmp_path: Path) -> None:
    out = tmp_path / "crowd.png"
    r = CliRunner().invoke(
        main,
        ["world", "render", "corridor", "-o", str(out), "--at", "2", "--people", "3",
         "--seed", "1", "--mode", "random"],
    )  # fmt: skip
    assert r.exit_code == 0, r.output
    assert out.read_bytes()[:4] == b"\x89PNG"
