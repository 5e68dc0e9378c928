"""`world check` counts in words: one route, two subdivisions."""

from __future__ import annotations

from click.testing import CliRunner

from smartloc.cli import main
from tests.conftest import REPO


def test_one_route_is_not_written_as_routes() -> None:
    lab = REPO / "docs" / "examples" / "my_lab" / "lab.yaml"
    result = CliRunner().invoke(main, ["world", "check", str(lab)])
    assert result.exit_code == 0, result.output
    assert result.output.rstrip().endswith("ok (12 m × 10 m, 2 subdivisions, 1 route)")
