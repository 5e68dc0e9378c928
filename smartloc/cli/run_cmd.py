"""``smartloc run CONFIG``: the smart-localization cycle over the config's input source."""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path
from typing import Any

import click
from rich.progress import Progress

from smartloc.cli._common import emit_json, err_console, format_option, out_console

__all__ = ["run"]

_SHOWN = 10  # messages said shown in the text summary; the JSON and the record have all


@click.command("run")
@click.argument("config", type=click.Path(path_type=Path, dir_okay=False))
@click.option("--steps", type=click.IntRange(min=1), help="Stop after N cycles.")
@click.option("--seed", type=click.IntRange(min=0), help="Override the config's seed.")
@click.option(
    "--out",
    "out_dir",
    type=click.Path(path_type=Path, file_okay=False),
    help="Write DIR/run.jsonl (one JSON line per cycle, after a header line).",
)
@click.option("--force", is_flag=True, help="Overwrite an existing DIR/run.jsonl.")
@format_option
def run(
    config: Path,
    steps: int | None,
    seed: int | None,
    out_dir: Path | None,
    force: bool,
    fmt: str,
) -> None:
    """Run the smart-localization cycle over the config's input source.

    Each cycle: localizers predict, update (unless the marking says update: skip), monitors
    raise events, the net dispatches them and closes, behaviours carry out the marking's
    actions, and the pose is published from the source the marking names. A failing plugin
    raises LocalizerFault / MonitorFault and the run goes on. With --out every cycle is
    written to DIR/run.jsonl; check it against a net with `smartloc conform`.

    \b
    Examples:
      smartloc run configs/scripted_paper.yaml --out runs/paper --force
      smartloc run configs/intel_hough.yaml --steps 100 --seed 3 --format json
    """
    from smartloc.registry import build_registry
    from smartloc.runtime import RunWriter, load_config, prepare_run

    registry = build_registry()
    loaded = load_config(config, registry)
    err = err_console()
    for warning in loaded.warnings:
        if fmt == "text":
            err.print(f"[yellow]warning:[/] {warning}", markup=True)
    runtime, source = prepare_run(loaded, registry, seed=seed)
    writer = RunWriter(out_dir / "run.jsonl", overwrite=force) if out_dir is not None else None
    events: Counter[str] = Counter()
    sources: Counter[str] = Counter()
    last: dict[str, Any] = {}
    faults: list[dict[str, Any]] = []
    said: list[dict[str, Any]] = []

    def tally(record: Any) -> None:
        events.update(record.events)
        sources[record.pose_source] += 1
        faults.extend({"cycle": record.cycle, **f} for f in record.faults)
        said.extend({"cycle": record.cycle, "text": text} for text in record.said)
        last["record"] = record

    try:
        if fmt == "text":
            # no bar, and no blank line left behind, when standard error is not a terminal
            with Progress(console=err, transient=True, disable=not err.is_terminal) as progress:
                task = progress.add_task("cycles", total=steps)

                def on_cycle(record: Any) -> None:
                    tally(record)
                    progress.advance(task)

                result = runtime.run(source, steps=steps, writer=writer, on_cycle=on_cycle)
        else:
            result = runtime.run(source, steps=steps, writer=writer, on_cycle=tally)
    finally:
        if writer is not None:
            writer.close()
    final = last.get("record")
    summary = {
        "config": str(config),
        "net": str(loaded.net_path),
        "seed": runtime.seed,
        "cycles": result.cycles,
        "seconds": round(result.seconds, 6),
        "events": dict(events),
        "pose_sources": dict(sources),
        "faults": faults,
        "said": said,
        "final_marking": result.marking,
        "final_pose": None if final is None else final.pose,
        "record": None if writer is None else str(writer.path),
        "warnings": list(loaded.warnings),
    }
    if fmt == "json":
        emit_json(summary)
        return
    console = out_console()
    console.print(
        f"{result.cycles} cycles of {config} in {result.seconds:.3f} s (seed {runtime.seed})"
    )
    console.print("events: " + (json.dumps(dict(events)) if events else "none"))
    console.print("published pose from: " + json.dumps(dict(sources)))
    console.print("final marking: " + ", ".join(f"{p}" for p in result.marking))
    if final is not None and final.pose is not None:
        x, y, th = final.pose
        console.print(f"final pose: x={x:.3f} m, y={y:.3f} m, theta={th:.4f} rad")
    for s in said[:_SHOWN]:
        console.print(f"said at cycle {s['cycle']}: {s['text']}", markup=False, highlight=False)
    if len(said) > _SHOWN:
        console.print(f"... and {len(said) - _SHOWN} more messages said (see the run record)")
    for f in faults[:10]:
        console.print(
            f"[red]fault[/] cycle {f['cycle']}: {f['kind']} {f['part']} (plugin {f['plugin']})"
            f" in {f['stage']}: {f['error']}" + (f" (at {f['where']})" if f.get("where") else ""),
            markup=True,
        )
    if len(faults) > 10:
        console.print(f"... and {len(faults) - 10} more faults (see the run record)")
    if writer is not None:
        console.print(f"record: {writer.path}")
