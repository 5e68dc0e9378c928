from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main


def test_missing_data_is_a_clear_error(tmp_path: Path) -> None:
    res = CliRunner().invoke(main, ["bench", "mapping", "--data", str(tmp_path)])
    assert res.exit_code == 2
    assert "intel-910-raw.clf.gz is missing" in res.output and "--data" in res.output
    assert "Traceback" not in res.output


def test_help_names_the_bars() -> None:
    res = CliRunner().invoke(main, ["bench", "mapping", "--help"])
    assert res.exit_code == 0
    assert "30 CPU seconds" in res.output and "Example" in res.output
