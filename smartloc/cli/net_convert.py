"""``smartloc net convert IN OUT``: YAML <-> PNML (and PIPE/Jarp PNML -> standard PNML)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import click

from smartloc.cli._common import emit_json, err_console, format_option, out_console
from smartloc.errors import Diagnostic, NetFileError, OutputFileError
from smartloc.net.model import Net

__all__ = ["convert", "schema_header_path"]

_FORMATS = {".yaml": "yaml", ".yml": "yaml", ".pnml": "pnml", ".xml": "pnml"}


def _format_of(path: Path, role: str) -> str:
    fmt = _FORMATS.get(path.suffix.lower())
    if fmt is None:
        raise NetFileError.single(
            f"cannot tell the {role} format from the suffix {path.suffix or '(none)'!r}",
            file=str(path),
            hint="name it *.yaml / *.yml (YAML) or *.pnml / *.xml (PNML)",
        )
    return fmt


def _read(
    path: Path, fmt: str, closure_checks: bool, net_id: str | None
) -> tuple[Net, tuple[str, str] | None, list[Diagnostic]]:
    """The net, the PNML dialect read as (key, readable name) or None, and the warnings."""
    if fmt == "yaml":
        from smartloc.net.yaml_io import load_net_yaml

        return load_net_yaml(path, closure_checks=closure_checks), None, []
    from smartloc.net.pnml import read_pnml

    doc = read_pnml(path, closure_checks=closure_checks, net_id=net_id)
    net = doc.net if doc.net.name else doc.net.model_copy(update={"name": path.stem})
    return net, (doc.dialect, doc.dialect_name), list(doc.warnings)


def schema_header_path(target: Path) -> str | None:
    """The editor header's path to the net JSON Schema, relative to the YAML file written.

    A ``net.schema.json`` beside the target, else the ``docs/net.schema.json`` of the nearest
    folder above it that has one (a smartloc checkout); ``None`` (no header) when there is
    neither, rather than a path that points nowhere.
    """
    folder = target.resolve().parent
    if (folder / "net.schema.json").is_file():
        return "net.schema.json"
    for above in (folder, *folder.parents):
        schema = above / "docs" / "net.schema.json"
        if schema.is_file():
            return Path(os.path.relpath(schema, folder)).as_posix()
    return None


def _render(net: Net, fmt: str, dialect: str, target: Path) -> str:
    if fmt == "yaml":
        from smartloc.net.yaml_io import dump_net_yaml

        return dump_net_yaml(net, schema=schema_header_path(target))
    from smartloc.net.pnml import dump_pnml

    try:
        return dump_pnml(net, dialect="pipe" if dialect == "pipe" else "pnml-ptnet")
    except ValueError as exc:
        raise OutputFileError(f"cannot write the net as PNML: {exc}") from None


def _write(target: Path, text: str) -> None:
    """Write atomically (temporary file + rename) so a failure never leaves half a file."""
    tmp = target.with_name(f".{target.name}.smartloc-tmp")
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, target)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise OutputFileError(f"{target}: cannot write the file: {exc.strerror}") from None


@click.command("convert")
@click.argument("source", type=click.Path(path_type=Path, dir_okay=False))
@click.argument("target", type=click.Path(path_type=Path, dir_okay=False))
@click.option("--force", is_flag=True, help="Overwrite TARGET if it exists.")
@click.option(
    "--plain-pt",
    is_flag=True,
    help="Skip the closure checks (for plain P/T nets from other tools whose unlabelled"
    " transitions are not meant as immediate).",
)
@click.option(
    "--dialect",
    "write_dialect",
    type=click.Choice(["pnml-ptnet", "pipe"]),
    default="pnml-ptnet",
    show_default=True,
    help="PNML flavour to write: the standard grammar with smartloc extensions (lossless),"
    " or PIPE's dialect (a P/T view for the PIPE editor; events, actions and properties are"
    " dropped and listed).",
)
@click.option(
    "--net-id", default=None, help="Which <net> to read from a PNML file holding several."
)
@format_option
def convert(
    source: Path,
    target: Path,
    force: bool,
    plain_pt: bool,
    write_dialect: str,
    net_id: str | None,
    fmt: str,
) -> None:
    """Convert a net file between YAML and PNML, chosen by the file suffixes.

    PNML input may be standard PNML, PIPE or Jarp; the dialect read is reported. PNML output
    is the standard P/T grammar with smartloc's toolspecific extensions. TARGET is never
    overwritten unless --force is given.

    \b
    Examples:
      smartloc net convert nets/smart_localization.yaml nets/smart_localization.pnml --force
      smartloc net convert philosophers_pipe.xml philosophers.yaml
      smartloc net convert model.pnml model.yaml --plain-pt --format json
      smartloc net convert nets/smart_localization.yaml sl_pipe.xml --dialect pipe
    """
    source_fmt = _format_of(source, "input")
    target_fmt = _format_of(target, "output")
    if write_dialect == "pipe" and target_fmt != "pnml":
        raise click.UsageError("--dialect pipe needs a PNML target (*.pnml or *.xml)")
    if target.exists() and not force:
        raise OutputFileError(
            f"{target} exists; not overwritten (nothing was written). Use --force to replace"
            " it, or choose another name"
        )
    if target.exists() and target.is_dir():
        raise OutputFileError(f"{target} is a folder; give a file name")
    if net_id is not None and source_fmt != "pnml":
        raise click.UsageError("--net-id applies to PNML input only")
    net, dialect, warnings = _read(source, source_fmt, not plain_pt, net_id)
    text = _render(net, target_fmt, write_dialect, target)
    losses: list[str] = []
    if write_dialect == "pipe":
        from smartloc.net.pnml import pipe_losses

        losses = pipe_losses(net)
    if not target.parent.is_dir():
        raise OutputFileError(f"{target}: the folder {target.parent} does not exist")
    _write(target, text)

    n_arcs = sum(1 for t in net.transitions for _ in t.arcs())
    summary: dict[str, Any] = {
        "source": str(source),
        "source_format": source_fmt,
        "dialect": dialect[0] if dialect else None,
        "target": str(target),
        "target_format": target_fmt,
        "target_dialect": write_dialect if target_fmt == "pnml" else None,
        "dropped": losses,
        "net": net.name,
        "places": len(net.places),
        "transitions": len(net.transitions),
        "arcs": n_arcs,
        "events": list(net.events),
        "warnings": [w.to_dict() for w in warnings],
    }
    if fmt == "json":
        emit_json(summary)
        return
    console = out_console()
    written_as = f"pnml, dialect {write_dialect}" if target_fmt == "pnml" else "yaml"
    read_as = f" as {dialect[1]} (dialect {dialect[0]})" if dialect else ""
    console.print(f"read {source}{read_as}", markup=False)
    console.print(
        f"wrote {target} ({written_as}): net {net.name!r}, {len(net.places)} places,"
        f" {len(net.transitions)} transitions, {n_arcs} arcs",
        markup=False,
    )
    notes = err_console()
    for loss in losses:
        notes.print(f"note: PIPE export: {loss}", markup=False)
    for w in warnings:
        if w.message.startswith("read as "):
            continue
        notes.print(f"note: {w.format()}", markup=False)
