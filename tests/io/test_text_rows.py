"""Number tables (TUM trajectories, relations): a row of the wrong width says what a row is.

Found walking the replay journey: ``--reference`` given a CARMEN log said "found 191 fields"
without a hint.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from smartloc.errors import InputFileError
from smartloc.io.tum import read_tum


def test_a_log_read_as_a_trajectory_says_the_line_is_not_numbers(tmp_path: Path) -> None:
    path = tmp_path / "run.log"
    path.write_text("# CARMEN\nFLASER 3 1.0 1.0 1.0 0 0 0 0 0 0 0.5 host 0.5\n", encoding="utf-8")
    with pytest.raises(InputFileError) as info:
        read_tum(path)
    (d,) = info.value.diagnostics
    assert (d.line, d.message) == (2, "expected 8 numbers 't x y z qx qy qz qw', found 14 fields")
    assert d.hint == (
        "each line holds one pose: 't x y z qx qy qz qw'; this line starts with 'FLASER', not a"
        " number"
    )


def test_a_short_row_of_numbers_has_no_not_a_number_remark(tmp_path: Path) -> None:
    path = tmp_path / "short.tum"
    path.write_text("1.0 2.0 3.0\n", encoding="utf-8")
    with pytest.raises(InputFileError) as info:
        read_tum(path)
    assert info.value.diagnostics[0].hint == "each line holds one pose: 't x y z qx qy qz qw'"
