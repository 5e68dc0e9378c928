"""``smartloc verify`` of a PNML file without properties says how to give some on the command line.

A PNML file has nowhere to put a ``properties:`` block, so "add a `properties:` block" was
advice a PNML user could not follow; a P/T net from another tool (no events) is checked on its
plain reachability graph, so the advice adds ``--graph plain``.
"""

from __future__ import annotations

import json
import shlex
from pathlib import Path

from click.testing import CliRunner
from defusedxml.ElementTree import parse as parse_xml

from smartloc.cli import main
from smartloc.net.pnml import dump_pnml
from smartloc.net.yaml_io import parse_net_yaml

PLACES = "format: 1\nplaces: [{id: A, tokens: 1}, {id: B}]\n"
WITH_EVENT = PLACES + "transitions: [{id: t, event: Go, in: [A], out: [B]}]\n"
WITHOUT_EVENTS = PLACES + "transitions: [{id: t, in: [A], out: [B]}]\n"


def _pnml(tmp_path: Path, name: str, yaml_text: str) -> Path:
    path = tmp_path / name
    path.write_text(dump_pnml(parse_net_yaml(yaml_text, "net.yaml")), encoding="utf-8")
    return path


def _advice(path: Path, plain: bool) -> str:
    command = f"smartloc verify {shlex.quote(str(path))} -p deadlock_free -p live -p reversible"
    example = (
        f"`{command} --graph plain` (the net has no events: check its plain reachability graph)"
        if plain
        else f"`{command}`"
    )
    return (
        f"a PNML file has no `properties:` block: give them with -p, e.g. {example}, or convert"
        " it to YAML (smartloc net convert) and add one; see docs/verification.md"
    )


def test_a_pnml_net_without_events_is_told_to_give_properties_on_the_plain_graph(
    tmp_path: Path,
) -> None:
    net = _pnml(tmp_path, "pt.pnml", WITHOUT_EVENTS)
    result = CliRunner().invoke(main, ["verify", str(net)])
    assert result.exit_code == 0
    assert result.stdout == (
        f"{net}: no properties, nothing was checked ({_advice(net, plain=True)}; `smartloc"
        " analyze` reports deadlocks, liveness and bounds without one)\n"
    )
    assert "add a `properties:` block" not in result.stdout


def test_a_pnml_net_with_events_gets_the_command_without_plain(tmp_path: Path) -> None:
    net = _pnml(tmp_path, "behaviour.pnml", WITH_EVENT)
    result = CliRunner().invoke(main, ["verify", str(net), "--format", "json"])
    assert result.exit_code == 0
    data = json.loads(result.stdout)
    assert data["without_properties"] == [str(net)]
    assert data["nets"][0]["hint"] == _advice(net, plain=False)


def test_the_advice_runs_and_checks_the_net(tmp_path: Path) -> None:
    net = _pnml(tmp_path, "pt.pnml", WITHOUT_EVENTS)
    args = ["verify", str(net), "-p", "deadlock_free", "-p", "live", "-p", "reversible"]
    result = CliRunner().invoke(main, [*args, "--graph", "plain"])
    # A -> B once: a deadlock after t, so t is not live and B is no home for A
    assert result.exit_code == 1
    assert "3 properties, 3 failed" in result.stdout


def test_require_properties_on_pnml_gives_the_same_advice_everywhere(tmp_path: Path) -> None:
    net = _pnml(tmp_path, "pt.pnml", WITHOUT_EVENTS)
    junit = tmp_path / "verify.xml"
    runner = CliRunner()
    text = runner.invoke(main, ["verify", str(net), "--require-properties", "--junit", str(junit)])
    assert text.exit_code == 1
    assert text.stdout == (
        f"{net}: FAILED: no properties, nothing was checked, and --require-properties asks for"
        f" at least one ({_advice(net, plain=True)})\n"
    )
    failure = parse_xml(junit).getroot().find(".//failure")
    assert failure is not None and failure.get("type") == "NoProperties"
    assert failure.text == _advice(net, plain=True)
    as_json = runner.invoke(main, ["verify", str(net), "--require-properties", "--format", "json"])
    assert as_json.exit_code == 1
    entry = json.loads(as_json.stdout)["nets"][0]
    assert entry["passed"] is False
    assert entry["failure"].endswith(f"({_advice(net, plain=True)})")


def test_a_yaml_net_keeps_the_properties_block_advice(tmp_path: Path) -> None:
    net = tmp_path / "plain.yaml"
    net.write_text(WITH_EVENT, encoding="utf-8")
    junit = tmp_path / "verify.xml"
    result = CliRunner().invoke(
        main, ["verify", str(net), "--require-properties", "--junit", str(junit)]
    )
    assert result.exit_code == 1
    assert "add a `properties:` block, see docs/verification.md, or give -p FORMULA" in (
        result.stdout
    )
    failure = parse_xml(junit).getroot().find(".//failure")
    assert failure is not None
    assert failure.text == "add a `properties:` block, see docs/verification.md, or give -p FORMULA"
