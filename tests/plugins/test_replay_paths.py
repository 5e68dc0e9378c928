"""``replay_figures``: a figures file that is not there says where relative paths are read from.

Found walking the net-editing journey: a copy of ``configs/scripted_paper.yaml`` in another
folder said "paper/paper.figures.yaml: file not found (hint: check the path and the current
folder)", behind "could not be created: ConfigError:", while its path is read from the
config's folder, not the current one.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.errors import ConfigError
from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config
from tests.conftest import REPO

CONFIG = REPO / "configs" / "scripted_paper.yaml"


def test_missing_figures_file_names_the_option_and_the_config_folder(tmp_path: Path) -> None:
    config = tmp_path / "robot" / "cfg.yaml"
    config.parent.mkdir()
    shutil.copy(CONFIG, config)
    registry = build_registry()
    loaded = load_config(config, registry)
    with pytest.raises(ConfigError) as info:
        Runtime(loaded, registry)
    (d,) = info.value.diagnostics
    assert info.value.summary == (
        "localizer 'replay_figures' (plugin 'replay') could not be created:"
        f" {d.file}: 1 problem found"
    )
    assert Path(d.file) == config.parent / "paper" / "paper.figures.yaml"
    assert d.message == "figures file not found (options.path 'paper/paper.figures.yaml')"
    assert d.hint == f"a relative path is read from the robot config's folder, {config.parent}"


def test_a_broken_figures_file_keeps_its_located_problems_in_the_cli(tmp_path: Path) -> None:
    shutil.copy(CONFIG, tmp_path / "cfg.yaml")
    (tmp_path / "paper").mkdir()
    figures = tmp_path / "paper" / "paper.figures.yaml"
    figures.write_text("format: 1\ncycles:\n  - figures: {v_s_mm2: 1.0, reliability: high}\n")
    result = CliRunner().invoke(main, ["run", str(tmp_path / "cfg.yaml")])
    assert result.exit_code == 2
    lines = result.stderr.splitlines()
    assert lines[0] == (
        "error: localizer 'replay_figures' (plugin 'replay') could not be created:"
        f" {figures}: 1 problem found"
    )
    assert lines[1].startswith(f"  {figures}:3:")
    assert "cycles[0].figures.reliability" in lines[1]
    assert "ConfigError" not in result.stderr and "Traceback" not in result.stderr


def test_a_net_given_as_the_figures_file_says_so_first(tmp_path: Path) -> None:
    from smartloc_replay import load_figures

    net = REPO / "nets" / "smart_localization.yaml"
    with pytest.raises(ConfigError) as info:
        load_figures(net)
    first = info.value.diagnostics[0]
    assert first.line == 1 and first.message.startswith("this is a behaviour net (read by")
    assert first.hint == "give a figures file here; see docs/plugins.md, 'replay'"
