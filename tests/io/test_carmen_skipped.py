"""CARMEN reader: a file without CARMEN messages gets a short summary of what was skipped.

Found walking the replay journey: ``smartloc replay intel-910-gmapping.tum.gz`` (the TUM file
given as the log) printed one "unknown message <timestamp>" entry per line, some 20,000
characters.
"""

from __future__ import annotations

import gzip
from pathlib import Path

import pytest

from smartloc.errors import InputFileError
from smartloc.io.carmen import read_carmen
from smartloc.io.robot_log import read_log

TUM_LINES = "".join(f"{100.0 + i:.6f} {0.1 * i:.3f} 0.0 0.0 0.0 0.0 0.0 1.0\n" for i in range(500))


def _tum(tmp_path: Path) -> Path:
    path = tmp_path / "poses.tum.gz"
    with gzip.open(path, "wt", encoding="utf-8") as fh:
        fh.write("# t x y z qx qy qz qw\n" + TUM_LINES)
    return path


def test_trajectory_read_as_a_log_gives_a_short_summary_and_says_what_it_looks_like(
    tmp_path: Path,
) -> None:
    path = _tum(tmp_path)
    with pytest.raises(InputFileError) as info:
        read_log(path)
    (d,) = info.value.diagnostics
    assert d.message == (
        "no CARMEN message found (500 lines skipped: a line starting with a number, not a"
        " message type (500, first at line 2))"
    )
    assert "look like a trajectory (TUM 't x y z qx qy qz qw'), not a laser log" in d.hint
    assert len(d.format()) < 400


def test_unknown_message_types_are_summarised_three_at_most(tmp_path: Path) -> None:
    path = tmp_path / "odd.log"
    kinds = ["AAA", "BBB", "CCC", "DDD", "EEE"]
    path.write_text("".join(f"{k} 1 2 3\n" for k in kinds) + "AAA 4 5 6\n", encoding="utf-8")
    with pytest.raises(InputFileError) as info:
        read_carmen(path)
    (d,) = info.value.diagnostics
    assert d.message.startswith("no CARMEN message found (6 lines skipped: unknown message AAA")
    assert "(2, first at line 1)" in d.message and d.message.endswith("2 more reasons)")
    assert "trajectory" not in d.hint  # no line of numbers: not the TUM hint
