"""``net run --events`` with a space between two events says how to separate them.

Found walking the net-editing journey: ``--events "LocSucc NotObstacles"`` said the net has no
event 'LocSucc NotObstacles' and guessed at 'NotObstacles', 'Obstacles' or 'LocSucc'.
"""

from __future__ import annotations

from click.testing import CliRunner

from smartloc.cli import main
from tests.conftest import REPO

NET = str(REPO / "nets" / "smart_localization.yaml")


def test_space_between_events_is_a_syntax_hint() -> None:
    result = CliRunner().invoke(
        main, ["net", "run", NET, "--events", "LocSucc;LocSucc NotObstacles"]
    )
    assert result.exit_code == 2
    assert result.stderr.strip() == (
        "error: --events: cycle 2: 'LocSucc NotObstacles' is not one event name (names are"
        " single words); separate the events of a cycle with ',' and cycles with ';'"
        " (e.g. 'LocSucc,NotObstacles')"
    )


def test_spaces_around_names_are_still_fine() -> None:
    result = CliRunner().invoke(main, ["net", "run", NET, "--events", " LocSucc , NotObstacles "])
    assert result.exit_code == 0, result.output
