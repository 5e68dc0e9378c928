from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from smartloc.errors import NetFileError, OutputFileError
from smartloc.net.io import load_net, save_net
from smartloc.net.model import Net
from smartloc.net.validate import check_net
from smartloc.net.yaml_io import SCHEMA_URL, dump_net_yaml, load_net_yaml, parse_net_yaml
from smartloc.yamlfile import load_yaml
from tests.net.golden.update import GOLDEN, broken_cases, render

REPO = Path(__file__).resolve().parents[2]


# --------------------------------------------------------------------------- golden files


def test_enough_golden_cases() -> None:
    assert len(broken_cases()) >= 24


@pytest.mark.parametrize("path", broken_cases(), ids=lambda p: p.stem)
def test_golden(path: Path) -> None:
    expected_file = path.with_suffix(".expected")
    assert expected_file.is_file(), (
        f"{expected_file.name} is missing; run `.venv/bin/python -m tests.net.golden.update"
        f" {path.stem}` and review it"
    )
    got = render(path)
    assert got != "valid\n", f"{path.name} is meant to be broken"
    assert got == expected_file.read_text(encoding="utf-8")


@pytest.mark.parametrize("path", sorted(GOLDEN.glob("valid_*.yaml")), ids=lambda p: p.stem)
def test_golden_valid(path: Path) -> None:
    net = load_net_yaml(path)
    assert net.name in (path.stem, "every_feature")
    assert parse_net_yaml(dump_net_yaml(net)) == net


def test_every_problem_of_a_file_is_reported() -> None:
    with pytest.raises(NetFileError) as info:
        parse_net_yaml((GOLDEN / "several_errors.yaml").read_text(), "several_errors.yaml")
    assert len(info.value.diagnostics) == 8
    lines = [d.line for d in info.value.diagnostics]
    assert lines == sorted(lines)
    assert info.value.summary == "several_errors.yaml: 8 problems found"


# --------------------------------------------------------------------------- reading


def test_list_and_mapping_arcs_are_the_same() -> None:
    a = parse_net_yaml(
        "format: 1\nplaces: [{id: P1, tokens: 1}, {id: P2}]\n"
        "transitions: [{id: t, event: E, in: [P1], out: [P2]}]\n"
    )
    b = parse_net_yaml(
        "format: 1\nplaces: [{id: P1, tokens: 1}, {id: P2}]\n"
        "transitions: [{id: t, event: E, in: {P1: 1}, out: {P2: 1}}]\n"
    )
    assert a == b
    assert a.transitions[0].inputs == {"P1": 1}


def test_name_defaults_to_stem(tmp_path: Path) -> None:
    path = tmp_path / "my_net.yaml"
    path.write_text((GOLDEN / "valid_minimal.yaml").read_text())
    assert load_net_yaml(path).name == "my_net"
    assert parse_net_yaml(path.read_text(), "my_net.yaml").name == ""


def test_shipped_nets_are_valid() -> None:
    nets = sorted((REPO / "nets").glob("*.yaml"))
    if not nets:
        pytest.skip("no shipped nets yet")
    for path in nets:
        net = load_net(path)
        assert parse_net_yaml(dump_net_yaml(net)) == net.model_copy(update={"name": net.name})


# --------------------------------------------------------------------------- load_net / save_net


def test_load_net_errors(tmp_path: Path) -> None:
    with pytest.raises(NetFileError, match=r"unknown net file type '\.txt'"):
        load_net(tmp_path / "x.txt")
    with pytest.raises(NetFileError, match="file not found"):
        load_net(tmp_path / "absent.yaml")
    with pytest.raises(NetFileError, match="is not a file"):
        (tmp_path / "dir.yaml").mkdir()
        load_net(tmp_path / "dir.yaml")


def test_save_and_load_yaml(tmp_path: Path) -> None:
    net = load_net_yaml(GOLDEN / "valid_full.yaml")
    out = save_net(net, tmp_path / "copy.yml")
    assert out.read_text().startswith(f"# yaml-language-server: $schema={SCHEMA_URL}\n")
    assert load_net(out) == net


def test_save_and_load_pnml(tmp_path: Path) -> None:
    pytest.importorskip("smartloc.net.pnml.writer")
    net = load_net_yaml(GOLDEN / "valid_full.yaml")
    back = load_net(save_net(net, tmp_path / "copy.pnml"))
    assert back.place_ids == net.place_ids
    assert back.transitions == net.transitions


def test_pnml_gets_the_semantic_checks(tmp_path: Path) -> None:
    pytest.importorskip("smartloc.net.pnml.writer")
    broken = Net.model_validate(
        {
            "format": 1,
            "name": "broken",
            "places": [{"id": "P1", "tokens": 1}],
            "transitions": [{"id": "t1", "out": ["P1"]}],
        }
    )
    path = save_net(broken, tmp_path / "broken.pnml")
    with pytest.raises(NetFileError) as info:
        load_net(path)
    assert "always enabled" in info.value.diagnostics[0].message
    assert info.value.diagnostics[0].file == str(path)
    assert load_net(path, closure_checks=False).transition_ids == ("t1",)


def test_save_into_missing_folder(tmp_path: Path) -> None:
    net = load_net_yaml(GOLDEN / "valid_minimal.yaml")
    with pytest.raises(OutputFileError, match="cannot write the file"):
        save_net(net, tmp_path / "no" / "such.yaml")


# --------------------------------------------------------------------------- dump readability


def test_dump_is_readable() -> None:
    net = parse_net_yaml(
        "format: 1\nname: demo\nplaces:\n  - {id: P1, label: 'Start: here', tokens: 2}\n"
        "  - {id: P2}\ntransitions:\n  - {id: t, event: E, in: {P1: 2}, out: [P2]}\n"
        "actions:\n  P2: {motion: random, say: 'Please move back.'}\n"
    )
    assert dump_net_yaml(net, schema=None) == (
        "format: 1\n"
        "name: demo\n"
        "places:\n"
        "  - id: P1\n"
        "    label: 'Start: here'\n"
        "    tokens: 2\n"
        "  - id: P2\n"
        "transitions:\n"
        "  - id: t\n"
        "    event: E\n"
        "    in: {P1: 2}\n"
        "    out: [P2]\n"
        "actions:\n"
        "  P2: {motion: random, say: Please move back.}\n"
    )


# --------------------------------------------------------------------------- round trip

ids = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,4}", fullmatch=True)
text = st.text(st.characters(exclude_categories=("Cs",)), max_size=12)
scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=False, width=64),
    text,
)
action_values = st.one_of(scalars, st.dictionaries(ids, scalars, max_size=3))


@st.composite
def valid_nets(draw: st.DrawFn) -> Net:
    names = draw(st.lists(ids, min_size=1, max_size=12, unique=True))
    n_places = draw(st.integers(1, len(names)))
    place_ids, transition_ids = names[:n_places], names[n_places:]
    places = []
    for pid in place_ids:
        tokens = draw(st.integers(0, 4))
        place: dict[str, Any] = {"id": pid, "tokens": tokens, "label": draw(text)}
        if draw(st.booleans()):
            place["capacity"] = draw(st.integers(max(tokens, 1), 8))
        places.append(place)
    transitions = []
    for tid in transition_ids:
        arcs = {
            key: draw(st.dictionaries(st.sampled_from(place_ids), st.integers(1, 3), max_size=3))
            for key in ("in", "out", "read", "inhibit")
        }
        event = draw(st.one_of(st.none(), st.sampled_from(["LocSucc", "NotLocSucc", "Go"])))
        transitions.append(
            {
                "id": tid,
                "event": event,
                "priority": draw(st.integers(-3, 3)),
                "label": draw(text),
                **arcs,
            }
        )
    actions = draw(
        st.dictionaries(
            st.sampled_from(place_ids),
            st.dictionaries(ids, action_values, max_size=3),
            max_size=3,
        )
    )
    prop_names = draw(st.lists(ids, max_size=3, unique=True))
    properties = [
        {
            "name": n,
            "formula": draw(text.filter(bool)),
            "graph": draw(st.sampled_from(["plain", "behaviour"])),
            "expected": draw(st.booleans()),
            "description": draw(text),
        }
        for n in prop_names
    ]
    net = Net.model_validate(
        {
            "format": 1,
            "name": draw(st.one_of(st.just(""), text)),
            "description": draw(text),
            "places": places,
            "transitions": transitions,
            "actions": actions,
            "properties": properties,
        }
    )
    # keep only what check_net accepts: drop the transitions it refuses
    bad = {d.element for d in check_net(net) if d.path and d.path[0] == "transitions"}
    return net.model_copy(
        update={"transitions": tuple(t for t in net.transitions if t.id not in bad)}
    )


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(valid_nets())
def test_round_trip(net: Net) -> None:
    assert check_net(net) == []
    text_out = dump_net_yaml(net)
    assert parse_net_yaml(text_out, "roundtrip.yaml") == net


# --------------------------------------------------------------------------- docs examples

DOC = REPO / "docs" / "net-format.md"


def _blocks(lang: str) -> list[str]:
    parts = DOC.read_text(encoding="utf-8").split("```")
    return [p.split("\n", 1)[1] for p in parts[1::2] if p.split("\n", 1)[0].strip() == lang]


def test_docs_yaml_examples_parse() -> None:
    full = [b for b in _blocks("yaml") if "format: 1" in b]
    assert full, "docs/net-format.md should hold a complete example net"
    for block in full:
        assert check_net(parse_net_yaml(block, "docs-example.yaml")) == []

    def has_data(block: str) -> bool:
        return any(line.strip() and not line.lstrip().startswith("#") for line in block.split("\n"))

    fragments = [b for b in _blocks("yaml") if "format: 1" not in b and has_data(b)]
    assert len(fragments) >= 3
    for block in fragments:  # fragments are valid YAML with no duplicate keys
        assert load_yaml(block, filename="fragment.yaml").data


def test_docs_python_example_runs() -> None:
    (code,) = _blocks("python")
    result = subprocess.run(
        [sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, timeout=60
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("smart_localization 12 ")


# --------------------------------------------------------------------------- fuzz: never a crash

SEED_TEXT = (GOLDEN / "valid_full.yaml").read_text(encoding="utf-8")
junk = st.sampled_from(
    [
        ":",
        "- ",
        "  ",
        "\t",
        "{",
        "}",
        "[",
        "]",
        ",",
        "#",
        "&a ",
        "*a",
        "!!str ",
        "'",
        '"',
        "\n",
        "?",
        "|",
        ">",
        "---\n",
        "0",
        "-1",
        "null",
        "P9",
        "in",
        "out:",
        "tokens: x",
        "\x85",
        "é",
    ]
)


@st.composite
def mutated_texts(draw: st.DrawFn) -> str:
    text = SEED_TEXT
    for _ in range(draw(st.integers(1, 6))):
        pos = draw(st.integers(0, len(text)))
        op = draw(st.sampled_from(["insert", "delete", "dup_line", "drop_line"]))
        if op == "insert":
            text = text[:pos] + draw(junk) + text[pos:]
        elif op == "delete":
            text = text[:pos] + text[pos + draw(st.integers(1, 8)) :]
        else:
            lines = text.split("\n")
            i = draw(st.integers(0, len(lines) - 1))
            lines[i : i + 1] = [lines[i], lines[i]] if op == "dup_line" else []
            text = "\n".join(lines)
    return text


@settings(max_examples=200, deadline=None)
@given(mutated_texts())
def test_mutated_files_give_net_or_located_errors(text: str) -> None:
    try:
        net = parse_net_yaml(text, "fuzz.yaml")
    except NetFileError as exc:
        assert exc.diagnostics
        n_lines = text.count("\n") + 2
        for d in exc.diagnostics:
            assert d.file == "fuzz.yaml"
            assert d.line is not None and 1 <= d.line <= n_lines, d.format()
            assert d.message
        return
    assert check_net(net) == []


@pytest.mark.parametrize(
    "word", ["yes", "No", "null", "True", "on", "OFF", "a b", "x-1", "P(1)", "1", "-", "a:b", "_"]
)
def test_dump_quotes_what_yaml_would_misread(word: str) -> None:
    net = Net.model_validate(
        {
            "format": 1,
            "name": word,
            "places": [{"id": word.replace(" ", "_"), "label": word}, {"id": "Q", "label": word}],
            "transitions": [{"id": "t", "event": "E", "in": [word.replace(" ", "_")]}],
            "actions": {"Q": {"say": word, "samples": {word: word}}},
        }
    )
    assert parse_net_yaml(dump_net_yaml(net)) == net


def test_diagnostics_name_their_element() -> None:
    with pytest.raises(NetFileError) as info:
        parse_net_yaml((GOLDEN / "several_errors.yaml").read_text(), "several_errors.yaml")
    assert [d.element for d in info.value.diagnostics] == [
        "P2",
        "P1",
        "t1",
        "t1",
        "t2",
        "t3",
        "P9",
        "safe",
    ]
