"""demo --help says how to run the demo in a world without a bundled demo."""

from __future__ import annotations

import re

from click.testing import CliRunner

from smartloc.cli import main
from tests.conftest import REPO


def test_the_help_points_to_a_config_and_scenario_for_another_world() -> None:
    result = CliRunner().invoke(main, ["demo", "--help"])
    assert result.exit_code == 0
    text = " ".join(result.output.split())
    assert "any other runs under the hall's, so give it its own --config and --scenario" in text
    assert "The demo in your own world" in text
    for path in re.findall(r"docs/examples/my_lab/[\w.]+", text):
        assert (REPO / path).is_file(), path
