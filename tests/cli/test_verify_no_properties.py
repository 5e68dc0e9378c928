"""``smartloc verify`` of a net without properties says that nothing was checked.

Found walking the CI journey: a net converted from PIPE (no ``properties:``) printed "no
graph", an empty table header and "0 properties, 0 failed".
"""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main


def test_a_net_without_properties_says_nothing_was_checked(tmp_path: Path) -> None:
    net = tmp_path / "plain.yaml"
    net.write_text(
        "format: 1\nplaces: [{id: A, tokens: 1}, {id: B}]\n"
        "transitions: [{id: t, event: Go, in: [A], out: [B]}]\n",
        encoding="utf-8",
    )
    result = CliRunner().invoke(main, ["verify", str(net)])
    assert result.exit_code == 0
    assert result.stdout == (
        f"{net}: no properties, nothing was checked (add a `properties:` block, see"
        " docs/verification.md; `smartloc analyze` reports deadlocks, liveness and bounds"
        " without one)\n"
    )
