"""``smartloc lem cache ...``: where the LEM set cache is, what it holds, clearing and pruning."""

from __future__ import annotations

import datetime as dt
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import click
from rich.table import Table

from smartloc.cli._common import emit_json, format_option, out_console

if TYPE_CHECKING:
    from smartloc_lem.cache import CacheEntry

__all__ = ["lem_cache"]

F = TypeVar("F", bound=Callable[..., Any])

_MB = 1_000_000


def _dir_option(func: F) -> F:
    """Add ``--dir DIR`` (stored as ``folder``): the cache folder instead of the default one."""
    return click.option(
        "--dir",
        "folder",
        type=click.Path(file_okay=False, path_type=Path),
        default=None,
        help="The cache folder (e.g. a lem localizer's cache_dir); default: "
        "$SMARTLOC_CACHE_DIR/lemsets, else $XDG_CACHE_HOME/smartloc/lemsets, else "
        "~/.cache/smartloc/lemsets.",
    )(func)


def _folder(folder: Path | None) -> tuple[Path, str]:
    """The folder to work on and which rule chose it."""
    from smartloc_lem.cache import default_cache_dir, default_cache_dir_origin

    if folder is not None:
        return folder.expanduser().absolute(), "--dir"
    return default_cache_dir(), default_cache_dir_origin()


def _age(seconds: float) -> str:
    if seconds < 90:
        return f"{max(seconds, 0):.0f} s"
    if seconds < 90 * 60:
        return f"{seconds / 60:.0f} min"
    if seconds < 36 * 3600:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / 86400:.1f} days"


def _files(n: int) -> str:
    return f"{n} file" if n == 1 else f"{n} files"


def _iso(timestamp: float) -> str:
    return dt.datetime.fromtimestamp(timestamp, dt.UTC).isoformat(timespec="seconds")


def _entry_json(entry: CacheEntry, now: float) -> dict[str, Any]:
    return {
        "file": entry.path.name,
        "world": entry.world,
        "seed": entry.seed,
        "subdivisions": entry.subdivisions,
        "bytes": entry.size_bytes,
        "modified": _iso(entry.modified),
        "age_days": round((now - entry.modified) / 86400, 4),
        "status": entry.status,
    }


def _other_files(folder: Path, entries: tuple[CacheEntry, ...]) -> int:
    """How many files in ``folder`` are not the cache's."""
    if not folder.is_dir():
        return 0
    ours = {e.path.name for e in entries}
    return sum(1 for f in folder.iterdir() if f.name not in ours)


@click.group("cache")
def lem_cache() -> None:
    """The LEM set cache: where it is, what it holds, clear and prune it (docs/lem.md).

    Built LEM sets (office_floor's: 15 MB) are kept so a config with a lem localizer on a
    world starts without building; nothing is deleted automatically.

    \b
    Examples:
      smartloc lem cache path
      smartloc lem cache list --format json
      smartloc lem cache prune --max-size 100 --older-than 30
      smartloc lem cache clear
    """


@lem_cache.command("path")
@_dir_option
@format_option
def path_cmd(folder: Path | None, fmt: str) -> None:
    """Show the cache folder, which rule chose it and whether it exists.

    \b
    Examples:
      smartloc lem cache path
      SMARTLOC_CACHE_DIR=runs/cache smartloc lem cache path --format json
    """
    where, origin = _folder(folder)
    info = {"folder": str(where), "chosen_by": origin, "exists": where.is_dir()}
    if fmt == "json":
        emit_json(info)
        return
    state = "" if where.is_dir() else " (does not exist yet: nothing cached)"
    out_console().print(f"{where}{state}\n  chosen by {origin}", markup=False)


@lem_cache.command("list")
@_dir_option
@format_option
def list_cmd(folder: Path | None, fmt: str) -> None:
    """List the cached LEM sets: world, seed, size and when last used, newest first.

    A status other than ok: 'partial' (a build being written, or left by a killed writer),
    'unreadable' (damaged; rebuilt when next used), 'other-format' (written by a smartloc with
    another LEM set file format; never read by this one). Files in the folder that are not
    the cache's are counted, never touched.

    \b
    Examples:
      smartloc lem cache list
      smartloc lem cache list --dir configs/.lemsets --format json
    """
    from smartloc_lem.cache import list_cache

    where, origin = _folder(folder)
    entries = list_cache(where)
    now = time.time()
    total = sum(e.size_bytes for e in entries)
    others = _other_files(where, entries)
    if fmt == "json":
        emit_json(
            {
                "folder": str(where),
                "chosen_by": origin,
                "exists": where.is_dir(),
                "entries": [_entry_json(e, now) for e in entries],
                "total_bytes": total,
                "other_files": others,
            }
        )
        return
    console = out_console()
    if not entries:
        state = "is empty" if where.is_dir() else "does not exist yet"
        console.print(f"no cached LEM sets: {where} {state}", markup=False)
    else:
        table = Table(box=None, pad_edge=False)
        for column in ("world", "seed", "subdivisions", "MB", "last used", "status", "key"):
            table.add_column(column, justify="right" if column in ("seed", "MB") else "left")
        for e in entries:
            table.add_row(
                e.world,
                str(e.seed),
                "" if e.subdivisions is None else str(e.subdivisions),
                f"{e.size_bytes / _MB:.1f}",
                f"{_age(now - e.modified)} ago",
                e.status,
                e.key[:12],
            )
        console.print(table)
        console.print(
            f"{_files(len(entries))}, {total / _MB:.1f} MB in {where} (chosen by {origin})",
            markup=False,
        )
    if others:
        console.print(f"{_files(others)} in the folder not the cache's (left alone)")


def _report_removed(
    fmt: str,
    where: Path,
    removed: list[tuple[CacheEntry, str | None]],
    kept: tuple[CacheEntry, ...] | None,
    dry_run: bool,
) -> None:
    freed = sum(e.size_bytes for e, _ in removed)
    now = time.time()
    if fmt == "json":
        emit_json(
            {
                "folder": str(where),
                "dry_run": dry_run,
                "removed": [
                    {**_entry_json(e, now), **({} if why is None else {"reason": why})}
                    for e, why in removed
                ],
                "freed_bytes": freed,
                **({} if kept is None else {"kept": [_entry_json(e, now) for e in kept]}),
                **({} if kept is None else {"kept_bytes": sum(e.size_bytes for e in kept)}),
            }
        )
        return
    console = out_console()
    verb = "would delete" if dry_run else "deleted"
    for entry, why in removed:
        because = "" if why is None else f": {why}"
        console.print(
            f"{verb} {entry.path.name} ({entry.size_bytes / _MB:.1f} MB, "
            f"last used {_age(now - entry.modified)} ago{because})",
            markup=False,
        )
    left = ""
    if kept is not None:
        kept_mb = sum(e.size_bytes for e in kept) / _MB
        left = f"; {_files(len(kept))} ({kept_mb:.1f} MB) kept"
    console.print(
        f"{verb} {_files(len(removed))} ({freed / _MB:.1f} MB) in {where}{left}", markup=False
    )


@lem_cache.command("clear")
@_dir_option
@click.option("--dry-run", is_flag=True, help="Only say what would be deleted.")
@format_option
def clear_cmd(folder: Path | None, dry_run: bool, fmt: str) -> None:
    """Delete every cached LEM set (and left-over temporary files) in the cache folder.

    Only the cache's own files are deleted; other files in the folder are left alone. A set
    deleted while a run uses it is rebuilt by the next run that needs it.

    \b
    Examples:
      smartloc lem cache clear --dry-run
      smartloc lem cache clear --format json
    """
    from smartloc_lem.cache import list_cache

    where, _origin = _folder(folder)
    entries = list_cache(where)
    if not dry_run:
        for entry in entries:
            entry.path.unlink(missing_ok=True)
    _report_removed(fmt, where, [(e, None) for e in entries], None, dry_run)


@lem_cache.command("prune")
@_dir_option
@click.option(
    "--max-size",
    "max_mb",
    type=click.FloatRange(min=0),
    default=None,
    metavar="MB",
    help="Keep at most this many megabytes (10^6 bytes), deleting the least recently used "
    "sets first; 0 deletes them all.",
)
@click.option(
    "--older-than",
    "older_days",
    type=click.FloatRange(min=0),
    default=None,
    metavar="DAYS",
    help="Delete the sets not written or used for more than this many days.",
)
@click.option("--dry-run", is_flag=True, help="Only say what would be deleted.")
@format_option
def prune_cmd(
    folder: Path | None, max_mb: float | None, older_days: float | None, dry_run: bool, fmt: str
) -> None:
    """Delete the sets unused for DAYS, then the least recently used beyond a size.

    A set read from the cache counts as used then. Temporary files more than an hour old
    (left by a writer that was killed) are deleted too; younger ones may be a build being
    written and are kept. Give --max-size, --older-than or both.

    \b
    Examples:
      smartloc lem cache prune --older-than 30
      smartloc lem cache prune --max-size 100 --dry-run
      smartloc lem cache prune --max-size 500 --older-than 90 --format json
    """
    from smartloc_lem.cache import prune_cache

    if max_mb is None and older_days is None:
        raise click.UsageError(
            "say what to prune: --max-size MB (keep at most MB, least recently used deleted"
            " first), --older-than DAYS, or both (to delete everything: smartloc lem cache"
            " clear)"
        )
    where, _origin = _folder(folder)
    result = prune_cache(
        where,
        max_bytes=None if max_mb is None else int(max_mb * _MB),
        older_than_s=None if older_days is None else older_days * 86400,
        dry_run=dry_run,
    )
    removed: list[tuple[CacheEntry, str | None]] = list(result.removed)
    _report_removed(fmt, where, removed, result.kept, dry_run)
