"""``smartloc bench engine``: one dispatch+closure cycle of the smart-localization net.

The workload is a realistic run: a seeded sequence of cycles in which localization succeeds
or fails and crowds come and go in episodes (each cycle carries one of LocSucc/NotLocSucc and
one of Obstacles/NotObstacles, as the monitors raise them; now and then a LocalizerFault).
Most cycles change nothing, as on a robot; the cycles that do fire transitions are also
reported on their own.

The same cycles are executed by SNAKES, the reference library, with the same semantics
(candidates tried in the engine's order, enabledness asked of SNAKES, SNAKES firing), and
the benchmark checks that both fire the same transitions and reach the same markings before
it reports the speed ratio. Target: a median cycle of at most 20 µs, at least 50 times
faster than SNAKES.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import click
import numpy as np

from smartloc.bench._options import repeat_option, seed_option
from smartloc.bench._timing import TimingStats, result_envelope, stats_from_samples
from smartloc.cli._common import emit_json, format_option, out_console
from smartloc.net.compiled import CompiledNet, compile_net
from smartloc.net.engine import Marking, run_cycle, start
from smartloc.net.snakes_bridge import snakes_marking, to_snakes

__all__ = ["command", "event_sequence", "run_benchmark"]

#: Target median of one cycle (µs) and the speed-up over SNAKES it should reach.
TARGET_CYCLE_US = 20.0
TARGET_RATIO = 50.0


def event_sequence(
    rng: np.random.Generator,
    n_cycles: int,
    *,
    switch_probability: float = 0.05,
    fault_probability: float = 0.005,
) -> list[list[str]]:
    """A run of monitor events: localization and crowd states that persist for a while.

    Args:
        rng: Random generator (the sequence replays exactly for a given seed).
        n_cycles: Number of cycles.
        switch_probability: Per cycle, chance that localization (and, independently, the
            crowd state) flips.
        fault_probability: Per cycle, chance of a LocalizerFault instead of the
            localization event.

    Returns:
        One event list per cycle.
    """
    localized = False
    crowded = False
    cycles: list[list[str]] = []
    for _ in range(n_cycles):
        if rng.random() < switch_probability:
            localized = not localized
        if rng.random() < switch_probability:
            crowded = not crowded
        loc = "LocSucc" if localized else "NotLocSucc"
        if rng.random() < fault_probability:
            loc = "LocalizerFault"
            localized = False
        cycles.append([loc, "Obstacles" if crowded else "NotObstacles"])
    return cycles


def _snakes_cycle(
    cnet: CompiledNet, pn: Any, transitions: Sequence[Any], events: Sequence[str], bound: int
) -> list[int]:
    """Dispatch + closure executed by SNAKES (same candidate order as the engine)."""
    from smartloc.net._snakes_compat import snakes_nets

    empty = snakes_nets().Substitution()
    fired: list[int] = []
    for event in events:
        for t in cnet.by_event.get(event, ()):
            tr = transitions[t]
            if tr.modes():
                tr.fire(empty)
                fired.append(t)
        for _ in range(bound):
            for t in cnet.immediate_order:
                tr = transitions[t]
                if tr.modes():
                    tr.fire(empty)
                    fired.append(t)
                    break
            else:
                break
    return fired


def _stats(samples_ns: Sequence[int]) -> TimingStats:
    return stats_from_samples([s * 1e-9 for s in samples_ns])


def run_benchmark(
    *, repeat: int = 20, snakes_repeat: int = 2, cycles: int = 500, seed: int = 0
) -> dict[str, Any]:
    """Time the engine and SNAKES on the same cycles of the shipped net.

    Args:
        repeat: Passes over the cycle sequence for the engine (each cycle timed alone).
        snakes_repeat: Passes for SNAKES (slow; a few are enough).
        cycles: Cycles in the sequence.
        seed: Seed of the event sequence.

    Returns:
        The result envelope; ``results`` holds ``engine``, ``engine_busy`` (cycles that fire
        something), ``snakes``, ``snakes_busy``, ``speedup`` and the targets.

    Raises:
        RuntimeError: SNAKES and the engine disagree (a bug, never expected).
    """
    from smartloc.net.io import load_net
    from smartloc.resources import find_bundled_net

    path = find_bundled_net("smart_localization")
    if path is None:  # pragma: no cover - shipped with the package
        raise RuntimeError("the shipped net smart_localization is missing")
    net = load_net(path)
    cnet = compile_net(net)
    seq = event_sequence(np.random.default_rng(seed), cycles)
    m0 = start(cnet).marking

    # reference trace of the engine
    trace: list[tuple[tuple[str, ...], Marking]] = []
    m = m0
    for events in seq:
        step = run_cycle(cnet, m, events)
        m = step.marking
        trace.append((step.fired, m))
    busy = [i for i, (fired, _) in enumerate(trace) if fired]

    clock = time.perf_counter_ns

    def time_engine(memo: bool) -> list[int]:
        cnet.cycle_memo.clear()
        samples: list[int] = []
        for r in range(repeat + 1):  # the first pass warms up (and fills the memo): dropped
            m = m0
            for events in seq:
                t0 = clock()
                m = run_cycle(cnet, m, events, memo=memo).marking
                if r:
                    samples.append(clock() - t0)
        return samples

    engine_ns = time_engine(memo=True)
    cold_ns = time_engine(memo=False)

    pn = to_snakes(net)
    transitions = [pn.transition(t) for t in cnet.transitions]
    snakes_start = pn.get_marking()
    _snakes_cycle(cnet, pn, transitions, [], 1000)  # start-up closure (nothing fires)
    snakes_ns: list[int] = []
    for _ in range(snakes_repeat):
        pn.set_marking(snakes_start)
        for i, events in enumerate(seq):
            t0 = clock()
            fired = _snakes_cycle(cnet, pn, transitions, events, 1000)
            snakes_ns.append(clock() - t0)
            names = tuple(cnet.transitions[t] for t in fired)
            if names != trace[i][0] or snakes_marking(pn, cnet.places) != trace[i][1]:
                raise RuntimeError(
                    f"SNAKES and the engine disagree at cycle {i + 1} ({', '.join(events)}):"
                    f" SNAKES fired {names}, the engine {trace[i][0]}"
                )

    n = len(seq)

    def busy_only(samples: list[int], passes: int) -> list[int]:
        return [samples[r * n + i] for r in range(passes) for i in busy]

    engine = _stats(engine_ns)
    cold = _stats(cold_ns)
    snakes = _stats(snakes_ns)
    engine_busy = _stats(busy_only(engine_ns, repeat))
    cold_busy = _stats(busy_only(cold_ns, repeat))
    snakes_busy = _stats(busy_only(snakes_ns, snakes_repeat))
    results = {
        "engine": engine.to_dict(),
        "engine_busy": engine_busy.to_dict(),
        "engine_cold": cold.to_dict(),
        "engine_cold_busy": cold_busy.to_dict(),
        "snakes": snakes.to_dict(),
        "snakes_busy": snakes_busy.to_dict(),
        "speedup_median": round(snakes.median_us / engine.median_us, 1),
        "speedup_busy_median": round(snakes_busy.median_us / engine_busy.median_us, 1),
        "speedup_mean": round(snakes.mean_us / engine.mean_us, 1),
        "speedup_cold_median": round(snakes.median_us / cold.median_us, 1),
        "speedup_cold_busy_median": round(snakes_busy.median_us / cold_busy.median_us, 1),
        "cycles": n,
        "busy_cycles": len(busy),
        "transitions_fired": sum(len(f) for f, _ in trace),
        "target_cycle_us": TARGET_CYCLE_US,
        "target_speedup": TARGET_RATIO,
        "meets_cycle_target": cold.median_us <= TARGET_CYCLE_US,
        "meets_speedup_target": snakes.median_us / engine.median_us >= TARGET_RATIO,
    }
    return result_envelope(
        "engine",
        results,
        params={
            "net": "smart_localization",
            "repeat": repeat,
            "snakes_repeat": snakes_repeat,
            "cycles": cycles,
            "seed": seed,
        },
        notes=[
            "one sample = one run_cycle call (dispatch of each event + closure), timed"
            " alone with perf_counter_ns",
            "busy = cycles that fire at least one transition",
            "engine = run_cycle as the runtime calls it (memo of cycles seen before);"
            " engine_cold = run_cycle(memo=False), every cycle computed",
            "the cycle target (<= 20 us) is judged on engine_cold, the speed-up target on engine",
            "SNAKES executes the same dispatch+closure through Transition.modes()/fire();"
            " fired transitions and markings are checked equal to the engine's",
        ],
    )


@click.command("engine")
@repeat_option(20, "Passes over the cycle sequence for the engine.")
@click.option(
    "--snakes-repeat",
    type=click.IntRange(min=1),
    default=2,
    show_default=True,
    help="Passes for SNAKES (it is slow).",
)
@click.option(
    "--cycles",
    type=click.IntRange(min=1),
    default=500,
    show_default=True,
    help="Cycles in the event sequence.",
)
@seed_option("Event sequence seed.")
@format_option
def command(repeat: int, snakes_repeat: int, cycles: int, seed: int, fmt: str) -> None:
    """Time one dispatch+closure cycle of the smart-localization net, engine vs SNAKES.

    The cycles come from a seeded, realistic run (localization and crowd episodes); SNAKES
    executes the same cycles and must fire the same transitions. Reports the median and 95th
    percentile µs per cycle, for all cycles and for the cycles that fire something, and the
    speed-up over SNAKES (targets: median <= 20 µs, speed-up >= 50).

    \b
    Examples:
      smartloc bench engine
      smartloc bench engine --format json > engine.json
      smartloc bench engine --repeat 5 --cycles 100
    """
    result = run_benchmark(repeat=repeat, snakes_repeat=snakes_repeat, cycles=cycles, seed=seed)
    if fmt == "json":
        emit_json(result)
        return
    from rich.table import Table

    r = result["results"]
    table = Table(title="bench engine — smart_localization, µs per cycle", title_justify="left")
    for col in ("", "median", "p95", "mean", "samples"):
        table.add_column(col, justify="right" if col else "left")
    for key, label in (
        ("engine", "engine, all cycles"),
        ("engine_busy", "engine, cycles that fire"),
        ("engine_cold", "engine without memo, all cycles"),
        ("engine_cold_busy", "engine without memo, cycles that fire"),
        ("snakes", "SNAKES, all cycles"),
        ("snakes_busy", "SNAKES, cycles that fire"),
    ):
        s = r[key]
        table.add_row(
            label,
            f"{s['median_us']:.2f}",
            f"{s['p95_us']:.2f}",
            f"{s['mean_us']:.2f}",
            str(s["repeat"]),
        )
    console = out_console()
    console.print(table)
    ok = "[green]met[/]" if r["meets_cycle_target"] else "[red]missed[/]"
    ok2 = "[green]met[/]" if r["meets_speedup_target"] else "[red]missed[/]"
    console.print(
        f"speed-up over SNAKES (median): {r['speedup_median']}x, {r['speedup_busy_median']}x"
        f" on cycles that fire; without memo {r['speedup_cold_median']}x,"
        f" {r['speedup_cold_busy_median']}x"
    )
    console.print(
        f"targets: cycle without memo <= {TARGET_CYCLE_US:g} µs {ok},"
        f" speed-up >= {TARGET_RATIO:g}x {ok2}"
    )
    m = result["machine"]
    console.print(
        f"{r['cycles']} cycles ({r['busy_cycles']} fire, {r['transitions_fired']} firings),"
        f" {m['cpu']}, load {m['load_average']}",
        markup=False,
        style="dim",
    )
