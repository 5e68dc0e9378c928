"""``smartloc bench lem-demo``: the global run is the same config without the LEM stage, the
bar's arithmetic, and the JSON of a tiny run through the CLI."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
import yaml
from click.testing import CliRunner

from smartloc.bench.lem_demo import (
    BAR_RATIO,
    judge_pairs,
    lem_right_from,
    seeding_line,
    with_prebuilt_lemset,
    without_lem_stage,
)
from smartloc.cli import main
from smartloc.demo import bundled_config_path, prepare_demo
from smartloc.errors import ConfigError
from smartloc.registry import build_registry
from smartloc_lem.lemset import load_lemset
from tests.plugins.lem.tiny_world import TWO_CELLS


@pytest.fixture(scope="module")
def prebuilt(tmp_path_factory: pytest.TempPathFactory) -> tuple[Any, Path]:
    folder = tmp_path_factory.mktemp("lemsets")
    office = bundled_config_path("office_floor")
    return with_prebuilt_lemset(office, build_registry(), folder), folder


def test_the_lem_set_is_built_once_into_a_file(prebuilt: tuple[Any, Path]) -> None:
    loaded, folder = prebuilt
    lem = next(p for p in loaded.localizers if p.name == "lem")
    assert lem.options.world is None and lem.options.lemset is not None
    assert Path(lem.options.lemset).parent == folder.resolve()
    assert len(load_lemset(lem.options.lemset)) == 26
    office = yaml.safe_load(bundled_config_path("office_floor").read_text(encoding="utf-8"))
    own = next(p for p in office["localizers"] if p["plugin"] == "lem")["options"]
    kept = {k: v for k, v in own.items() if k != "world"}
    assert {k: getattr(lem.options, k) for k in kept} == kept
    assert loaded.base_dir == bundled_config_path("office_floor").parent


def test_the_global_run_drops_only_the_lem_stage(prebuilt: tuple[Any, Path]) -> None:
    registry = build_registry()
    office = bundled_config_path("office_floor")
    lem = prepare_demo(prebuilt[0], seed=5, registry=registry)
    glob = without_lem_stage(office, registry)
    assert glob.net.name == "smart_localization" and lem.loaded.net.name == "lem_then_mcl"
    assert [p.name for p in glob.localizers] == ["mcl", "dead_reckoning"]
    assert [p.name for p in glob.monitors] == ["smart_monitors"]
    names = [p.name for p in lem.loaded.behaviours]
    assert [p.name for p in glob.behaviours] == [n for n in names if n != "seed"]
    # MCL, its sensor model and the simulator options are the same
    assert glob.localizers[0].options == lem.loaded.localizers[0].options
    assert glob.monitors[0].options == lem.loaded.monitors[0].options
    assert glob.source.options == lem.loaded.source.options
    assert glob.base_dir == lem.loaded.base_dir
    paired = prepare_demo(glob, seed=5, sim_seed=lem.sim_seed, registry=registry)
    assert paired.start == lem.start and paired.sim_seed == lem.sim_seed


def test_a_config_without_a_lem_stage_is_refused() -> None:
    with pytest.raises(ConfigError, match="no LEM stage"):
        without_lem_stage(bundled_config_path(), build_registry())


def _pair(lem: int, glob: int, seeded: bool | None, *, censored: bool = False) -> dict[str, Any]:
    return {
        "lem": {
            "time_to_absolute": lem,
            "censored": censored,
            "wrong_absolute": 1,
            "located_right": seeded,
            "seeded_right": seeded,
            "seeded_parts": None if seeded is None else ["E1", "E2"],
            "seeded_parts_right": None if seeded is None else True,
        },
        "global": {"time_to_absolute": glob, "censored": False, "wrong_absolute": 2},
    }


def test_seeding_line_names_the_parts_only_when_some_run_seeded() -> None:
    seeded = seeding_line(judge_pairs([_pair(10, 40, True), _pair(20, 50, False)]))
    assert "a median 2.0 subdivisions, held the robot in 2" in seeded
    none = seeding_line(judge_pairs([_pair(400, 30, None, censored=True)]))
    assert "None" not in none and "seeded parts" not in none
    assert none.startswith("located right 0 of 0, seeded right 0 of 0; wrong absolute poses 1")


def test_judge_pairs_medians_ratio_and_bar() -> None:
    pairs = [_pair(10, 40, True), _pair(20, 50, False), _pair(400, 30, None, censored=True)]
    bar = judge_pairs(pairs)
    assert (bar["median_lem"], bar["median_global"]) == (20.0, 40.0)
    assert bar["ratio"] == 0.5 and bar["required_ratio"] == BAR_RATIO and bar["ok"]
    assert (bar["lem_faster"], bar["lem_slower"], bar["never_lem"]) == (2, 1, 1)
    assert (bar["seeded"], bar["seeded_right"]) == (2, 1)
    assert (bar["seeded_parts_right"], bar["median_seeded_parts"]) == (2, 2.0)
    assert (bar["wrong_absolute_lem"], bar["wrong_absolute_global"]) == (3, 6)
    slower = judge_pairs([_pair(30, 40, True)])
    assert slower["ratio"] == 0.75 and not slower["ok"]


def test_tiny_run_gives_pure_json_with_both_variants(tmp_path: Path) -> None:
    runner = CliRunner()
    args = ["bench", "lem-demo", "--seeds", "1", "--first", "2", "--duration", "2"]
    result = runner.invoke(main, [*args, "--format", "json"])
    assert result.exit_code in (0, 1), result.output
    doc = json.loads(result.stdout)
    assert doc["name"] == "lem-demo"
    (pair,) = doc["results"]["pairs"]
    assert pair["seed"] == 2 and pair["cycles"] == 20
    for variant in ("lem", "global"):
        row = pair[variant]
        assert 1 <= row["time_to_absolute"] <= 20
        assert row["censored"] == (row["first_right_absolute"] is None)
    assert "seeded_right" in pair["lem"] and "seeded_right" not in pair["global"]
    parts = pair["lem"]["seeded_parts"]
    assert (parts is None) == (pair["lem"]["seeded_at"] is None)
    if parts is not None:
        assert parts[0] == pair["lem"]["seeded_region"]
    assert set(pair["lem"]["lem_best"]) == {"first_step", "right_at_first_step", "right_from"}
    assert doc["results"]["lemset_build_seconds"] > 0
    bar = doc["results"]["bar"]
    assert bar["seeds"] == 1 and result.exit_code == (0 if bar["ok"] else 1)


def test_both_variants_run_identically_until_a_seeding(prebuilt: tuple[Any, Path]) -> None:
    """Only the seeding differs: with no seeding (seed 16: MCL's LocSucc at cycle 6 comes
    first) the two runs publish the same poses from the same truth, cycle by cycle."""
    from smartloc.demo import run_demo

    registry = build_registry()
    lem = prepare_demo(prebuilt[0], seed=16, registry=registry)
    glob = prepare_demo(
        without_lem_stage(bundled_config_path("office_floor"), registry),
        seed=16,
        sim_seed=lem.sim_seed,
        registry=registry,
    )
    lem.cycles = glob.cycles = 15
    a, b = run_demo(lem), run_demo(glob)
    assert a.story.lem is not None and a.story.lem.seeded is None
    assert a.story.start.first_locsucc == b.story.start.first_locsucc is not None
    for x, y in zip(a.records, b.records, strict=True):
        assert x["pose"] == y["pose"] and x["pose_source"] == y["pose_source"]
        assert x["inputs"]["truth"] == y["inputs"]["truth"]


SQUARE_A = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
SQUARE_B = [[1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0]]


def _record(cycle: int, x: float, best: int | None, events: tuple[str, ...] = ()) -> dict[str, Any]:
    figures = {} if best is None else {"lem_best": float(best), "lem_stable_cycles": 1.0}
    return {
        "kind": "cycle",
        "cycle": cycle,
        "inputs": {"truth": [x, 0.5, 0.0]},
        "figures": figures,
        "events": list(events),
    }


def test_lem_right_from_is_the_right_streak_that_lasts_until_the_first_locsucc() -> None:
    import numpy as np

    cells = (("A", np.array(SQUARE_A)), ("B", np.array(SQUARE_B)))
    records = [
        _record(0, 0.5, None),  # before LEM's first step: ignored
        _record(1, 0.5, 1),  # first step, wrong (robot in A, LEM says B)
        _record(2, 0.5, 0),  # right from here...
        _record(3, 1.5, 0),  # ...wrong again (robot moved into B)
        _record(4, 1.5, 1),  # right, and stays right
        _record(5, 1.5, 1),
        _record(6, 1.5, 0, ("LocSucc",)),  # the first LocSucc ends the count
        _record(7, 1.5, 0),
    ]
    got = lem_right_from(records, cells)
    assert got == {"first_step": 1, "right_at_first_step": False, "right_from": 4}
    assert lem_right_from(records[:4], cells)["right_from"] is None
    assert lem_right_from(records[:1], cells) == {
        "first_step": None,
        "right_at_first_step": None,
        "right_from": None,
    }


def test_the_prebuilt_set_is_drawn_with_the_localizers_sonar_ring(tmp_path: Path) -> None:
    (tmp_path / "room.yaml").write_text(TWO_CELLS, encoding="utf-8")
    office = yaml.safe_load(bundled_config_path("office_floor").read_text(encoding="utf-8"))
    office["source"]["options"]["world"] = "room.yaml"
    lem = next(p for p in office["localizers"] if p["plugin"] == "lem")
    ring = [
        {"x_m": 0.2, "y_m": 0.0, "theta_deg": 0.0},
        {"x_m": 0.0, "y_m": 0.15, "theta_deg": 90.0},
        {"x_m": -0.1, "y_m": 0.0, "theta_deg": 180.0},
        {"x_m": 0.0, "y_m": -0.15, "theta_deg": -90.0},
    ]
    lem["options"].update(world="room.yaml", view_mounts=ring, view_headings=2, cache=False)
    config = tmp_path / "robot.yaml"
    config.write_text(yaml.safe_dump(office), encoding="utf-8")
    loaded = with_prebuilt_lemset(config, build_registry(), tmp_path)
    options = next(p for p in loaded.localizers if p.name == "lem").options
    assert options.world is None and options.view_mounts is None
    lemset = load_lemset(options.lemset)
    assert list(lemset.ids) == ["W", "E"]
    mounts = lemset.options.view_mounts
    assert mounts is not None and [m.x_m for m in mounts] == [0.2, 0.0, -0.1, 0.0]
    assert lemset.options.view_headings == 2


def test_a_baseline_config_is_the_global_run_and_said_so(tmp_path: Path) -> None:
    office = bundled_config_path("office_floor")
    data = yaml.safe_load(office.read_text())
    mcl = next(p for p in data["localizers"] if p["plugin"] == "mcl")
    mcl["options"]["global_samples"] = 1000
    baseline = tmp_path / "mcl_1000.robot.yaml"
    baseline.write_text(yaml.safe_dump(data, sort_keys=False))
    args = ["bench", "lem-demo", "--seeds", "1", "--first", "2", "--duration", "0.5"]
    result = CliRunner().invoke(
        main, [*args, "--baseline-config", str(baseline), "--format", "json"]
    )
    assert result.exit_code in (0, 1), result.output
    doc = json.loads(result.stdout)
    assert doc["params"]["baseline_config"] == str(baseline)
    assert any("differ in more than the LEM stage" in n for n in doc["notes"])
    (pair,) = doc["results"]["pairs"]
    assert pair["cycles"] == 5
    assert doc["params"]["global_samples"] == {"lem": 8000, "global": 1000}
