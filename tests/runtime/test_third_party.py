"""The third-party example package registers through its entry point and runs a cycle."""

from __future__ import annotations

import shutil
import tomllib
from pathlib import Path

import pytest

from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config, open_source

EXAMPLE = Path(__file__).resolve().parents[2] / "docs" / "examples" / "smartloc-example-plugin"


def _install_entry_point(site: Path) -> None:
    """Write the dist-info an installer writes, from the example's own pyproject."""
    project = tomllib.loads((EXAMPLE / "pyproject.toml").read_text())["project"]
    dist = site / f"{project['name'].replace('-', '_')}-{project['version']}.dist-info"
    dist.mkdir(parents=True)
    (dist / "METADATA").write_text(
        f"Metadata-Version: 2.1\nName: {project['name']}\nVersion: {project['version']}\n"
    )
    lines = ["[smartloc]"] + [f"{k} = {v}" for k, v in project["entry-points"]["smartloc"].items()]
    (dist / "entry_points.txt").write_text("\n".join(lines) + "\n")


def test_example_plugin_is_found_and_runs_a_cycle(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    site = tmp_path / "site"
    _install_entry_point(site)
    monkeypatch.syspath_prepend(str(EXAMPLE / "src"))
    monkeypatch.syspath_prepend(str(site))

    registry = build_registry()
    info = {i.name: i for i in registry.plugins()}["example"]
    assert (info.distribution, info.version) == ("smartloc-example-plugin", "0.1.0")
    assert info.localizers == ("wheel_odometry",)
    assert info.monitors == ("proximity",)
    assert info.hooks == ("smartloc_localizers", "smartloc_monitors")

    work = tmp_path / "robot"
    shutil.copytree(EXAMPLE, work, ignore=shutil.ignore_patterns("src", "*.toml"))
    loaded = load_config(work / "example.robot.yaml", registry)
    runtime = Runtime(loaded, registry)
    records = runtime.run(open_source(loaded, runtime), keep_records=True).records
    assert len(records) == 6
    assert records[0].events == ("LocSucc", "NotObstacles")
    assert records[0].pose_source == "localizer"
    assert records[0].pose == pytest.approx((1.0, 2.0, 0.0))
    # Frames 3 and 4: 40 of 91 beams at 0.5 m -> the example monitor raises Obstacles.
    assert records[3].events == ("LocSucc", "Obstacles")
    assert records[3].figures["close_share"] == pytest.approx(40 / 91)
    assert "P12" in records[3].marking and records[3].said == ("Please move back.",)
    assert records[5].events == ("LocSucc", "NotObstacles")
    assert "P11" in records[5].marking
