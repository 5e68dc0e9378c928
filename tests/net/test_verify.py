"""verify_net / verify_file: the shipped nets verify (the project's own CI check), broken nets
fail with readable counterexamples, bad formulas are located errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from smartloc.errors import FormulaError, NetFileError
from smartloc.net.behaviour_graph import BehaviourOptions, cycles_from_patterns
from smartloc.net.io import load_net
from smartloc.net.model import Net, Property
from smartloc.net.verify import PropertyResult, VerifyOptions, verify_file, verify_net
from tests.conftest import REPO, shared_file

SHIPPED = sorted(p for p in (REPO / "nets").iterdir() if p.suffix in (".yaml", ".yml", ".pnml"))
EXAMPLES = REPO / "docs" / "examples"


def by_name(results: tuple[PropertyResult, ...]) -> dict[str, PropertyResult]:
    return {r.name: r for r in results}


def test_shipped_nets_are_found() -> None:
    assert REPO / "nets" / "smart_localization.yaml" in SHIPPED


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_shipped_net_verifies(path: Path) -> None:
    """The project's own CI: every net in nets/ has every property at its expected verdict."""
    report = verify_file(path)
    failed = [r.name for r in report.properties if not r.passed]
    assert not failed, f"{path.name}: properties not as expected: {failed}"


def test_smart_localization_declares_what_the_paper_implies() -> None:
    net = load_net(REPO / "nets" / "smart_localization.yaml")
    formulas = {p.formula.strip() for p in net.properties}
    for required in (
        "safe",
        "deadlock_free",
        "invariant(P1 + P2 == 1)",
        "invariant(P3 + P4 == 1)",
        "invariant(P5 + P6 + P7 + P8 == 1)",
        "invariant(P9 + P10 == 1)",
        "invariant(P11 + P12 == 1)",
        "AG (P12 -> P9)",
        "AG AX[LocSucc] P7",
        "EF (P2 & P3 & P6 & P9 & P12)",
        "EF (P2 & P3 & P6 & P10 & P11)",
    ):
        assert required in formulas
    graphs = {p.formula.strip(): p.graph for p in net.properties}
    assert graphs["AG (P12 -> P9)"] == "behaviour"


def test_shipped_properties_hold_under_the_monitor_alphabet() -> None:
    """The monitors raise one of LocSucc/NotLocSucc and one of Obstacles/NotObstacles per
    cycle, and the runtime may raise LocalizerFault or MonitorFault: the verdicts do not change."""
    cycles = cycles_from_patterns(
        ["LocSucc|NotLocSucc, Obstacles|NotObstacles", "LocalizerFault", "MonitorFault"]
    )
    opts = VerifyOptions(behaviour=BehaviourOptions(cycles=cycles))
    report = verify_file(REPO / "nets" / "smart_localization.yaml", options=opts)
    assert report.passed, [r.name for r in report.properties if not r.passed]
    assert report.graphs["behaviour"].states == 6


def test_paper_run_witness_is_the_papers_sequence() -> None:
    report = verify_file(REPO / "nets" / "smart_localization.yaml", select=["scenario_paper_run"])
    (r,) = report.properties
    assert r.holds
    assert [(s.events, s.fired, s.marking) for s in r.trace] == [
        ((), (), {"P2": 1, "P3": 1, "P5": 1, "P10": 1, "P11": 1}),
        (("LocSucc",), ("t1", "t5", "t7", "t9"), {"P1": 1, "P4": 1, "P7": 1, "P10": 1, "P11": 1}),
        (("NotLocSucc",), ("t2", "t6", "t10"), {"P2": 1, "P3": 1, "P6": 1, "P10": 1, "P11": 1}),
        (("Obstacles",), ("t3", "t11"), {"P2": 1, "P3": 1, "P6": 1, "P9": 1, "P12": 1}),
        (("NotObstacles",), ("t4", "t12"), {"P2": 1, "P3": 1, "P6": 1, "P10": 1, "P11": 1}),
        (("LocSucc",), ("t1", "t5", "t8", "t9"), {"P1": 1, "P4": 1, "P7": 1, "P10": 1, "P11": 1}),
    ]


def test_broken_example_fails_with_the_shortest_counterexample() -> None:
    report = verify_file(EXAMPLES / "broken_crowd_net.yaml")
    assert not report.passed
    results = by_name(report.properties)
    assert results["safe"].passed and results["invariant_speech"].passed
    bad = results["move_back_only_when_crowded"]
    assert not bad.holds and bad.expected and not bad.passed
    assert [(s.events, s.fired, s.marking) for s in bad.trace] == [
        ((), (), {"P2": 1, "P3": 1, "P5": 1, "P10": 1, "P11": 1}),
        (("Obstacles",), ("t3", "t11"), {"P2": 1, "P3": 1, "P5": 1, "P9": 1, "P12": 1}),
        (("NotObstacles",), ("t4",), {"P2": 1, "P3": 1, "P5": 1, "P10": 1, "P12": 1}),
    ]
    assert [s.describe() for s in bad.trace] == [
        "start -> {P2, P3, P5, P10, P11}",
        "Obstacles: t3 t11 -> {P2, P3, P5, P9, P12}",
        "NotObstacles: t4 -> {P2, P3, P5, P10, P12}",
    ]


def test_livelock_is_a_failed_implicit_property() -> None:
    report = verify_file(EXAMPLES / "livelock_net.yaml")
    ll = by_name(report.properties)["livelock_free"]
    assert not ll.passed
    assert ll.trace[-1].livelock == ("speak", "hush")
    assert ll.trace[-1].events == ("Obstacles",)
    assert "speak -> hush keep firing" in ll.notes[0]


def test_expected_false_documents_a_known_violation() -> None:
    report = verify_file(REPO / "nets" / "smart_localization.yaml", select=["not_reversible"])
    (r,) = report.properties
    assert not r.holds and not r.expected and r.passed
    # the trace shows where the start marking can no longer be reached
    assert r.trace[-1].marking is not None and "P5" not in r.trace[-1].marking


def test_ad_hoc_formulas_and_selection() -> None:
    path = REPO / "nets" / "smart_localization.yaml"
    report = verify_file(path, select=["safe", "AG (P12 -> P5)"])
    assert [r.name for r in report.properties] == ["safe", "AG (P12 -> P5)"]
    adhoc = report.properties[1]
    assert adhoc.graph == "behaviour" and not adhoc.holds and adhoc.expected
    plain = verify_file(path, select=["enabled(t1) | enabled(t2)"], adhoc_graph="plain")
    assert plain.properties[0].graph == "plain" and plain.properties[0].holds


def write(tmp_path: Path, props: str) -> Path:
    text = (REPO / "docs" / "examples" / "broken_crowd_net.yaml").read_text(encoding="utf-8")
    head = text.split("properties:")[0]
    path = tmp_path / "net.yaml"
    path.write_text(head + "properties:\n" + props, encoding="utf-8")
    return path


def test_unknown_names_are_located_at_the_property(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        "  - name: ok\n    formula: safe\n"
        "  - name: typo\n    formula: AG (P13 -> AX[LocSuc] enabled(t99))\n",
    )
    lines = path.read_text(encoding="utf-8").splitlines()
    line = next(i for i, t in enumerate(lines, start=1) if "P13" in t)
    col = lines[line - 1].index("AG (") + 1
    with pytest.raises(FormulaError) as info:
        verify_file(path)
    diags = info.value.diagnostics
    assert [(d.line, d.column, d.element) for d in diags] == [
        (line, col + 4, "P13"),
        (line, col + 14, "LocSuc"),
        (line, col + 30, "t99"),
    ]
    assert diags[0].path == ("properties", 1, "formula")
    assert "did you mean" in diags[1].hint and "LocSucc" in diags[1].hint
    assert diags[0].format().startswith(f"{path}:{line}:{col + 4}: properties[1].formula:")


def test_syntax_error_in_a_quoted_formula_is_located(tmp_path: Path) -> None:
    path = write(tmp_path, '  - name: bad\n    formula: "AG (P12 -> )"\n')
    lines = path.read_text(encoding="utf-8").splitlines()
    line = next(i for i, t in enumerate(lines, start=1) if "P12 -> )" in t)
    col = lines[line - 1].index('"') + 2
    with pytest.raises(FormulaError) as info:
        verify_file(path)
    (d,) = info.value.diagnostics
    assert (d.line, d.column) == (line, col + 11)
    assert "expected" in d.message and "found ')'" in d.message


def test_transition_label_on_the_behaviour_graph_is_explained(tmp_path: Path) -> None:
    path = write(tmp_path, "  - name: bad\n    formula: EX[t1] P1\n")
    with pytest.raises(FormulaError, match="is a transition"):
        verify_file(path)
    path2 = write(tmp_path, "  - name: fine\n    formula: EX[t1] P1\n    graph: plain\n")
    assert verify_file(path2).properties[0].holds


def test_missing_file_is_a_net_file_error(tmp_path: Path) -> None:
    with pytest.raises(NetFileError):
        verify_file(tmp_path / "absent.yaml")


def unbounded_net(props: list[Property]) -> Net:
    return Net.model_validate(
        {
            "format": 1,
            "places": [{"id": "A", "tokens": 1}, {"id": "B"}],
            "transitions": [{"id": "pump", "event": "Go", "read": ["A"], "out": ["B"]}],
            "properties": [p.model_dump() for p in props],
        }
    )


def test_unbounded_net_on_the_plain_graph() -> None:
    net = unbounded_net(
        [
            Property(name="b", formula="bounded(5)", graph="plain"),
            Property(name="other", formula="AG A", graph="plain"),
        ]
    )
    report = verify_net(net)
    b, other = report.properties
    assert not b.holds and b.conclusive and "unbounded" in b.notes[0] and "B" in b.notes[0]
    # the trace replays the pumping sequence until B exceeds the bound
    assert b.trace[0].marking == {"A": 1}
    assert b.trace[-1].marking == {"A": 1, "B": 6}
    assert not other.conclusive and not other.passed


def test_truncated_plain_graph_is_inconclusive() -> None:
    net = load_net(REPO / "nets" / "smart_localization.yaml")
    report = verify_net(
        net,
        properties=[Property(name="s", formula="safe", graph="plain")],
        options=VerifyOptions(max_states=5),
    )
    (r,) = report.properties
    assert not r.conclusive and not r.passed
    assert "truncated" in r.notes[-1]


def test_report_json_shape() -> None:
    report = verify_file(EXAMPLES / "broken_crowd_net.yaml")
    d = report.to_dict()
    assert d["file"].endswith("broken_crowd_net.yaml")
    assert d["states"] == report.graphs["behaviour"].states
    p = d["properties"][2]
    assert set(p) >= {"name", "formula", "holds", "expected", "trace"}
    assert p["trace"][1] == {
        "events": ["Obstacles"],
        "fired": ["t3", "t11"],
        "marking": {"P2": 1, "P3": 1, "P5": 1, "P9": 1, "P12": 1},
    }


# ---------------------------------------------------------------------- MCC oracles
MCC_SMALL = [
    "ERK-PT-000001",
    "Eratosthenes-PT-010",
    "ResAllocation-PT-R003C003",
    "CircadianClock-PT-000001",
    "DatabaseWithMutex-PT-02",
    "TokenRing-PT-005",
    "CircularTrains-PT-012",
    "Philosophers-PT-000005",
    "SimpleLoadBal-PT-02",
    "DrinkVendingMachine-PT-02",
    "HouseConstruction-PT-00002",
    "Railroad-PT-005",
]


#: Oracle entries that do not apply to the P/T model in ../shared/data (checked by hand):
#: the MCC explanations say "false for the colored net, true for its unfolded P/T nets"
#: (DatabaseWithMutex SAFE) and "true in the colored version, false in the P/T unfolding"
#: (TokenRing LIVE); SimpleLoadBal-PT-02's graph has exactly the oracle's 832 states and is
#: strongly connected, hence reversible, although the CSV says false (no explanation given).
ORACLE_CAVEATS = {
    ("DatabaseWithMutex-PT-02", "safe"),
    ("TokenRing-PT-005", "live"),
    ("SimpleLoadBal-PT-02", "reversible"),
}


def mcc_oracle(model: str) -> dict[str, str]:
    import csv

    path = shared_file("pnml/expected.csv")
    with path.open(encoding="utf-8") as fh:
        rows = {row["model"]: row for row in csv.DictReader(fh)}
    return rows[model]


@pytest.mark.parametrize("model", MCC_SMALL)
def test_shortcuts_match_the_mcc_verdicts(model: str) -> None:
    """safe / deadlock_free / reversible / live(t) for all t on the plain graph against the
    Model Checking Contest's verdicts; a deadlock counterexample replays through the engine."""
    from smartloc.net.compiled import compile_net
    from smartloc.net.engine import enabled, fire, initial_marking, marking_to_dict

    oracle = mcc_oracle(model)
    net = load_net(shared_file(f"pnml/{model}/model.pnml"), closure_checks=False)
    props = [
        Property(name="safe", formula="safe", graph="plain"),
        Property(name="deadlock_free", formula="deadlock_free", graph="plain"),
        Property(name="reversible", formula="reversible", graph="plain"),
        Property(name="live", formula="live", graph="plain"),
    ]
    report = verify_net(net, properties=props)
    assert report.graphs["plain"].states == int(oracle["states"])
    got = by_name(report.properties)
    truth = {
        "safe": oracle["safe"],
        "deadlock_free": {"true": "false", "false": "true"}.get(oracle["deadlock"], "unknown"),
        "reversible": oracle["reversible"],
        "live": oracle["live"],
    }
    for name, value in truth.items():
        if value != "unknown" and (model, name) not in ORACLE_CAVEATS:
            assert got[name].holds == (value == "true"), name
    # Independent check of reversibility: every state reaches M0 <=> one strong component.
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    from smartloc.net.reachability import explore

    rg = explore(compile_net(net))
    n = rg.n_states
    adj = csr_matrix((np.ones(rg.n_edges), (rg.edge_src, rg.edge_dst)), shape=(n, n))
    strong, _ = connected_components(adj, directed=True, connection="strong")
    assert got["reversible"].holds == (strong == 1)
    dl = got["deadlock_free"]
    if not dl.holds:
        cnet = compile_net(net)
        m = initial_marking(cnet)
        for step in dl.trace[1:]:
            (t,) = step.fired
            m = fire(cnet, m, t)
            assert marking_to_dict(cnet, m) == step.marking
        assert enabled(cnet, m) == ()


def test_misspelt_property_name_gets_a_did_you_mean() -> None:
    with pytest.raises(FormulaError) as info:
        verify_file(REPO / "nets" / "smart_localization.yaml", select=["safty"])
    (d,) = info.value.diagnostics
    assert "no property or place" in d.message and d.hint == "did you mean 'safe'?"
    # a place name alone is a formula ("P9 is marked"), checked on the behaviour graph
    report = verify_file(REPO / "nets" / "smart_localization.yaml", select=["P10"])
    assert report.properties[0].holds


def test_property_diagnostics_for_net_checkers(tmp_path: Path) -> None:
    from smartloc.net.verify import property_diagnostics

    assert property_diagnostics(load_net(REPO / "nets" / "smart_localization.yaml")) == []
    path = write(tmp_path, "  - name: a\n    formula: AG P99\n  - name: b\n    formula: EF (\n")
    diags = property_diagnostics(load_net(path), file=str(path))
    assert [d.element for d in diags] == ["P99", None]
    assert all(d.line is not None for d in diags)


def test_start_up_livelock_makes_everything_inconclusive() -> None:
    net = Net.model_validate(
        {
            "format": 1,
            "places": [{"id": "A", "tokens": 1}, {"id": "B"}],
            "transitions": [
                {"id": "ab", "in": ["A"], "out": ["B"]},
                {"id": "ba", "in": ["B"], "out": ["A"]},
            ],
            "properties": [{"name": "p", "formula": "AG A"}],
        }
    )
    report = verify_net(net)
    livelock, p = report.properties
    assert livelock.name == "livelock_free" and not livelock.passed
    assert livelock.trace[0].livelock == ("ab", "ba")
    assert not p.conclusive and not p.passed


def test_progress_messages() -> None:
    seen: list[str] = []
    verify_file(
        REPO / "nets" / "smart_localization.yaml", select=["safe", "P10"], progress=seen.append
    )
    assert "building the behaviour graph" in seen
    assert "checking safe" in seen and "checking P10" in seen


def test_docstring_examples_run() -> None:
    import doctest

    import smartloc.net.behaviour_graph
    import smartloc.net.ctl.checker
    import smartloc.net.verify

    for module in (smartloc.net.behaviour_graph, smartloc.net.ctl.checker, smartloc.net.verify):
        failures, tried = doctest.testmod(module)
        assert tried > 0 and failures == 0, module.__name__


def test_docs_python_example_runs(tmp_path: Path) -> None:
    import re
    import subprocess
    import sys

    doc = (REPO / "docs" / "verification.md").read_text(encoding="utf-8")
    (block,) = re.findall(r"```python\n(.*?)```", doc, flags=re.S)
    script = tmp_path / "example.py"
    script.write_text(block, encoding="utf-8")
    done = subprocess.run(
        [sys.executable, str(script)], cwd=REPO, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert "move_back_only_when_crowded True" in done.stdout
