"""``smartloc bench reach``: reachability-graph speed on MCC models, side by side with SNAKES.

For each model the whole :func:`~smartloc.net.reachability.explore` call is timed on a
compiled net (structural bounds from P-invariants, the firing tables, the numba BFS, trimming
the arrays; nothing is cached between calls, every run builds its graph from scratch); the
state and edge counts are checked against the contest's oracle (``expected.csv``). SNAKES's
``StateGraph`` builds the same graphs for the models it finishes in reasonable time.

Both sides are timed the same way: one untimed warm-up of each in the process (smartloc:
loading the compiled kernels; SNAKES: a first build); then per model one untimed run whose
time sets ``number``, the runs per sample, so a sample lasts at least
``min_sample_seconds`` (timeit's rule: a 0.2 ms exploration is averaged over a few hundred
runs, a 0.2 s SNAKES build is one run); then ``repeat`` samples, each the mean of ``number``
back-to-back runs, of which the median and the minimum are reported. The ratio is SNAKES's
median over smartloc's, on wall-clock and on CPU time. Neither side's net conversion
(``compile_net``, ``to_snakes``) is in those times; both are reported apart. The exploration
is single-threaded (one core); the peak resident memory of the benchmark process is reported
as an upper bound of the exploration's memory.
"""

from __future__ import annotations

import csv
import math
import resource
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import click
import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from smartloc.bench._options import (
    default_pnml_dir,
    mcc_models_option,
    pnml_dir_option,
    repeat_option,
)
from smartloc.bench._timing import result_envelope, stats_from_samples
from smartloc.cli._common import EXIT_CHECK_FAILED, emit_json, format_option, out_console
from smartloc.errors import UserError

__all__ = ["ReachBenchOptions", "command", "default_pnml_dir", "run_reach_bench"]

#: Models timed by default (the issue's three).
DEFAULT_MODELS: tuple[str, ...] = (
    "Philosophers-PT-000010",
    "SharedMemory-PT-000010",
    "Dekker-PT-010",
)

#: Models also built with SNAKES by default (it takes about 0.2 s and 2 s on them).
DEFAULT_SNAKES_MODELS: tuple[str, ...] = ("Philosophers-PT-000005", "SharedMemory-PT-000005")

#: The issue's bars.
BAR_PHILOSOPHERS_STATES_PER_S = 500_000.0
BAR_SHAREDMEMORY_SECONDS = 10.0
BAR_MEMORY_MB = 4096.0
BAR_SNAKES_RATIO = 300.0
#: The SNAKES bar is judged on models with at least this many states (Philosophers-PT-000005).
BAR_SNAKES_MIN_STATES = 243


class ReachBenchOptions(BaseModel):
    """What ``smartloc bench reach`` measures."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    pnml_dir: Path = Field(
        default_factory=default_pnml_dir, description="Folder of MCC models (`<Model>/model.pnml`)."
    )
    models: tuple[str, ...] = Field(DEFAULT_MODELS, description="Models timed with smartloc.")
    snakes_models: tuple[str, ...] = Field(
        DEFAULT_SNAKES_MODELS, description="Models also built with SNAKES StateGraph."
    )
    repeat: int = Field(3, ge=1, description="Timed samples per model and side (count).")
    min_sample_seconds: float = Field(
        0.05,
        ge=0.0,
        description="Shortest sample (s): a sample is the mean of as many back-to-back runs"
        " as its warm-up run says fit in this time [G]; 0 gives one run per sample.",
    )


def _expected(pnml_dir: Path) -> dict[str, dict[str, str]]:
    path = pnml_dir / "expected.csv"
    if not path.exists():
        return {}
    with path.open(encoding="utf-8", newline="") as fh:
        return {row["model"]: row for row in csv.DictReader(fh)}


def _load(pnml_dir: Path, model: str) -> Any:
    from smartloc.net.pnml import load_pnml

    path = pnml_dir / model / "model.pnml"
    if not path.exists():
        raise UserError(f"model {model}: {path} not found; pass --pnml-dir or drop the model")
    return load_pnml(path)


def _peak_rss_mb() -> float:
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    # Linux reports KiB, macOS bytes.
    return float(peak) / (1024.0 * 1024.0 if sys.platform == "darwin" else 1024.0)


@dataclass
class _Samples:
    """Timed runs of one side on one model: ``repeat`` samples of ``number`` runs each."""

    wall: list[float]
    cpu: list[float]
    number: int
    warmup_seconds: float
    result: Any


def _sampled(
    one_run: Callable[[], tuple[float, float, Any]], repeat: int, min_sample_seconds: float
) -> _Samples:
    """Time ``one_run`` the way both sides of the benchmark are timed.

    One untimed warm-up run, whose time also sets ``number`` (runs per sample) so a sample
    lasts at least ``min_sample_seconds`` (timeit's rule); then ``repeat`` samples, each the
    mean of ``number`` back-to-back runs. ``one_run`` times itself (so set-up it does before
    the timed part, such as converting the net, is not counted) and returns
    ``(wall s, CPU s, result)``; every run starts from scratch.
    """
    warm_wall, _, result = one_run()
    result = None
    number = max(1, math.ceil(min_sample_seconds / max(warm_wall, 1e-9)))
    wall, cpu = [], []
    for _ in range(repeat):
        w_sum = c_sum = 0.0
        for _ in range(number):
            result = None  # free the previous result before building the next
            w, c, result = one_run()
            w_sum += w
            c_sum += c
        wall.append(w_sum / number)
        cpu.append(c_sum / number)
    return _Samples(wall, cpu, number, warm_wall, result)


def _explore_run(cnet: Any) -> Callable[[], tuple[float, float, Any]]:
    from smartloc.net.reachability import explore

    def run() -> tuple[float, float, Any]:
        t0, c0 = time.perf_counter(), time.process_time()
        graph = explore(cnet)
        return time.perf_counter() - t0, time.process_time() - c0, graph

    return run


def _compile_run(net: Any) -> Callable[[], tuple[float, float, Any]]:
    from smartloc.net.compiled import compile_net

    def run() -> tuple[float, float, Any]:
        t0, c0 = time.perf_counter(), time.process_time()
        compile_net(net)
        return time.perf_counter() - t0, time.process_time() - c0, None

    return run


def _snakes_run(net: Any, converted: list[float]) -> Callable[[], tuple[float, float, Any]]:
    """One ``StateGraph(...).build()`` on a fresh conversion (its time goes to ``converted``)."""
    from snakes.nets import StateGraph

    from smartloc.net.snakes_bridge import to_snakes

    def run() -> tuple[float, float, Any]:
        t0 = time.perf_counter()
        snet = to_snakes(net)  # a fresh net each run: StateGraph fires on it
        converted.append(time.perf_counter() - t0)
        t0, c0 = time.perf_counter(), time.process_time()
        sg = StateGraph(snet)
        sg.build()
        return time.perf_counter() - t0, time.process_time() - c0, len(sg)

    return run


def run_reach_bench(options: ReachBenchOptions) -> dict[str, Any]:
    """Run the benchmark.

    Args:
        options: What to measure.

    Returns:
        The JSON envelope of :func:`smartloc.bench._timing.result_envelope`.

    Raises:
        UserError: A model file is missing.
    """
    from smartloc.net.compiled import compile_net
    from smartloc.net.reachability import explore

    expected = _expected(options.pnml_dir)
    t0 = time.perf_counter()
    warm = _load(
        options.pnml_dir, options.snakes_models[0] if options.snakes_models else options.models[0]
    )
    explore(compile_net(warm), max_states=1000)
    warmup_s = time.perf_counter() - t0
    snakes_warmup_s = None
    if options.snakes_models:
        t0 = time.perf_counter()
        _snakes_run(warm, [])()
        snakes_warmup_s = round(time.perf_counter() - t0, 3)

    per_sample = options.min_sample_seconds
    models: dict[str, Any] = {}
    ours: dict[str, float] = {}
    for model in dict.fromkeys([*options.models, *options.snakes_models]):
        net = _load(options.pnml_dir, model)
        compiled = _sampled(_compile_run(net), options.repeat, per_sample)
        compile_s = float(np.median(compiled.wall))
        timed = _sampled(_explore_run(compile_net(net)), options.repeat, per_sample)
        graph = timed.result
        wall, cpu = timed.wall, timed.cpu
        stats = stats_from_samples(wall, number=timed.number)
        seconds = stats.median_us * 1e-6
        cpu_seconds = float(np.median(cpu))
        ours[model] = seconds
        row = expected.get(model)
        exact = None
        if row is not None:
            exact = graph.n_states == int(row["states"]) and graph.n_edges == int(
                row["transitions"]
            )
        stored = graph.packed.nbytes + graph.parent_edge.nbytes
        edge_bytes = graph.edge_src.nbytes + graph.edge_dst.nbytes + graph.edge_transition.nbytes
        models[model] = {
            "states": graph.n_states,
            "edges": graph.n_edges,
            "oracle_states": None if row is None else int(row["states"]),
            "oracle_edges": None if row is None else int(row["transitions"]),
            "exact": exact,
            "seconds_median": round(seconds, 6),
            "seconds_min": round(stats.min_us * 1e-6, 6),
            "cpu_seconds_median": round(cpu_seconds, 6),
            "states_per_s": round(graph.n_states / seconds, 1),
            "states_per_cpu_s": round(graph.n_states / max(cpu_seconds, 1e-9), 1),
            "edges_per_s": round(graph.n_edges / seconds, 1),
            "words_per_state": graph.layout.n_words,
            "bytes_per_state": round(stored / graph.n_states, 2),
            "bytes_per_edge": round(edge_bytes / max(1, graph.n_edges), 2),
            "graph_mb": round((stored + edge_bytes) / 2**20, 2),
            "repeat": options.repeat,
            "number": timed.number,
            "seconds_samples": [round(x, 6) for x in wall],
            "cpu_seconds_samples": [round(x, 6) for x in cpu],
            "warmup_seconds": round(timed.warmup_seconds, 6),
            "compile_seconds_median": round(compile_s, 6),
        }
        del graph, timed

    snakes: dict[str, Any] = {}
    for model in options.snakes_models:
        convert: list[float] = []
        timed = _sampled(
            _snakes_run(_load(options.pnml_dir, model), convert), options.repeat, per_sample
        )
        wall, cpu, n = timed.wall, timed.cpu, int(timed.result)
        convert_s = float(np.median(convert))
        snakes_s = float(np.median(wall))
        snakes_min = min(wall)
        snakes_cpu = float(np.median(cpu))
        mine = models[model]
        snakes[model] = {
            "states": n,
            "snakes_seconds": round(snakes_s, 4),
            "snakes_seconds_min": round(snakes_min, 4),
            "snakes_cpu_seconds": round(snakes_cpu, 4),
            "snakes_states_per_s": round(n / snakes_s, 1),
            "snakes_seconds_samples": [round(x, 4) for x in wall],
            "snakes_cpu_seconds_samples": [round(x, 4) for x in cpu],
            "snakes_number": timed.number,
            "smartloc_number": mine["number"],
            "smartloc_seconds": round(ours[model], 6),
            "smartloc_seconds_min": mine["seconds_min"],
            "smartloc_cpu_seconds": mine["cpu_seconds_median"],
            "ratio": round(snakes_s / ours[model], 1),
            "ratio_min": round(snakes_min / max(mine["seconds_min"], 1e-9), 1),
            "ratio_cpu": round(snakes_cpu / max(mine["cpu_seconds_median"], 1e-9), 1),
            "to_snakes_seconds": round(convert_s, 6),
            "ratio_with_conversion": round(
                (snakes_s + convert_s) / (ours[model] + mine["compile_seconds_median"]), 1
            ),
            "repeat": options.repeat,
            "same_states": n == mine["states"],
        }

    peak_mb = _peak_rss_mb()
    bars: dict[str, Any] = {}
    phil = models.get("Philosophers-PT-000010")
    if phil is not None:
        bars["philosophers10_states_per_s"] = phil["states_per_s"]
        bars["philosophers10_states_per_cpu_s"] = phil["states_per_cpu_s"]
        bars["philosophers10_ok"] = phil["states_per_cpu_s"] >= BAR_PHILOSOPHERS_STATES_PER_S
    shm = models.get("SharedMemory-PT-000010")
    if shm is not None:
        bars["sharedmemory10_seconds"] = shm["seconds_median"]
        bars["sharedmemory10_cpu_seconds"] = shm["cpu_seconds_median"]
        bars["sharedmemory10_ok"] = shm["cpu_seconds_median"] < BAR_SHAREDMEMORY_SECONDS
        bars["peak_rss_mb"] = round(peak_mb, 1)
        bars["memory_ok"] = peak_mb < BAR_MEMORY_MB
    for model, s in snakes.items():
        # Judged on both clocks: a loaded machine stretches SNAKES's long build more often
        # than smartloc's short one, which flatters the wall-clock ratio alone.
        # The issue's bar is about models of Philosophers-PT-000005's size or larger; a
        # smaller one is reported, not judged.
        bars[f"snakes_ratio_{model}"] = s["ratio"]
        bars[f"snakes_ratio_cpu_{model}"] = s["ratio_cpu"]
        if s["states"] >= BAR_SNAKES_MIN_STATES:
            ratio = min(s["ratio"], s["ratio_cpu"])
            bars[f"snakes_ratio_{model}_ok"] = ratio >= BAR_SNAKES_RATIO
    bars["exact_ok"] = all(m["exact"] is not False for m in models.values()) and all(
        s["same_states"] for s in snakes.values()
    )
    results = {
        "models": models,
        "snakes": snakes,
        "bars": bars,
        "warmup_seconds": round(warmup_s, 3),
        "snakes_warmup_seconds": snakes_warmup_s,
        "peak_rss_mb": round(peak_mb, 1),
    }
    params = {
        "pnml_dir": "../shared/data/pnml"
        if options.pnml_dir.resolve() == default_pnml_dir().resolve()
        else str(options.pnml_dir),
        "models": list(options.models),
        "snakes_models": list(options.snakes_models),
        "repeat": options.repeat,
        "min_sample_seconds": options.min_sample_seconds,
        "threads": 1,
    }
    notes = [
        "seconds: whole explore() call on a compiled net (P-invariant bounds, firing tables,"
        " BFS, trimming; nothing cached between calls, every run builds its graph from"
        " scratch); cpu_seconds: the process's CPU time over the same call (single-threaded)",
        "both sides timed alike: one untimed warm-up in the process (smartloc loads its"
        " compiled kernels, SNAKES builds a first graph); per model one untimed run that sets"
        " number, the runs per sample, so a sample lasts at least min_sample_seconds"
        " (timeit's rule); then repeat samples, each the mean of number back-to-back runs;"
        " median and min of the samples, every sample listed; neither net conversion"
        " (compile_net, to_snakes) is timed",
        "the speed bars are judged on CPU time, which a shared, loaded machine does not"
        " inflate; wall-clock figures are reported beside them",
        "ratio: median SNAKES StateGraph build time / median smartloc explore() time on the"
        " same model; ratio_min: the same with the fastest runs; ratio_cpu: with median CPU"
        " times; the bar needs both ratio and ratio_cpu; ratio_with_conversion adds each"
        " side's net conversion (to_snakes, compile_net; medians) to its time",
        f"bars: >= {BAR_PHILOSOPHERS_STATES_PER_S:,.0f} states/s on Philosophers-PT-000010,"
        f" SharedMemory-PT-000010 in < {BAR_SHAREDMEMORY_SECONDS:.0f} s within"
        f" {BAR_MEMORY_MB:.0f} MB, >= {BAR_SNAKES_RATIO:.0f} x SNAKES on models of at least"
        f" {BAR_SNAKES_MIN_STATES} states (Philosophers-PT-000005 or larger)",
        "peak_rss_mb: the whole benchmark process (an upper bound of one exploration)",
    ]
    return result_envelope("reach", results, params=params, notes=notes)


def _seconds(value: float) -> str:
    """Three significant digits, never in exponent notation (0.000311, 0.0433, 7.61)."""
    if value <= 0:
        return "0"
    return f"{value:.{max(0, 2 - math.floor(math.log10(value)))}f}"


def _print_table(result: dict[str, Any]) -> None:
    from rich.table import Table

    table = Table(title="reachability graph, one core (whole explore() call, medians)", box=None)
    columns = ("model", "states", "edges", "exact", "s", "cpu s", "states/cpu s", "B/state", "MB")
    for col in columns:
        table.add_column(col, justify="left" if col == "model" else "right", no_wrap=True)
    for name, m in result["results"]["models"].items():
        table.add_row(
            name,
            f"{m['states']:,}",
            f"{m['edges']:,}",
            {True: "yes", False: "NO", None: "-"}[m["exact"]],
            _seconds(m["seconds_median"]),
            _seconds(m["cpu_seconds_median"]),
            f"{m['states_per_cpu_s']:,.0f}",
            f"{m['bytes_per_state']:.1f}",
            f"{m['graph_mb']:.1f}",
        )
    console = out_console()
    # Never crop a number to fit a narrow (or piped, 80-column) console: print at full width.
    natural = console.measure(table, options=console.options.update(width=10_000)).maximum
    console.width = max(console.width, natural)
    console.print(table)
    for name, s in result["results"]["snakes"].items():
        console.print(
            f"SNAKES {name}: {_seconds(s['snakes_seconds'])} s"
            f" ({s['snakes_states_per_s']:,.0f} states/s), smartloc"
            f" {_seconds(s['smartloc_seconds'])} s: x{s['ratio']:,.0f}"
            f" (CPU x{s['ratio_cpu']:,.0f}; medians of {s['repeat']} samples)",
            markup=False,
            highlight=False,
        )
    console.print(f"peak RSS {result['results']['peak_rss_mb']:.0f} MB", markup=False)
    for key, value in result["results"]["bars"].items():
        if key.endswith("_ok"):
            console.print(f"{key}: {'ok' if value else 'MISSED'}", markup=False)


@click.command("reach")
@pnml_dir_option
@mcc_models_option(", ".join(DEFAULT_MODELS))
@click.option(
    "--snakes-model",
    "snakes_models",
    multiple=True,
    help="Model also built with SNAKES (repeatable) [default: Philosophers-PT-000005,"
    " SharedMemory-PT-000005].",
)
@click.option("--no-snakes", is_flag=True, help="Skip the SNAKES comparison.")
@repeat_option(3, "Timed samples per model and side.")
@click.option(
    "--min-sample-seconds",
    type=float,
    default=0.05,
    show_default=True,
    help="Shortest sample (s); short runs are averaged over as many as fit [0: one run].",
)
@format_option
def command(
    pnml_dir: Path | None,
    models: Sequence[str],
    snakes_models: Sequence[str],
    no_snakes: bool,
    repeat: int,
    min_sample_seconds: float,
    fmt: str,
) -> None:
    """States per second of the reachability graph on MCC models, and the ratio to SNAKES.

    Exits 1 when a number differs from the oracle or a bar is missed (500,000 states/s on
    Philosophers-PT-000010, SharedMemory-PT-000010 within 10 s and 4 GB, 300 x SNAKES on
    models of Philosophers-PT-000005's size or larger, 243 states).

    \b
    Example:
      smartloc bench reach --format json > reach.json
      smartloc bench reach --model ERK-PT-000010 --snakes-model ERK-PT-000001 --repeat 5
    """
    kwargs: dict[str, Any] = {"repeat": repeat, "min_sample_seconds": min_sample_seconds}
    if pnml_dir is not None:
        kwargs["pnml_dir"] = pnml_dir
    if models:
        kwargs["models"] = tuple(models)
    if no_snakes:
        kwargs["snakes_models"] = ()
    elif snakes_models:
        kwargs["snakes_models"] = tuple(snakes_models)
    try:
        options = ReachBenchOptions(**kwargs)
    except ValidationError as exc:
        first = exc.errors()[0]
        raise UserError(f"--{str(first['loc'][0]).replace('_', '-')}: {first['msg']}") from None
    result = run_reach_bench(options)
    if fmt == "json":
        emit_json(result)
    else:
        _print_table(result)
    bars = result["results"]["bars"]
    if not all(v for k, v in bars.items() if k.endswith("_ok")):
        raise SystemExit(EXIT_CHECK_FAILED)
