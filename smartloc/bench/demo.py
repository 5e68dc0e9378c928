"""``smartloc bench demo``: the simulation bars of ``smartloc demo`` over many seeds.

Runs the demo (bundled robot config and scenario unless given) for seeds ``first .. first +
seeds - 1`` and judges each run by its story (:mod:`smartloc.demo.story`). The bars (issue 6,
for 20 seeds):

- **localize** — a right absolute pose (within ``judge.tolerance_m`` of the truth) within
  ``judge.localize_within_cycles`` cycles of the start, in at least 18 of 20 seeds;
- **crowd** — zero absolute poses wrong by more than the tolerance while a crowd stands round
  the robot, over all seeds;
- **kidnap** — after a kidnapping, a right absolute pose again within
  ``judge.recover_within_cycles`` cycles, in at least 18 of 20 seeds.

Required counts scale with ``--seeds`` (18/20 of them, rounded up). The runs write nothing;
the timings are wall clock on whatever load the machine has (the envelope records it).
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any

import click

from smartloc.bench._options import demo_seed_options
from smartloc.bench._timing import result_envelope
from smartloc.cli._common import (
    EXIT_CHECK_FAILED,
    emit_json,
    err_console,
    format_option,
    out_console,
)

__all__ = ["REQUIRED_SHARE", "command", "judge_runs", "run_demo_bench"]

#: The issue's bars ask for 18 good seeds out of 20.
REQUIRED_SHARE = 18 / 20


def judge_runs(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """The three bars over per-seed results (as :func:`run_demo_bench` collects them).

    Args:
        runs: One mapping per seed with ``localized_at``, ``localize_within``,
            ``crowd_wrong_absolute``, ``kidnap_cycles`` (``None`` entries when never
            recovered) and ``recover_within``.

    Returns:
        ``{"localize": ..., "crowd": ..., "kidnap": ..., "ok": bool}``.
    """
    n = len(runs)
    need = math.ceil(REQUIRED_SHARE * n - 1e-9)
    localized = sum(
        r["localized_at"] is not None and r["localized_at"] < r["localize_within"] for r in runs
    )
    wrong = sum(r["crowd_wrong_absolute"] for r in runs)
    kidnapped = [r for r in runs if r["kidnap_cycles"]]
    recovered = sum(
        all(c is not None and c <= r["recover_within"] for c in r["kidnap_cycles"])
        for r in kidnapped
    )
    need_k = math.ceil(REQUIRED_SHARE * len(kidnapped) - 1e-9)
    bars = {
        "localize": {"seeds_ok": localized, "seeds": n, "required": need, "ok": localized >= need},
        "crowd": {"wrong_absolute_poses": wrong, "required": 0, "ok": wrong == 0},
        "kidnap": {
            "seeds_ok": recovered,
            "seeds": len(kidnapped),
            "required": need_k,
            "ok": recovered >= need_k,
        },
    }
    return {**bars, "ok": all(b["ok"] for b in bars.values())}


def run_demo_bench(
    seeds: int,
    first: int,
    config: Path | None = None,
    scenario: Path | None = None,
    on_seed: Any = None,
) -> dict[str, Any]:
    """Run the demo for each seed and judge the bars.

    Args:
        seeds: How many seeds.
        first: The first seed.
        config: Robot config (default: the bundled one).
        scenario: Scenario (default: the bundled one).
        on_seed: Called with each seed's result mapping (progress).

    Returns:
        The JSON-ready benchmark result (``results.bars.ok`` says whether every bar holds).
    """
    from smartloc.demo import prepare_demo, run_demo
    from smartloc.registry import build_registry

    registry = build_registry()
    runs: list[dict[str, Any]] = []
    t_all = time.perf_counter()
    for seed in range(first, first + seeds):
        demo = prepare_demo(config, scenario, seed=seed, registry=registry)
        t0 = time.perf_counter()
        result = run_demo(demo)
        seconds = time.perf_counter() - t0
        story = result.story
        judge = demo.scenario.judge
        row = {
            "seed": seed,
            "cycles": story.cycles,
            "seconds": round(seconds, 3),
            "localized_at": story.start.first_right_absolute,
            "localize_within": judge.localize_within_cycles,
            "crowd_obstacles_at": [c.obstacles for c in story.crowds],
            "crowd_absolute": sum(c.absolute_during for c in story.crowds),
            "crowd_wrong_absolute": sum(c.wrong_absolute_during for c in story.crowds),
            "kidnap_detected_at": [k.detected for k in story.kidnaps],
            "kidnap_cycles": [k.cycles_to_recover for k in story.kidnaps],
            "recover_within": judge.recover_within_cycles,
            "wrong_absolute": story.wrong_absolute,
            "median_absolute_error_m": story.median_absolute_error_m,
            "story_ok": story.ok,
        }
        runs.append(row)
        if on_seed is not None:
            on_seed(row)
    total = time.perf_counter() - t_all
    cycles = sum(r["cycles"] for r in runs)
    results = {
        "seeds": [r["seed"] for r in runs],
        "runs": runs,
        "bars": judge_runs(runs),
        "stories_ok": sum(r["story_ok"] for r in runs),
        "seconds": round(total, 3),
        "cycles": cycles,
        "cycles_per_s": round(cycles / total, 1) if total > 0 else None,
        "max_run_seconds": max((r["seconds"] for r in runs), default=None),
    }
    return result_envelope(
        "demo",
        results,
        params={
            "seeds": seeds,
            "first": first,
            "config": str(config) if config else "bundled",
            "scenario": str(scenario) if scenario else "bundled",
        },
        notes=[
            "bars (issue 6, 20 seeds): right absolute pose within 40 cycles in >= 18; zero"
            " absolute poses wrong by > 0.5 m during crowds; back to a right absolute pose"
            " within 60 cycles of a kidnapping in >= 18",
            "wall-clock seconds on a shared machine; see the envelope's load average",
        ],
    )


@click.command()
@demo_seed_options(
    seeds_help="How many seeds to run.",
    config_help="Robot config (default: the demo's bundled one).",
    scenario_help="Scenario file (default: the demo's bundled one).",
)
@format_option
@click.pass_context
def command(
    ctx: click.Context,
    seeds: int,
    first: int,
    config: Path | None,
    scenario: Path | None,
    fmt: str,
) -> None:
    """The demo's simulation bars over many seeds (exit 1 when a bar fails).

    \b
    Examples:
      smartloc bench demo --seeds 20 --format json > demo.json
      smartloc bench demo --seeds 3 --first 7
    """
    err = err_console()

    def progress(row: dict[str, Any]) -> None:
        if fmt == "text":
            err.print(
                f"seed {row['seed']}: localized at {row['localized_at']}, crowd wrong absolute"
                f" {row['crowd_wrong_absolute']}, kidnap recovered in {row['kidnap_cycles']}"
                f" cycles ({row['seconds']:.1f} s)"
            )

    result = run_demo_bench(seeds, first, config, scenario, on_seed=progress)
    bars = result["results"]["bars"]
    if fmt == "json":
        emit_json(result)
    else:
        console = out_console()
        for name in ("localize", "crowd", "kidnap"):
            b = bars[name]
            mark = "[green]ok[/]" if b["ok"] else "[red]FAIL[/]"
            if name == "crowd":
                text = f"{b['wrong_absolute_poses']} wrong absolute poses during crowds"
            else:
                text = f"{b['seeds_ok']} of {b['seeds']} seeds (need {b['required']})"
            console.print(f"{name}: {text} {mark}", markup=True)
        r = result["results"]
        console.print(f"{r['cycles']} cycles in {r['seconds']:.1f} s ({r['cycles_per_s']} /s)")
    if not bars["ok"]:
        ctx.exit(EXIT_CHECK_FAILED)
