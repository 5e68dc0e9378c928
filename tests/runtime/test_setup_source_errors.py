"""A config's input source that cannot be built keeps the located problems of the file it read.

``_build_source`` used to turn a bad world file of a ``simulator`` source into "source
'simulator' (plugin 'simulator') could not be created: ConfigError: ..." with the problems
flattened into one message (no file/line/column in ``--format json``), unlike a localizer's
bad file, whose located diagnostics are kept.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.errors import ConfigError, InputFileError
from smartloc.registry import build_registry
from smartloc.runtime import load_config, prepare_run

_BEHAVIOURS = """\
localizers:
  - plugin: dead_reckoning
monitors:
  - plugin: smart_monitors
behaviours:
  - {plugin: motion}
  - {plugin: pose_source}
  - {plugin: update_gate}
  - {plugin: speech, options: {speak: false}}
  - {plugin: samples}
"""

#: A world file with two problems: no robot block, walls not a list (line 2, column 8).
BAD_WORLD = "name: broken\nwalls: 3\n"


def _config(folder: Path, source: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    config = folder / "robot.yaml"
    config.write_text(
        f"format: 1\nnet: smart_localization\nsource: {source}\n{_BEHAVIOURS}", encoding="utf-8"
    )
    return config


def test_a_bad_world_file_keeps_its_located_problems(tmp_path: Path) -> None:
    (tmp_path / "broken.yaml").write_text(BAD_WORLD, encoding="utf-8")
    config = _config(tmp_path, "{plugin: simulator, options: {world: broken.yaml}}")
    registry = build_registry()
    with pytest.raises(ConfigError) as info:
        prepare_run(load_config(config, registry), registry)
    exc = info.value
    assert exc.summary.startswith("source 'simulator' (plugin 'simulator') could not be created:")
    assert "ConfigError" not in str(exc)
    located = {(d.file, d.line, d.column, d.dotted_path) for d in exc.diagnostics}
    world = str(tmp_path / "broken.yaml")
    assert located == {(world, 1, 1, "robot"), (world, 2, 8, "walls")}


def test_the_cli_shows_the_world_files_lines(tmp_path: Path) -> None:
    (tmp_path / "broken.yaml").write_text(BAD_WORLD, encoding="utf-8")
    config = _config(tmp_path, "{plugin: simulator, options: {world: broken.yaml}}")
    res = CliRunner().invoke(main, ["run", str(config), "--out", str(tmp_path / "run")])
    assert res.exit_code == 2
    assert f"{tmp_path / 'broken.yaml'}:2:8: walls: expected a list" in res.stderr
    assert "Traceback" not in res.output and "ConfigError" not in res.output
    res = CliRunner().invoke(
        main, ["run", str(config), "--out", str(tmp_path / "run"), "--format", "json"]
    )
    assert res.exit_code == 2
    payload = json.loads(res.stdout)
    assert payload["error"].startswith("source 'simulator' (plugin 'simulator')")
    walls = next(d for d in payload["diagnostics"] if d["path"] == "walls")
    assert (walls["line"], walls["column"]) == (2, 8)


def test_a_world_that_does_not_exist_says_so_with_the_source_named(tmp_path: Path) -> None:
    config = _config(tmp_path, "{plugin: simulator, options: {world: nowhere.yaml}}")
    registry = build_registry()
    with pytest.raises(InputFileError) as info:
        prepare_run(load_config(config, registry), registry)
    assert "source 'simulator'" in info.value.summary
    (d,) = info.value.diagnostics
    assert "no world file or bundled world called 'nowhere.yaml'" in d.message


def test_a_bad_recorded_frames_file_is_located_at_its_line(tmp_path: Path) -> None:
    """The recorded source reads its file lazily: the problem comes with the first frames."""
    frames = tmp_path / "run.frames.jsonl"
    frames.write_text('{"time": 0.0, "odometry": [0, 0, 0]}\n{"time": "x"\n', encoding="utf-8")
    config = _config(tmp_path, "{plugin: recorded, options: {path: run.frames.jsonl}}")
    res = CliRunner().invoke(
        main, ["run", str(config), "--out", str(tmp_path / "run"), "--format", "json"]
    )
    assert res.exit_code == 2, res.output
    payload = json.loads(res.stdout)
    (d,) = payload["diagnostics"]
    assert (d["file"], d["line"]) == (str(frames), 2)
    assert "not valid JSON" in d["message"]
