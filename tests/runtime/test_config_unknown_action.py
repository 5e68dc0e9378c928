"""An action name no installed behaviour knows is a typo in the net: located there, did-you-mean.

Found walking the net-editing journey: ``P3: {motoin: random}`` in a copied net was reported
at the config's ``behaviours`` key with "install a plugin whose behaviour handles it".
"""

from __future__ import annotations

from pathlib import Path

import pytest

from smartloc.errors import ConfigError
from smartloc.registry import build_registry
from smartloc.runtime import load_config
from tests.conftest import REPO

CONFIG = (REPO / "configs" / "scripted_paper.yaml").read_text(encoding="utf-8")
NET = (REPO / "nets" / "smart_localization.yaml").read_text(encoding="utf-8")


def _setup(tmp_path: Path, net_text: str, config_text: str = CONFIG) -> Path:
    (tmp_path / "my.yaml").write_text(net_text, encoding="utf-8")
    config = tmp_path / "robot.yaml"
    config.write_text(
        config_text.replace("net: smart_localization", "net: my.yaml").replace(
            "path: paper/", f"path: {REPO / 'configs' / 'paper'}/"
        ),
        encoding="utf-8",
    )
    return config


def _line_of(text: str, needle: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if needle in line)


def test_a_misspelt_action_is_located_in_the_net_with_a_did_you_mean(tmp_path: Path) -> None:
    net = NET.replace("  P3: {motion: random}", "  P3: {motoin: random}")
    config = _setup(tmp_path, net)
    with pytest.raises(ConfigError) as info:
        load_config(config, build_registry())
    (d,) = info.value.diagnostics
    assert (d.file, d.line, d.column) == (str(tmp_path / "my.yaml"), _line_of(net, "motoin"), 8)
    assert d.path == ("actions", "P3", "motoin") and d.element == "P3"
    assert d.message == "action 'motoin' is not carried out by any installed behaviour"
    assert d.hint.startswith("did you mean 'motion'? known actions: motion, pose_source,")


def test_an_action_whose_behaviour_is_not_configured_is_still_a_config_problem(
    tmp_path: Path,
) -> None:
    config_text = CONFIG.replace("  - plugin: speech\n    options: {speak: false}\n", "")
    config = _setup(tmp_path, NET, config_text)
    with pytest.raises(ConfigError) as info:
        load_config(config, build_registry())
    (d,) = info.value.diagnostics
    assert d.file == str(config) and d.path == ("behaviours",)
    assert d.hint == "add `- plugin: speech`"
