"""CMU Wean: robotdata1 localized globally on a 5 cm map built from the other log, robotdata2.

The map is built into a temporary folder exactly as ``smartloc map build`` builds it
(:func:`smartloc.bench.accuracy.build_wean_map`), then robotdata1 is replayed globally on it
with ``configs/replay_wean.yaml`` (:func:`smartloc.bench.accuracy.wean_bar`, no ceiling search).
About 30-60 s: one map build of 2,251 scans and one replay of 713. The last test localizes
robotdata1's first 225 scans on a same-day map of its scans 225-712, with and without the
estimate refinement by beam agreement (one map build of 488 scans, two replays of 225).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from smartloc.bench.accuracy import MODELS, SHIPPED, build_wean_map, wean_bar
from smartloc.maps.formats import load_map
from tests.conftest import REPO, shared_file


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any]]:
    """The robotdata2 map (ROS YAML + PGM in a temporary folder) and its build summary."""
    log = shared_file("laser/cmu-wean/robotdata2.log.gz")
    out = tmp_path_factory.mktemp("wean") / "robotdata2.yaml"
    return out, build_wean_map(log, out)


@pytest.fixture(scope="module")
def run(built: tuple[Path, dict[str, Any]]) -> dict[str, Any]:
    """robotdata1, global, on the built map (seed 0)."""
    return wean_bar(
        shared_file("laser/cmu-wean/robotdata1.log.gz"),
        built[0],
        MODELS[SHIPPED],
        0,
        config=REPO / "configs" / "replay_wean.yaml",
        ceiling=False,
    )


def test_the_map_holds_every_robotdata2_scan_at_5_cm(built: tuple[Path, dict[str, Any]]) -> None:
    path, summary = built
    assert summary["scans"] == 2251
    assert summary["discarded"] == 0
    grid = load_map(path)
    assert grid.resolution == pytest.approx(0.05)
    counts = grid.counts()
    assert counts["occupied"] > 5000
    assert counts["free"] > 50 * counts["occupied"]


def test_robotdata1_localizes_inside_the_free_space_of_the_robotdata2_map(
    run: dict[str, Any],
) -> None:
    assert run["converged_after_scans"] is not None
    assert run["converged_after_scans"] <= 60
    assert run["absolute_poses_outside_free_space"] == 0
    assert run["pose_source_share"]["localizer"] > 0.7


def test_most_beams_agree_where_wean_dat_reaches_no_scan(run: dict[str, Any]) -> None:
    """On wean.dat no later scan reaches 80 % (docs/benchmarks.md); here about half do.

    The floors are the measured figures (0.51 of the later scans, median 0.80 at seed 0)
    with a margin for other seeds and machines, not the bar.
    """
    assert run["reliability_at_least_80_share"] >= 0.35
    assert run["reliability_median"] >= 0.74


@pytest.mark.xfail(
    strict=True,
    reason="issue 6 Wean bar not met on the robotdata2 map: 51 % of the later scans reach 80 % "
    "(the bar asks 90 %); the reliability ceiling near the published poses reaches 80 % on "
    "65 % of the searched scans (docs/benchmarks.md#accuracy)",
)
def test_the_issue_bar(run: dict[str, Any]) -> None:
    assert run["passed"]


@pytest.fixture(scope="module")
def later_part_map(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A same-day map: robotdata1's scans 225-712 (the way back and the west end)."""
    out = tmp_path_factory.mktemp("wean_split") / "later.yaml"
    build_wean_map(shared_file("laser/cmu-wean/robotdata1.log.gz"), out, start_scan=225)
    return out


def test_the_refinement_raises_the_agreement_on_a_same_day_map(later_part_map: Path) -> None:
    """robotdata1's scans 0-224 on the map of its scans 225-712, with and without refinement.

    Measured (seeds 0-3, docs/benchmarks.md): 0.76, 0.70, 0.85, 0.85 of the later scans at
    80 % without, 0.86, 0.83, 0.92, 0.92 with the agreement refinement, the same wrong poses;
    the floors leave a margin for other machines, not the bar.
    """
    log = shared_file("laser/cmu-wean/robotdata1.log.gz")
    config = REPO / "configs" / "replay_wean.yaml"
    cases = {
        name: wean_bar(log, later_part_map, model, 0, config=config, ceiling=False, max_scans=225)
        for name, model in (("plain", MODELS[SHIPPED]), ("refined", MODELS["agreement"]))
    }
    plain, refined = cases["plain"], cases["refined"]
    assert refined["converged_after_scans"] == plain["converged_after_scans"]
    assert refined["reliability_at_least_80_share"] >= 0.8
    assert refined["reliability_at_least_80_share"] >= plain["reliability_at_least_80_share"] + 0.05
    # The monitors judge the filter's own estimate: the same belief, the same decisions.
    assert refined["filter_reliability_at_least_80_share"] == pytest.approx(
        plain["reliability_at_least_80_share"]
    )
    assert refined["absolute_poses_outside_free_space"] == 0
