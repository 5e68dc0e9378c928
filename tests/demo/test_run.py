"""One closed-loop demo run (bundled config and scenario, seed 1): the story happens.

The run is the real one (simulator, MCL, monitors, net, behaviours), about 780 cycles; one
module-scoped run serves every test here.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest

from smartloc.demo import (
    DemoResult,
    bundled_scenario_path,
    load_scenario,
    prepare_demo,
    run_demo,
    tell_story,
)
from smartloc.errors import ConfigError
from smartloc.runtime import read_run


@pytest.fixture(scope="module")
def demo_run(tmp_path_factory: pytest.TempPathFactory) -> DemoResult:
    out = tmp_path_factory.mktemp("demo") / "run"
    return run_demo(prepare_demo(seed=1), out_dir=out)


def test_the_story_happens_in_order(demo_run: DemoResult) -> None:
    story = demo_run.story
    assert story.ok, [c for c in story.checks if not c.ok]
    start = story.start.first_right_absolute
    (crowd,) = story.crowds
    (kidnap,) = story.kidnaps
    assert start is not None and start < 40
    assert crowd.obstacles is not None and crowd.move_back is not None
    assert crowd.update_skipped is not None and crowd.odometry_pose is not None
    assert start < crowd.start_cycle <= crowd.obstacles  # type: ignore[operator]
    assert crowd.obstacles <= crowd.update_skipped
    assert crowd.normal_again is not None and crowd.normal_again >= crowd.end_cycle  # type: ignore[operator]
    assert kidnap.detected is not None and kidnap.recovered is not None
    assert crowd.end_cycle < kidnap.kidnap_cycle <= kidnap.detected < kidnap.recovered  # type: ignore[operator]
    assert kidnap.cycles_to_recover is not None and kidnap.cycles_to_recover <= 60


def test_no_wrong_absolute_pose_while_the_crowd_stands(demo_run: DemoResult) -> None:
    (crowd,) = demo_run.story.crowds
    assert crowd.wrong_absolute_during == 0
    (spec,) = load_scenario(bundled_scenario_path()).crowds
    t0, t1 = spec.time_s, spec.time_s + spec.duration_s
    for r in demo_run.records:
        if t0 <= r["time"] <= t1 and r["pose_source"] == "localizer":
            truth = r["inputs"]["truth"]
            assert abs(complex(r["pose"][0] - truth[0], r["pose"][1] - truth[1])) <= 0.5


def test_the_net_decides_the_crowd_actions(demo_run: DemoResult) -> None:
    """While P12 is marked the update is skipped and the robot asked people to move back."""
    records = demo_run.records
    for prev, r in itertools.pairwise(records):
        if "P12" in prev["marking"]:
            assert r["updated"] is False
        if "P12" in r["marking"] and "P12" not in prev["marking"]:
            assert r["said"] == ["Please move back."]
        if "P7" in r["marking"]:
            assert r["pose_source"] == "localizer"
            assert r["motion"]["mode"] == "planned"


def test_the_run_directory_replays_the_same_story(demo_run: DemoResult) -> None:
    out = demo_run.out_dir
    assert out is not None
    for name in ("cycles.jsonl", "estimate.tum", "truth.tum", "summary.json", "report.html"):
        assert (out / name).is_file(), name
    record = read_run(out / "cycles.jsonl")
    assert record.header is not None and record.header["seed"] == 1
    cycles = [dict(c) for c in record]
    assert len(cycles) == demo_run.story.cycles
    prepared = prepare_demo(seed=1)
    assert tell_story(cycles, prepared.scenario) == demo_run.story
    truth_lines = [ln for ln in (out / "truth.tum").read_text().splitlines() if ln[:1] != "#"]
    assert len(truth_lines) == len(cycles)


def test_the_same_seed_replays_exactly(demo_run: DemoResult) -> None:
    prepared = prepare_demo(seed=1)
    prepared.cycles = 250  # the start and the crowd's arrival are enough to compare
    again = run_demo(prepared)
    assert again.records == demo_run.records[:250]


def test_a_config_without_the_simulator_is_refused(repo_root: Path) -> None:
    with pytest.raises(ConfigError) as info:
        prepare_demo(repo_root / "configs" / "scripted_paper.yaml")
    assert "simulator" in str(info.value)
