"""Every command that replaces earlier output takes ``--force`` (``--overwrite`` too where used).

Found walking the journeys: ``demo``, ``replay``, ``map build``, ``run`` and ``net convert``
take ``--force``, but ``sim``, ``world render/map`` and ``lem build/render`` only took
``--overwrite``; ``smartloc sim ... --force`` was "No such option".
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import click
from click.testing import CliRunner

from smartloc.cli import main


def _commands(group: click.Group, ctx: click.Context, prefix: str) -> Iterator[tuple[str, Any]]:
    for name in group.list_commands(ctx):
        command = group.get_command(ctx, name)
        if command is None:
            continue
        if isinstance(command, click.Group):
            yield from _commands(command, ctx, f"{prefix} {name}")
        else:
            yield f"{prefix} {name}", command


def test_every_overwrite_option_also_answers_to_force() -> None:
    ctx = click.Context(main)
    with_overwrite = []
    for path, command in _commands(main, ctx, "smartloc"):
        names = {opt for p in command.params for opt in getattr(p, "opts", [])}
        if "--overwrite" in names:
            with_overwrite.append(path)
            assert "--force" in names, f"{path} has --overwrite but not --force"
    assert "smartloc sim" in with_overwrite


def test_sim_runs_again_into_the_same_folder_with_force(tmp_path: Path) -> None:
    out = str(tmp_path / "run")
    args = ["sim", "corridor", "--steps", "20", "--out", out]
    runner = CliRunner()
    assert runner.invoke(main, args).exit_code == 0
    assert runner.invoke(main, args).exit_code == 2  # refused without it
    result = runner.invoke(main, [*args, "--force"])
    assert result.exit_code == 0, result.output
