"""``smartloc net convert``: YAML <-> PNML by suffix, dialect report, no silent overwrite."""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path

import pytest
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.net.pnml import load_pnml
from smartloc.net.yaml_io import load_net_yaml
from tests.conftest import REPO, shared_file

SHIPPED = REPO / "nets" / "smart_localization.yaml"


def _run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(main, ["net", "convert", *args])
    return result.exit_code, result.stdout, result.stderr


def test_yaml_to_pnml_and_back_gives_the_same_net(tmp_path: Path) -> None:
    pnml = tmp_path / "sl.pnml"
    code, out, _ = _run(str(SHIPPED), str(pnml))
    assert code == 0, out
    assert f"wrote {pnml}" in out
    assert load_pnml(pnml) == load_net_yaml(SHIPPED)
    back = tmp_path / "sl.yaml"
    code, out, _ = _run(str(pnml), str(back))
    assert code == 0, out
    assert "dialect pnml-ptnet" in out
    assert load_net_yaml(back) == load_net_yaml(SHIPPED)


def test_existing_output_is_not_overwritten_without_force(tmp_path: Path) -> None:
    target = tmp_path / "out.pnml"
    target.write_text("precious", encoding="utf-8")
    code, out, err = _run(str(SHIPPED), str(target))
    assert code == 2
    assert "--force" in out + err
    assert target.read_text(encoding="utf-8") == "precious"
    code, out, _ = _run(str(SHIPPED), str(target), "--force")
    assert code == 0, out
    assert load_pnml(target).name == "smart_localization"


def test_pipe_file_reports_its_dialect_in_json(tmp_path: Path) -> None:
    source = shared_file("pnml-dialects/dining_philosophers_pipe.xml")
    target = tmp_path / "philosophers.yaml"
    code, out, _ = _run(str(source), str(target), "--format", "json")
    assert code == 0, out
    summary = json.loads(out)
    assert summary["dialect"] == "pipe"
    assert summary["source_format"] == "pnml" and summary["target_format"] == "yaml"
    assert (summary["places"], summary["transitions"], summary["arcs"]) == (15, 10, 40)
    net = load_net_yaml(target)
    assert sum(p.tokens for p in net.places) == 10


def test_jarp_to_standard_pnml_text_report(tmp_path: Path) -> None:
    source = shared_file("pnml-dialects/sensing_jarp.pnml")
    target = tmp_path / "sensing.pnml"
    code, out, err = _run(str(source), str(target))
    assert code == 0, out
    assert "Jarp" in out and "dialect jarp" in out
    assert "ignored 44 toolspecific blocks of tool 'JARP'" in err
    net = load_pnml(target)
    assert net.place("p2").label == "gotopose_6_2_0.exec"


def test_bad_input_is_reported_without_traceback(tmp_path: Path) -> None:
    broken = tmp_path / "broken.pnml"
    broken.write_text(
        '<pnml><net id="n" type="P/T net"><place id="p"><initialMarking><value>two</value>'
        "</initialMarking></place></net></pnml>",
        encoding="utf-8",
    )
    target = tmp_path / "out.yaml"
    code, out, err = _run(str(broken), str(target))
    assert code == 2
    assert "Traceback" not in out + err
    assert "initialMarking of place 'p' is not a whole number: 'two'" in err
    assert not target.exists()


def test_net_id_picks_one_net_of_several(tmp_path: Path) -> None:
    source = tmp_path / "two.pnml"
    ptnet = "http://www.pnml.org/version-2009/grammar/ptnet"
    source.write_text(
        f'<pnml><net id="a" type="{ptnet}"><place id="p"/></net>'
        f'<net id="b" type="{ptnet}"><place id="q"/></net></pnml>',
        encoding="utf-8",
    )
    code, _, err = _run(str(source), str(tmp_path / "x.yaml"))
    assert code == 2 and "holds 2 nets (a, b)" in err
    code, out, _ = _run(str(source), str(tmp_path / "b.yaml"), "--net-id", "b")
    assert code == 0, out
    assert load_net_yaml(tmp_path / "b.yaml").place_ids == ("q",)
    code, _, err = _run(str(SHIPPED), str(tmp_path / "y.pnml"), "--net-id", "b")
    assert code == 2 and "--net-id applies to PNML input only" in err


def test_unknown_suffix_and_missing_file(tmp_path: Path) -> None:
    code, _, err = _run(str(SHIPPED), str(tmp_path / "out.txt"))
    assert code == 2 and "suffix '.txt'" in err
    code, _, err = _run(str(tmp_path / "missing.pnml"), str(tmp_path / "out.yaml"))
    assert code == 2 and "no such file" in err


def test_help_has_an_example() -> None:
    result = CliRunner().invoke(main, ["net", "convert", "--help"])
    assert result.exit_code == 0
    assert "smartloc net convert nets/smart_localization.yaml" in result.output


def test_pipe_export_lists_what_pipe_cannot_show(tmp_path: Path) -> None:
    target = tmp_path / "sl_pipe.xml"
    code, out, _ = _run(str(SHIPPED), str(target), "--dialect", "pipe", "--format", "json")
    assert code == 0, out
    summary = json.loads(out)
    assert summary["target_dialect"] == "pipe"
    assert any("event labels dropped" in d for d in summary["dropped"])
    text = target.read_text(encoding="utf-8")
    assert 'type="P/T net"' in text and "<text>" not in text
    code, _, err = _run(str(SHIPPED), str(tmp_path / "x.yaml"), "--dialect", "pipe")
    assert code == 2 and "--dialect pipe needs a PNML target" in err


def _doc_examples() -> list[tuple[list[str], list[str]]]:
    """``(argv, expected output lines)`` of every ``$ smartloc net convert`` in the docs."""
    text = "\n".join(
        (REPO / "docs" / page).read_text(encoding="utf-8") for page in ("pnml.md", "cli.md")
    )
    out: list[tuple[list[str], list[str]]] = []
    for block in re.findall(r"```console\n(.*?)```", text, re.S):
        for chunk in re.split(r"^\$ ", block, flags=re.M)[1:]:
            lines = chunk.strip().splitlines()
            command = lines.pop(0)
            while command.endswith("\\") and lines:  # a command continued on the next line
                command = command[:-1] + " " + lines.pop(0).strip()
            expected = lines
            argv = shlex.split(command)
            if argv[:3] == ["smartloc", "net", "convert"]:
                out.append((argv[3:], [line.strip() for line in expected]))
    return out


def test_the_documented_examples_run_as_shown(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(REPO)
    examples = _doc_examples()
    assert len(examples) >= 5
    for args, expected in examples:
        source, target, *options = args
        if source == "broken.pnml":
            (tmp_path / source).write_text(
                '<?xml version="1.0"?>\n<pnml xmlns="http://www.pnml.org/version-2009/grammar/'
                'pnml">\n  <net id="n" type="http://www.pnml.org/version-2009/grammar/ptnet">'
                '<page id="g">\n    <place id="p"><initialMarking><text>two</text>'
                '</initialMarking></place>\n    <transition id="t"/>\n'
                '    <arc id="a1" source="p" target="t"/>\n'
                '    <arc id="a2" source="p" target="tt"/>\n  </page></net>\n</pnml>\n',
                encoding="utf-8",
            )
            source_arg = str(tmp_path / source)
        else:
            if source.startswith("../shared/"):
                shared_file(source.removeprefix("../shared/data/"))
            source_arg = source
        out_path = tmp_path / Path(target).name
        result = CliRunner().invoke(main, ["net", "convert", source_arg, str(out_path), *options])
        got = [
            line.strip().replace(str(out_path), target).replace(source_arg, source)
            for line in result.output.splitlines()
        ]
        assert got == expected, f"docs example {args} now prints:\n" + "\n".join(got)
