"""A crowd larger than the world's people.max_count is refused (world file or `sim --crowd`)."""

from __future__ import annotations

from click.testing import CliRunner

from smartloc.cli import main
from tests.conftest import REPO

LAB = str(REPO / "docs" / "examples" / "my_lab" / "lab.yaml")


def test_sim_crowd_of_more_people_than_the_world_holds_exits_2(tmp_path: object) -> None:
    result = CliRunner().invoke(
        main, ["sim", LAB, "--crowd", "2:3:12", "--steps", "5", "--out", f"{tmp_path}/s"]
    )
    assert result.exit_code == 2, result.output
    assert "events[0].count: a crowd of 12 people, but the world holds at most 8" in result.output


def test_a_crowd_that_fits_runs(tmp_path: object) -> None:
    result = CliRunner().invoke(
        main, ["sim", LAB, "--crowd", "0.1:1:8", "--steps", "5", "--out", f"{tmp_path}/s"]
    )
    assert result.exit_code == 0, result.output
