"""map build's text output starts with its summary (no blank line from a hidden progress bar)."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main


def _log(path: Path) -> Path:
    lines = [
        f"FLASER 4 1.0 1.1 1.2 1.3 {0.1 * i:.3f} 0 0 {0.1 * i:.3f} 0 0 {i:.3f} host {i:.3f}"
        for i in range(5)
    ]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_the_first_line_is_the_summary(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        main,
        [
            "map",
            "build",
            str(_log(tmp_path / "a.log")),
            "--no-register",
            "--out",
            str(tmp_path / "m"),
        ],
    )
    assert result.exit_code == 0, result.output
    assert result.output.splitlines()[0].startswith("5 scans: ")
