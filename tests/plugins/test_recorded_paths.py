"""The ``recorded`` source: a file that is not there says where relative paths are read from.

A config's ``source: {plugin: recorded, options: {path: ...}}`` is read from the config file's
folder; the message used to say only "check the path in the config's source block" (JSON
lines) or "relative to where you run" (CARMEN), which sent people to the wrong folder.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.errors import Diagnostic, InputFileError
from smartloc.registry import build_registry
from smartloc.runtime import load_config, prepare_run
from smartloc.se2 import Pose2D
from smartloc.sources import Frame, RecordedSource, frame_to_json

_CONFIG = """\
format: 1
net: smart_localization
source: {{plugin: recorded, options: {{path: {path}}}}}
localizers:
  - plugin: dead_reckoning
monitors:
  - plugin: smart_monitors
behaviours:
  - {{plugin: motion}}
  - {{plugin: pose_source}}
  - {{plugin: update_gate}}
  - {{plugin: speech}}
  - {{plugin: samples}}
"""


def _config(folder: Path, path: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    config = folder / "robot.yaml"
    config.write_text(_CONFIG.format(path=path), encoding="utf-8")
    return config


def _first_problem(config: Path) -> Diagnostic:
    registry = build_registry()
    _, source = prepare_run(load_config(config, registry), registry)
    with pytest.raises(InputFileError) as info:
        next(iter(source.frames()))
    (d,) = info.value.diagnostics
    return d


@pytest.mark.parametrize("name", ["logs/run.jsonl", "logs/run.clf.gz", "logs/run.bag"])
def test_missing_relative_file_names_the_option_and_the_config_folder(
    tmp_path: Path, name: str
) -> None:
    config = _config(tmp_path / "robot", name)
    d = _first_problem(config)
    assert Path(d.file or "") == config.parent / name
    assert d.message == f"recorded file not found (source options.path {name!r})"
    assert d.hint == (
        f"a relative path is read from the robot config's folder, {config.parent},"
        " not from where you run"
    )


def test_missing_absolute_file_does_not_talk_about_relative_paths(tmp_path: Path) -> None:
    missing = tmp_path / "nowhere" / "run.jsonl"
    d = _first_problem(_config(tmp_path / "robot", str(missing)))
    assert d.file == str(missing)
    assert d.hint == "check the path in the config's source block"


def test_the_cli_shows_the_folder_without_traceback_and_exits_2(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    config = _config(tmp_path / "robot", "frames.jsonl")
    # run from another folder: the file next to where we run must not be what is looked for
    here = tmp_path / "elsewhere"
    here.mkdir()
    (here / "frames.jsonl").write_text("", encoding="utf-8")
    monkeypatch.chdir(here)
    result = CliRunner().invoke(main, ["run", str(config)])
    assert result.exit_code == 2, result.output
    assert f"read from the robot config's folder, {config.parent}" in result.stderr
    assert "Traceback" not in result.stderr and "ConfigError" not in result.stderr


def test_a_relative_file_next_to_the_config_is_found(tmp_path: Path) -> None:
    folder = tmp_path / "robot"
    config = _config(folder, "frames.jsonl")
    frame = Frame(time=0.0, odometry=Pose2D(0.0, 0.0, 0.0))
    (folder / "frames.jsonl").write_text(json.dumps(frame_to_json(frame)) + "\n", encoding="utf-8")
    registry = build_registry()
    _, source = prepare_run(load_config(config, registry), registry)
    assert isinstance(source, RecordedSource)
    assert [f.time for f in source.frames()] == [0.0]


def test_reading_a_missing_frames_file_directly_says_how_config_paths_resolve(
    tmp_path: Path,
) -> None:
    with pytest.raises(InputFileError) as info:
        list(RecordedSource(tmp_path / "gone.jsonl").frames())
    (d,) = info.value.diagnostics
    assert d.hint is not None and "config file's folder" in d.hint
