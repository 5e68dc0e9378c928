"""``smartloc schema``: print or write the JSON Schema of net files."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from smartloc.cli._common import emit_json, err_console, format_option

__all__ = ["schema"]


@click.command("schema")
@click.option(
    "-o",
    "--output",
    type=click.Path(path_type=Path, dir_okay=False),
    default=None,
    help="Write the schema to this file instead of standard output.",
)
@format_option
def schema(output: Path | None, fmt: str) -> None:
    """Print the JSON Schema of net files (for editors and CI).

    The schema is generated from the net model: both arc forms, every key with its type,
    default and unit. Point an editor at it with a first line
    ``# yaml-language-server: $schema=../docs/net.schema.json`` in the net file.

    \b
    Examples:
      smartloc schema                      # print it
      smartloc schema -o docs/net.schema.json
      smartloc schema -o net.schema.json --format json   # report what was written
    """
    from smartloc.net.io import write_text_atomic
    from smartloc.net.schema import net_json_schema_text

    text = net_json_schema_text()
    if output is None:
        sys.stdout.write(text)
        return
    write_text_atomic(output, text)
    if fmt == "json":
        emit_json({"file": str(output), "bytes": len(text.encode("utf-8"))})
    else:
        err_console().print(f"wrote {output}", markup=False)
