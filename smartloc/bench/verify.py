"""``smartloc bench verify``: the verifier's speed.

Three figures, measured in one run:

- ``shipped``: ``verify_net`` on the shipped smart-localization net, all its properties (the
  behaviour graph, the plain reachability graph and every CTL check) — what ``smartloc verify``
  costs in CI per net;
- ``behaviour_graph``: building the behaviour graph of that net alone, with the monitors'
  edge alphabet (one of LocSucc/NotLocSucc with one of Obstacles/NotObstacles per cycle);
- ``ctl``: CTL checks with counterexamples on the plain reachability graph of a Model
  Checking Contest model (default Philosophers-PT-000010: 59,049 states, 459,270 edges), as
  seconds and states per second per formula; the graph is built once and not timed.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from smartloc.bench._options import default_pnml_dir, pnml_dir_option, repeat_option
from smartloc.bench._timing import TimingStats, measure, result_envelope
from smartloc.cli._common import emit_json, format_option, out_console
from smartloc.errors import UserError

__all__ = ["CTL_FORMULAS", "DEFAULT_CTL_MODEL", "command", "run_benchmark"]

#: The MCC model of the CTL figures when none is named.
DEFAULT_CTL_MODEL = "Philosophers-PT-000010"

#: The formulas timed on the MCC graph (``{p}``: the model's first place).
CTL_FORMULAS: tuple[str, ...] = (
    "deadlock_free",
    "reversible",
    "AG EF {p}",
    "AF !{p}",
    "EG {p}",
    "A[true U !{p}]",
    "E[{p} U deadlock]",
)


def _ctl_on_model(model_file: Path, repeat: int) -> dict[str, Any]:
    from smartloc.net.compiled import compile_net
    from smartloc.net.ctl import Checker, parse_formula
    from smartloc.net.io import load_net
    from smartloc.net.verify import VerifyOptions, plain_state_space

    net = load_net(model_file, closure_checks=False)
    space, graph_seconds = plain_state_space(compile_net(net), VerifyOptions())
    place = space.places[0]
    init = measure(lambda: Checker(space), repeat=repeat, warmup=0)
    rows: dict[str, Any] = {}
    for template in CTL_FORMULAS:
        text = template.format(p=place)
        formula = parse_formula(text)

        def check(f: Any = formula) -> object:
            return Checker(space).explain(f)

        stats = measure(check, repeat=repeat, warmup=1)
        verdict = Checker(space).explain(formula)
        rows[text] = {
            **stats.to_dict(),
            "holds": verdict.holds,
            "trace_states": len(verdict.path.states),
            "states_per_s": round(space.n_states / (stats.median_us * 1e-6)),
        }
    return {
        "model": model_file.parent.name,
        "states": space.n_states,
        "edges": space.n_edges,
        "graph_seconds": round(graph_seconds, 3),
        "checker_init": init.to_dict(),
        "formulas": rows,
    }


def run_benchmark(
    *, repeat: int = 5, model: str | None = None, pnml_dir: Path | None = None
) -> dict[str, Any]:
    """Run the benchmark and return its JSON envelope.

    Args:
        repeat: Samples per figure.
        model: MCC model for the CTL figures (a folder of ``pnml_dir``); ``None``:
            ``DEFAULT_CTL_MODEL``, whose CTL figures are skipped (with a note) when it is absent.
        pnml_dir: Folder of MCC models (default ``../shared/data/pnml``).

    Returns:
        The result envelope (see :func:`smartloc.bench._timing.result_envelope`).

    Raises:
        UserError: A model named explicitly is not in ``pnml_dir``.
    """
    from smartloc.net.behaviour_graph import (
        BehaviourOptions,
        build_behaviour_graph,
        cycles_from_patterns,
    )
    from smartloc.net.compiled import compile_net
    from smartloc.net.io import load_net
    from smartloc.net.verify import verify_net
    from smartloc.resources import find_bundled_net

    path = find_bundled_net("smart_localization")
    assert path is not None, "the shipped smart_localization net is missing"
    net = load_net(path)
    shipped: TimingStats = measure(lambda: verify_net(net), repeat=repeat, warmup=1)
    cnet = compile_net(net)
    opts = BehaviourOptions(
        cycles=cycles_from_patterns(["LocSucc|NotLocSucc,Obstacles|NotObstacles"])
    )
    bg: TimingStats = measure(lambda: build_behaviour_graph(cnet, opts), repeat=repeat * 20)
    results: dict[str, Any] = {
        "shipped": {**shipped.to_dict(), "properties": len(net.properties)},
        "behaviour_graph": bg.to_dict(),
    }
    notes = [
        "times are wall-clock on a possibly shared machine (see machine.load_average)",
        "ctl: one fresh Checker per sample, so every sub-formula is computed, not cached",
    ]
    named = model is not None
    model = model or DEFAULT_CTL_MODEL
    model_file = (pnml_dir or default_pnml_dir()) / model / "model.pnml"
    if model_file.is_file():
        results["ctl"] = _ctl_on_model(model_file, repeat)
    elif named:
        raise UserError(f"{model_file}: no such MCC model; check --model {model} and --pnml-dir")
    else:
        notes.append(f"ctl skipped: {model} not found (looked for {model_file})")
    return result_envelope(
        "verify", results, params={"repeat": repeat, "model": model}, notes=notes
    )


@click.command("verify")
@repeat_option(5, "Samples per figure.")
@click.option(
    "--model",
    default=None,
    help="MCC model (folder of ../shared/data/pnml) for the CTL figures"
    " [default: Philosophers-PT-000010, skipped when absent].",
)
@pnml_dir_option
@format_option
def command(repeat: int, model: str | None, pnml_dir: Path | None, fmt: str) -> None:
    """Time smartloc verify: the shipped net end to end, its behaviour graph, CTL on MCC graphs.

    \b
    Examples:
      smartloc bench verify
      smartloc bench verify --format json > verify.json
      smartloc bench verify --model Dekker-PT-010 --repeat 3
    """
    result = run_benchmark(repeat=repeat, model=model, pnml_dir=pnml_dir)
    if fmt == "json":
        emit_json(result)
        return
    from rich.table import Table
    from rich.text import Text

    r = result["results"]
    console = out_console()
    console.print(
        f"verify_net(smart_localization), {r['shipped']['properties']} properties:"
        f" median {r['shipped']['median_us'] / 1000:.1f} ms;"
        f" behaviour graph (4 cycles per state): median {r['behaviour_graph']['median_us']:.0f} µs",
        markup=False,
    )
    if "ctl" in r:
        c = r["ctl"]
        table = Table(
            title=f"CTL on {c['model']} ({c['states']} states, {c['edges']} edges)",
            title_justify="left",
        )
        for col in ("formula", "holds", "median ms", "p95 ms", "states/s", "trace"):
            table.add_column(col, justify="left" if col == "formula" else "right")
        for text, row in c["formulas"].items():
            table.add_row(
                Text(text),
                str(row["holds"]),
                f"{row['median_us'] / 1000:.1f}",
                f"{row['p95_us'] / 1000:.1f}",
                f"{row['states_per_s']:,}",
                str(row["trace_states"]),
            )
        console.print(table)
    for note in result["notes"]:
        console.print(note, markup=False, style="dim")
    m = result["machine"]
    console.print(f"{m['cpu']}, load {m['load_average']}", markup=False, style="dim")
