"""DOT pictures of nets: drawing conventions, escaping, Graphviz output."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from smartloc.errors import OutputFileError
from smartloc.net.model import Net
from smartloc.net.render import RenderOptions, net_to_dot, render_net
from smartloc.net.yaml_io import load_net_yaml
from tests.conftest import REPO

HAS_DOT = shutil.which("dot") is not None


def small() -> Net:
    return Net.model_validate(
        {
            "format": 1,
            "name": 'say "hi"',
            "places": [
                {"id": "A", "tokens": 2, "label": 'the "A" place'},
                {"id": "B", "tokens": 7, "capacity": 9},
                {"id": "C"},
            ],
            "transitions": [
                {"id": "go", "event": "Go", "priority": 3, "in": {"A": 2}, "out": ["C"]},
                {"id": "auto", "read": {"B": 2}, "inhibit": ["C"], "out": ["A"]},
            ],
            "actions": {"C": {"say": 'He said "move"', "volume": 3}},
        }
    )


def line_of(dot: str, start: str) -> str:
    return next(line for line in dot.splitlines() if line.strip().startswith(start))


def test_places_tokens_actions_and_capacity() -> None:
    dot = net_to_dot(small())
    a = line_of(dot, '"p:A" [')
    assert "shape=circle" in a and 'label="●●"' in a and "#cfe8ff" in a
    b = line_of(dot, '"p:B" [')
    assert 'label="7"' in b and "B (cap 9)" in b  # more than max_dots: a count
    c = line_of(dot, '"p:C" [')
    assert 'label=" "' in c and 'fillcolor="white"' in c
    assert 'say: He said \\"move\\"' in c and "volume: 3" in c


def test_transitions_show_event_and_priority() -> None:
    dot = net_to_dot(small())
    go = line_of(dot, '"t:go" [')
    assert "shape=box" in go and 'label="go\\nGo\\nprio 3"' in go
    auto = line_of(dot, '"t:auto" [')
    assert "#444444" in auto  # immediate: dark box


def test_arc_styles_and_weights() -> None:
    dot = net_to_dot(small())
    assert '"p:A" -> "t:go" [label="2"];' in dot
    assert '"t:go" -> "p:C" [];' in dot
    read = line_of(dot, '"p:B" -> "t:auto"')
    assert "style=dashed" in read and "arrowhead=none" in read and 'label="2"' in read
    inhibit = line_of(dot, '"p:C" -> "t:auto"')
    assert "arrowhead=odot" in inhibit and "label" not in inhibit


def test_marking_option_and_labels() -> None:
    dot = net_to_dot(small(), {"C": 1}, options=RenderOptions(show_labels=True, max_dots=0))
    assert 'label="1"' in line_of(dot, '"p:C" [')
    assert 'label=" "' in line_of(dot, '"p:A" [')
    assert 'the \\"A\\" place' in line_of(dot, '"p:A" [')
    assert dot.startswith('digraph "say \\"hi\\"" {')


def test_shipped_net_has_every_element() -> None:
    net = load_net_yaml(REPO / "nets" / "smart_localization.yaml")
    dot = net_to_dot(net)
    assert len(re.findall(r'^  "p:P\d+" \[', dot, flags=re.M)) == 12
    assert len(re.findall(r'^  "t:t\d+m?" \[', dot, flags=re.M)) == 14
    n_arcs = sum(1 for t in net.transitions for _ in t.arcs())
    assert dot.count(" -> ") == n_arcs
    assert dot.count("style=dashed") == sum(len(t.read) for t in net.transitions)


@pytest.mark.skipif(not HAS_DOT, reason="Graphviz 'dot' is not installed")
def test_graphviz_parses_the_dot_text() -> None:
    net = load_net_yaml(REPO / "nets" / "smart_localization.yaml")
    proc = subprocess.run(
        ["dot", "-Tjson"], input=net_to_dot(net).encode(), capture_output=True, check=True
    )
    graph = json.loads(proc.stdout)
    names = {o["name"] for o in graph["objects"]}
    assert {"p:P1", "p:P12", "t:t1", "t:t13"} <= names
    assert len(graph["edges"]) == sum(1 for t in net.transitions for _ in t.arcs())


@pytest.mark.skipif(not HAS_DOT, reason="Graphviz 'dot' is not installed")
def test_render_png_and_svg(tmp_path: Path) -> None:
    png = render_net(small(), tmp_path / "n.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    svg = render_net(small(), tmp_path / "n.svg")
    assert "<svg" in svg.read_text(encoding="utf-8")


def test_render_errors_keep_files(tmp_path: Path) -> None:
    with pytest.raises(OutputFileError, match=r"suffix '\.jpg'"):
        render_net(small(), tmp_path / "n.jpg")
    existing = tmp_path / "n.dot"
    existing.write_text("old", encoding="utf-8")
    with pytest.raises(OutputFileError, match="exists"):
        render_net(small(), existing, force=False)
    assert existing.read_text(encoding="utf-8") == "old"
    render_net(small(), existing)
    assert existing.read_text(encoding="utf-8").startswith("digraph")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["n.dot"]  # no temporary left
