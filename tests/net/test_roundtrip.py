"""YAML -> PNML -> YAML is the identity on every shipped net; the shipped PNML is up to date."""

from __future__ import annotations

from pathlib import Path

import pytest

from smartloc.net.pnml import dump_pnml, load_pnml, parse_pnml
from smartloc.net.yaml_io import dump_net_yaml, load_net_yaml, parse_net_yaml
from tests.conftest import REPO

NETS = sorted((REPO / "nets").glob("*.yaml"))


def test_the_shipped_nets_are_found() -> None:
    assert REPO / "nets" / "smart_localization.yaml" in NETS


@pytest.mark.parametrize("path", NETS, ids=lambda p: p.name)
def test_yaml_pnml_yaml_is_the_identity(path: Path) -> None:
    net = load_net_yaml(path)
    pnml = dump_pnml(net)
    from_pnml = parse_pnml(pnml.encode("utf-8"), f"{path.stem}.pnml").net
    assert from_pnml == net
    again = parse_net_yaml(dump_net_yaml(from_pnml), f"{path.stem}-again.yaml")
    assert again == net


@pytest.mark.parametrize("path", NETS, ids=lambda p: p.name)
def test_shipped_pnml_is_up_to_date(path: Path) -> None:
    pnml = path.with_suffix(".pnml")
    if not pnml.exists() and path.stem != "smart_localization":
        pytest.skip(f"nets/{path.name} ships no PNML twin")
    if not pnml.exists():
        pytest.fail(
            f"{pnml.name} is missing; generate it with"
            f" `smartloc net convert nets/{path.name} nets/{pnml.name}`"
        )
    expected = dump_pnml(load_net_yaml(path))
    assert pnml.read_text(encoding="utf-8") == expected, (
        f"nets/{pnml.name} is out of date with nets/{path.name}; regenerate it with"
        f" `smartloc net convert nets/{path.name} nets/{pnml.name} --force`"
    )
    assert load_pnml(pnml) == load_net_yaml(path)
