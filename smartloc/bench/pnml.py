"""``smartloc bench pnml``: reading and writing the Model Checking Contest models.

For every model in ``../shared/data/pnml/<Model>/model.pnml`` the benchmark times

- ``read``: :func:`smartloc.net.pnml.read_pnml`, the whole reader: safe XML parse with line
  numbers, the net, and the semantic checks;
- ``xml_floor``: a bare ``defusedxml.ElementTree`` parse of the same bytes, the floor any safe
  reader pays (no line numbers, no net);
- ``write``: :func:`smartloc.net.pnml.dump_pnml` of the net read;

and checks that the written file reads back to an equal net. Bar (a guessed user expectation,
[G]): reading the largest model (SharedMemory-PT-000010, 171 KiB) takes at most 200 ms median.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import click
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from smartloc.bench._options import (
    default_pnml_dir,
    mcc_models_option,
    pnml_dir_option,
    repeat_option,
)
from smartloc.bench._timing import measure, result_envelope
from smartloc.cli._common import EXIT_CHECK_FAILED, emit_json, format_option, out_console
from smartloc.errors import UserError

__all__ = ["BAR_LARGEST_READ_MS", "PnmlBenchOptions", "command", "run_pnml_bench"]

#: Median time to read the largest model, at most (ms).
BAR_LARGEST_READ_MS = 200.0


class PnmlBenchOptions(BaseModel):
    """What ``smartloc bench pnml`` measures."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    pnml_dir: Path = Field(
        default_factory=default_pnml_dir, description="Folder of MCC models (`<Model>/model.pnml`)."
    )
    models: tuple[str, ...] = Field((), description="Models to time; empty means all of them.")
    repeat: int = Field(5, ge=1, description="Timed samples per model and operation (count).")


def _time_model(path: Path, repeat: int) -> dict[str, Any]:
    from defusedxml import ElementTree as DefusedET

    from smartloc.net.pnml import dump_pnml, parse_pnml, read_pnml

    data = path.read_bytes()
    doc = read_pnml(path)
    net = doc.net
    text = dump_pnml(net)
    round_trip_ok = parse_pnml(text.encode("utf-8"), f"{path}-rewritten").net == net
    read = measure(lambda: read_pnml(path), repeat=repeat)
    floor = measure(lambda: DefusedET.fromstring(data), repeat=repeat)
    write = measure(lambda: dump_pnml(net), repeat=repeat)
    size_kib = len(data) / 1024
    return {
        "size_kib": round(size_kib, 1),
        "places": len(net.places),
        "transitions": len(net.transitions),
        "arcs": sum(len(t.inputs) + len(t.outputs) for t in net.transitions),
        "read": read.to_dict(),
        "xml_floor": floor.to_dict(),
        "write": write.to_dict(),
        "read_mib_per_s": round(size_kib / 1024 / (read.median_us * 1e-6), 2),
        "read_over_floor": round(read.median_us / floor.median_us, 2),
        "round_trip_ok": round_trip_ok,
    }


def run_pnml_bench(options: PnmlBenchOptions) -> dict[str, Any]:
    """Time reading and writing of the MCC models.

    Args:
        options: Folder, models and repeat count.

    Returns:
        The result envelope; ``results`` has ``models`` (per-model figures), totals and
        ``bars``.

    Raises:
        UserError: The folder or a named model is missing.
    """
    if not options.pnml_dir.is_dir():
        raise UserError(
            f"{options.pnml_dir}: no such folder of MCC models; pass --pnml-dir"
            " (the shared data lives in ../shared/data/pnml beside the checkout)"
        )
    names = options.models or tuple(
        sorted(p.parent.name for p in options.pnml_dir.glob("*/model.pnml"))
    )
    if not names:
        raise UserError(
            f"{options.pnml_dir}: no */model.pnml under this folder, so there is nothing to time;"
            " pass --pnml-dir with the MCC models (../shared/data/pnml)"
        )
    models: dict[str, Any] = {}
    for name in names:
        path = options.pnml_dir / name / "model.pnml"
        if not path.is_file():
            raise UserError(f"{path}: no such model file; check --model {name}")
        models[name] = _time_model(path, options.repeat)
    largest = max(models, key=lambda m: models[m]["size_kib"]) if models else None
    largest_ms = models[largest]["read"]["median_us"] / 1000 if largest else 0.0
    results: dict[str, Any] = {
        "models": models,
        "total_read_ms": round(sum(m["read"]["median_us"] for m in models.values()) / 1000, 2),
        "total_write_ms": round(sum(m["write"]["median_us"] for m in models.values()) / 1000, 2),
        "largest_model": largest,
        "bars": {
            "largest_read_ms": round(largest_ms, 2),
            "largest_read_ms_bar": BAR_LARGEST_READ_MS,
            "largest_read_ok": largest_ms <= BAR_LARGEST_READ_MS,
            "round_trips_ok": all(m["round_trip_ok"] for m in models.values()),
        },
    }
    return result_envelope(
        "pnml",
        results,
        params={"pnml_dir": str(options.pnml_dir), "models": list(names), "repeat": options.repeat},
        notes=[
            "read = read_pnml (safe parse with line numbers + net + check_net);"
            " xml_floor = bare defusedxml.ElementTree parse of the same bytes;"
            " write = dump_pnml; times per call, single process",
            "figures measured on a shared machine are upper bounds",
        ],
    )


def _print_table(result: dict[str, Any]) -> None:
    from rich.table import Table

    r = result["results"]
    table = Table(title="bench pnml — MCC models, median ms per call", title_justify="left")
    for col in ("model", "KiB", "P", "T", "arcs", "read", "xml floor", "write", "MiB/s"):
        table.add_column(col, justify="left" if col == "model" else "right")
    for name, m in r["models"].items():
        table.add_row(
            name,
            f"{m['size_kib']:.0f}",
            str(m["places"]),
            str(m["transitions"]),
            str(m["arcs"]),
            f"{m['read']['median_us'] / 1000:.2f}",
            f"{m['xml_floor']['median_us'] / 1000:.2f}",
            f"{m['write']['median_us'] / 1000:.2f}",
            f"{m['read_mib_per_s']:.2f}",
        )
    console = out_console()
    console.print(table)
    bars = r["bars"]
    ok = "[green]met[/]" if bars["largest_read_ok"] else "[red]missed[/]"
    rt = "[green]all equal[/]" if bars["round_trips_ok"] else "[red]a model changed[/]"
    console.print(
        f"all models: read {r['total_read_ms']} ms, write {r['total_write_ms']} ms;"
        f" largest ({r['largest_model']}) read {bars['largest_read_ms']} ms, bar"
        f" <= {BAR_LARGEST_READ_MS:g} ms {ok}; write -> read round trips: {rt}"
    )
    m = result["machine"]
    console.print(f"{m['cpu']}, load {m['load_average']}", markup=False, style="dim")


@click.command("pnml")
@pnml_dir_option
@mcc_models_option("all")
@repeat_option(5, "Samples per operation.")
@format_option
def command(pnml_dir: Path | None, models: Sequence[str], repeat: int, fmt: str) -> None:
    """Time reading and writing the MCC models (exit 1 when a bar fails or a round trip differs).

    \b
    Examples:
      smartloc bench pnml
      smartloc bench pnml --model SharedMemory-PT-000010 --repeat 20 --format json
    """
    kwargs: dict[str, Any] = {"repeat": repeat, "models": tuple(models)}
    if pnml_dir is not None:
        kwargs["pnml_dir"] = pnml_dir
    try:
        options = PnmlBenchOptions(**kwargs)
    except ValidationError as exc:
        first = exc.errors()[0]
        raise UserError(f"--{str(first['loc'][0]).replace('_', '-')}: {first['msg']}") from None
    result = run_pnml_bench(options)
    if fmt == "json":
        emit_json(result)
    else:
        _print_table(result)
    bars = result["results"]["bars"]
    if not (bars["largest_read_ok"] and bars["round_trips_ok"]):
        raise SystemExit(EXIT_CHECK_FAILED)
