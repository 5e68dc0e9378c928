"""The example ``update_timeout`` monitor (docs/examples/update-timeout/) with the example net.

A stuck crowd judgement (NotLocSucc + Obstacles every cycle, as after a kidnapping) keeps the
update skipped for good on the shipped net; the example net with the monitor runs it again
after ``after_s`` seconds of frame time.
"""

from __future__ import annotations

import importlib
import math
import re
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.hookspecs import CycleView
from smartloc.io.records import LaserScan
from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config, open_source
from smartloc.se2 import Pose2D
from smartloc.sources import Frame
from tests.conftest import REPO

FOLDER = REPO / "docs" / "examples" / "update-timeout"


@pytest.fixture
def plugin(monkeypatch: pytest.MonkeyPatch) -> Iterator[ModuleType]:
    monkeypatch.syspath_prepend(str(FOLDER))
    yield importlib.import_module("update_timeout_monitor")


def _view(time: float, updated: bool, scan: bool = True) -> CycleView:
    laser = LaserScan(time, np.full(3, 2.0), -math.pi / 4, math.pi / 4, 8.0) if scan else None
    return CycleView(
        cycle=int(time),
        frame=Frame(time=time, odometry=Pose2D(0.0, 0.0, 0.0), scan=laser),
        updated=updated,
        estimate=None,
        estimates={},
        figures={},
        predicted_pose=None,
        marking={},
    )


def _updates(config: Path, registry_extra: ModuleType | None = None) -> str:
    extra = [] if registry_extra is None else [("update_timeout", registry_extra)]
    registry = build_registry(extra=extra)
    loaded = load_config(config, registry)
    assert loaded.warnings == ()
    runtime = Runtime(loaded, registry)
    records = runtime.run(open_source(loaded, runtime), keep_records=True).records
    return "".join("u" if r.updated else "-" for r in records)


def test_it_counts_skipped_updates_in_frame_time(plugin: ModuleType) -> None:
    monitor = plugin.UpdateTimeoutMonitor(plugin.UpdateTimeoutOptions(after_s=2.0))
    seen = []
    for time, updated, scan in [
        (0.0, True, True),
        (1.0, False, True),  # skipped from here
        (1.5, False, False),  # no scan: neither counts nor resets
        (2.0, False, True),
        (3.0, False, True),  # 2 s skipped: raised, counting again from here
        (4.0, False, True),
        (5.0, False, True),  # 2 s more: raised again
        (5.5, True, True),  # updated: reset
        (6.0, False, True),
    ]:
        out = monitor.evaluate(_view(time, updated, scan))
        seen.append((out.events, out.figures.get("update_skipped_s")))
    assert seen == [
        ((), 0.0),
        ((), 0.0),
        ((), None),
        ((), 1.0),
        (("UpdateTimeout",), 2.0),
        ((), 1.0),
        (("UpdateTimeout",), 2.0),
        ((), 0.0),
        ((), 0.0),
    ]


def test_its_options_are_validated(plugin: ModuleType) -> None:
    with pytest.raises(ValueError, match="after_s"):
        plugin.UpdateTimeoutOptions(after_s=0)
    with pytest.raises(ValueError, match=r"Extra inputs are not permitted"):
        plugin.UpdateTimeoutOptions(after=3)


def test_the_shipped_net_keeps_the_update_skipped_and_the_example_runs_it_again(
    plugin: ModuleType,
) -> None:
    assert _updates(FOLDER / "shipped_net.robot.yaml") == "uuu" + "-" * 17
    # cycle 2 raises Obstacles, 3..8 are skipped; at cycle 8 (5 s) UpdateTimeout: t14 t15
    assert _updates(FOLDER / "with_timeout.robot.yaml", plugin) == "uuu------" + "u" * 11


def test_the_shipped_net_config_runs_from_the_cli_and_the_other_names_the_missing_plugin() -> None:
    res = CliRunner().invoke(main, ["run", str(FOLDER / "shipped_net.robot.yaml")])
    assert res.exit_code == 0, res.output
    assert "final marking: P2, P3, P6, P9, P12" in res.stdout
    res = CliRunner().invoke(main, ["run", str(FOLDER / "with_timeout.robot.yaml")])
    assert res.exit_code == 2
    assert "no plugin provides a monitor named 'update_timeout'" in res.stderr


def test_the_doc_shows_what_run_stuck_prints() -> None:
    doc = (REPO / "docs" / "verification.md").read_text(encoding="utf-8")
    (shown,) = re.findall(
        r"```console\npython docs/examples/update-timeout/run_stuck.py\n(.*?)```", doc, re.S
    )
    done = subprocess.run(
        [sys.executable, str(FOLDER / "run_stuck.py")],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout == shown
