"""``replay`` and ``map build`` name every log format they read in their help.

Found walking the replay journey: both read ROS 1/2 bags (README: "CARMEN, CMU, ROS 1/2
bag"), but their help said "CARMEN or CMU".
"""

from __future__ import annotations

import pytest
from click.testing import CliRunner

from smartloc.cli import main


@pytest.mark.parametrize("command", [["replay"], ["map", "build"]])
def test_help_names_ros_bags(command: list[str]) -> None:
    result = CliRunner().invoke(main, [*command, "--help"], terminal_width=200)
    assert result.exit_code == 0
    first = result.output.split("\n\n")[1]
    assert "CARMEN, CMU, ROS" in first and "bag" in first
