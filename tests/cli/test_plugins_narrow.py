"""``smartloc plugins`` in a narrow terminal folds long names instead of cutting them.

Found walking the plugin journey: at 80 columns with the example plugin installed, the hooks
column read "smartloc_localiz…".
"""

from __future__ import annotations

import re

from click.testing import CliRunner

from smartloc import hookspecs
from smartloc.cli import main

HOOKS = {name for name in dir(hookspecs) if name.startswith("smartloc_")}


def test_hook_names_are_whole_at_60_columns() -> None:
    result = CliRunner(env={"COLUMNS": "60"}).invoke(main, ["plugins"])
    assert result.exit_code == 0, result.output
    assert "…" not in result.output
    shown = set(re.findall(r"smartloc_[a-z_]+", result.output))
    assert {"smartloc_localizers", "smartloc_monitors", "smartloc_behaviours"} <= shown
    assert shown <= HOOKS  # no hook name cut into pieces
