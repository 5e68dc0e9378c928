"""Each kind of smartloc YAML file is recognised, and a loader given another kind says so first.

Found walking the journeys: a net given to ``smartloc run`` (or a robot config to ``smartloc
net check``) listed seven or eight unknown and missing keys without saying that the file is
a net (a config).
"""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from smartloc.errors import ConfigError, NetFileError
from smartloc.filekinds import KINDS, kind_of, other_kind
from smartloc.net.io import load_net
from smartloc.registry import build_registry
from smartloc.runtime import load_config
from tests.conftest import REPO

FILES = {
    "behaviour net": REPO / "nets" / "smart_localization.yaml",
    "robot config": REPO / "configs" / "scripted_paper.yaml",
    "net scenario": REPO / "nets" / "scenarios" / "crowd.yaml",
    "figures file": REPO / "configs" / "paper" / "paper.figures.yaml",
    "demo scenario": REPO / "smartloc" / "demo" / "exhibition_hall.scenario.yaml",
    "world": REPO / "smartloc" / "sim" / "worlds" / "corridor.yaml",
}


def _data(path: Path) -> object:
    return yaml.safe_load(path.read_text(encoding="utf-8"))


@pytest.mark.parametrize("name", list(FILES))
def test_each_shipped_file_is_recognised_as_its_kind(name: str) -> None:
    kind = kind_of(_data(FILES[name]))
    assert kind is not None and kind.name == name
    assert other_kind(_data(FILES[name]), name, file="x.yaml") is None


def test_every_kind_has_a_shipped_example() -> None:
    assert {k.name for k in KINDS} == set(FILES)


def test_an_unrecognisable_document_is_left_to_the_loader() -> None:
    assert kind_of({"format": 1, "colour": "red"}) is None
    assert other_kind({"format": 1}, "robot config", file="x.yaml") is None
    assert other_kind(["a", "list"], "behaviour net", file="x.yaml") is None


def test_a_robot_config_read_as_a_net() -> None:
    path = FILES["robot config"]
    with pytest.raises(NetFileError) as info:
        load_net(path)
    first = info.value.diagnostics[0]
    assert (first.file, first.line, first.column) == (str(path), 1, None)
    assert first.message == (
        "this is a robot config (read by `smartloc run`, and `--config` of `smartloc demo` and"
        " `smartloc replay`), not a behaviour net"
    )
    assert first.hint == "give a behaviour net here; see docs/net-format.md"


def test_a_net_read_as_a_robot_config_keeps_the_key_problems_after_it() -> None:
    path = FILES["behaviour net"]
    with pytest.raises(ConfigError) as info:
        load_config(path, build_registry(entry_points=False))
    first, *rest = info.value.diagnostics
    assert first.line == 1 and first.message.startswith("this is a behaviour net (read by")
    assert first.hint == "give a robot config here; see docs/runtime.md, 'The robot config'"
    assert any(d.message == "required key 'localizers' is missing" for d in rest)
