"""The story names what the net really said in the crowd, not a fixed "Please move back.".

Found walking the net-editing journey: a copy of the shipped net with
``say: "Excuse me, please step back."`` run with ``smartloc demo --config`` reported
"'Please move back.' at 208" in its check and its table.
"""

from __future__ import annotations

from typing import Any

from rich.console import Console

from smartloc.cli.demo_cmd import _story_table
from smartloc.demo import DemoScenario, tell_story

SCENARIO = DemoScenario.model_validate(
    {"format": 1, "duration_s": 3.0, "crowds": [{"time_s": 1.0, "duration_s": 1.0, "count": 4}]}
)


def _records(said: str | None) -> list[dict[str, Any]]:
    out: list[dict[str, Any]] = []
    for cycle in range(30):
        crowded = 10 <= cycle < 20
        out.append(
            {
                "cycle": cycle,
                "time": cycle / 10,
                "events": ["NotLocSucc", "Obstacles" if crowded else "NotObstacles"],
                "pose": [2.0, 3.0, 0.0],
                "pose_source": "odometry" if crowded else "localizer",
                "said": [said] if said is not None and cycle == 10 else [],
                "updated": not (11 <= cycle < 20),
                "inputs": {"truth": [2.0, 3.0, 0.0]},
            }
        )
    return out


def test_the_crowd_chapter_keeps_the_first_message_said() -> None:
    story = tell_story(_records("Excuse me, please step back."), SCENARIO)
    (crowd,) = story.crowds
    assert (crowd.move_back, crowd.said) == (10, "Excuse me, please step back.")
    (handled,) = [c for c in story.checks if c.name == "crowd[0].handled"]
    assert handled.ok
    assert handled.detail.startswith("Obstacles at 10, 'Excuse me, please step back.' at 10,")


def test_nothing_said_keeps_the_papers_words_in_the_check() -> None:
    story = tell_story(_records(None), SCENARIO)
    (crowd,) = story.crowds
    assert (crowd.move_back, crowd.said) == (None, None)
    (handled,) = [c for c in story.checks if c.name == "crowd[0].handled"]
    assert not handled.ok
    assert "'Please move back.' at None" in handled.detail


def test_the_demo_table_row_shows_the_text_said() -> None:
    story = tell_story(_records("Excuse me, please step back."), SCENARIO)
    table = _story_table(story, tuple(_records("Excuse me, please step back.")))
    console = Console(width=120, record=True)
    console.print(table)
    assert '"Excuse me, please step back."' in console.export_text()
