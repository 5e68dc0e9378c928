"""A recorded stuck run (docs/examples/update-timeout/) through the runtime, with and without
the timeout: the shipped net keeps the update skipped (P12) for good, the timeout net with the
built-in ``update_timeout`` monitor leaves P12 after ``after_s`` seconds of frame time.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import yaml
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config, open_source
from smartloc.runtime.record import CycleRecord
from tests.conftest import REPO

FOLDER = REPO / "docs" / "examples" / "update-timeout"


def _records(config: Path) -> list[CycleRecord]:
    registry = build_registry()
    loaded = load_config(config, registry)
    assert loaded.warnings == ()
    runtime = Runtime(loaded, registry)
    return list(runtime.run(open_source(loaded, runtime), keep_records=True).records)


def _updates(records: list[CycleRecord]) -> str:
    return "".join("u" if r.updated else "-" for r in records)


def test_the_shipped_net_keeps_the_update_skipped_to_the_end() -> None:
    records = _records(FOLDER / "shipped_net.robot.yaml")
    assert _updates(records) == "uuu" + "-" * 17
    assert all(r.marking.get("P12") for r in records[2:])


def test_the_timeout_net_leaves_p12_after_after_s_of_frame_time() -> None:
    records = _records(FOLDER / "with_timeout.robot.yaml")
    # cycle 2 raises Obstacles (t3 t11), cycles 3..8 are skipped; at cycle 8, 5 s after the
    # first skipped cycle (frame time 3 s), update_timeout raises UpdateTimeout: t14 t15
    assert _updates(records) == "uuu------" + "u" * 11
    raised = [r.cycle for r in records if "UpdateTimeout" in r.events]
    assert raised == [8]
    assert records[7].figures["update_skipped_s"] == 4.0
    assert records[8].figures["update_skipped_s"] == 5.0
    fired = {t for _, ts in records[8].fired for t in ts}
    assert {"t14", "t15"} <= fired
    assert all(r.marking.get("P13") and not r.marking.get("P12") for r in records[8:])
    assert all(r.figures["update_skipped_s"] == 0.0 for r in records[9:])


def test_both_configs_run_from_the_cli() -> None:
    res = CliRunner().invoke(main, ["run", str(FOLDER / "shipped_net.robot.yaml")])
    assert res.exit_code == 0, res.output
    assert "final marking: P2, P3, P6, P9, P12" in res.stdout
    res = CliRunner().invoke(main, ["run", str(FOLDER / "with_timeout.robot.yaml")])
    assert res.exit_code == 0, res.output
    assert "final marking: P2, P3, P6, P11, P13" in res.stdout
    assert '"UpdateTimeout": 1' in res.stdout


def test_the_timeout_monitor_on_the_shipped_net_is_a_warning(tmp_path: Path) -> None:
    text = (FOLDER / "with_timeout.robot.yaml").read_text(encoding="utf-8")
    edited = text.replace("net: smart_localization_timeout", "net: smart_localization").replace(
        "path: stuck.", f"path: {FOLDER.as_posix()}/stuck."
    )
    assert edited.count(FOLDER.as_posix()) == 2
    config = tmp_path / "timeout_on_shipped.robot.yaml"
    config.write_text(edited, encoding="utf-8")
    loaded = load_config(config, build_registry())
    assert loaded.warnings == (
        "monitor update_timeout: events UpdateTimeout label no transition of net"
        " smart_localization; they are recorded but change nothing",
    )


def test_the_hall_config_is_the_demo_config_with_the_timeout() -> None:
    """docs/examples/update-timeout/hall_timeout.robot.yaml (measured in docs/verification.md)
    differs from the demo's robot config only by the net, the monitor and its name."""
    demo = yaml.safe_load(
        (REPO / "smartloc" / "demo" / "exhibition_hall.robot.yaml").read_text(encoding="utf-8")
    )
    hall = yaml.safe_load((FOLDER / "hall_timeout.robot.yaml").read_text(encoding="utf-8"))
    assert hall["net"] == "smart_localization_timeout"
    assert hall["monitors"] == [
        *demo["monitors"],
        {"plugin": "update_timeout", "options": {"after_s": 10.0}},
    ]
    same = {k: v for k, v in hall.items() if k not in ("name", "description", "net", "monitors")}
    assert same == {
        k: v for k, v in demo.items() if k not in ("name", "description", "net", "monitors")
    }
    loaded = load_config(FOLDER / "hall_timeout.robot.yaml", build_registry())
    assert loaded.warnings == ()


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
