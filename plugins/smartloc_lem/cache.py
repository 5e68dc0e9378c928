"""A content-addressed file cache of built LEM sets.

Building a LEM set with per-viewpoint templates takes seconds (office_floor: 2,960 templates,
7–9 s CPU), and the same set is built again at every start of a config whose ``lem``
localizer names a ``world``, by the benchmarks and by the tests. This module keeps each built
set as an ordinary LEM set file (:func:`~smartloc_lem.lemset.save_lemset`, read back with
:func:`~smartloc_lem.lemset.load_lemset`, no pickle) named by a hash of everything that
determines it:

- the **map geometry** the builder reads: the world's name, its wall segments, round and
  solid obstacles and the id and polygon of every convex subdivision (as computed from the
  world model, so the same world from another path hits, a changed wall or a changed
  subdivision rule misses; people, routes and events do not enter);
- the **build seed** (``lem build --seed``, the localizer's ``build_seed``);
- the **LemOptions** (their JSON);
- the LEM set file :data:`~smartloc_lem.lemset.FORMAT_VERSION`;
- :data:`BUILDER_VERSION`, bumped by hand whenever :func:`~smartloc_lem.lemset.build_lemset`
  (or anything it calls) gives a different set for the same inputs.

A file is written atomically (a temporary file in the cache folder renamed into place), so a
concurrent reader sees either no file or a whole one, and two processes building the same
set at once both succeed. A damaged, unreadable or mismatching cache file is logged as a
warning, rebuilt and replaced; a cache folder that cannot be written only costs the reuse
(warning). The folder is, in this order: an explicit one (the ``lem`` localizer's
``cache_dir``), ``$SMARTLOC_CACHE_DIR/lemsets``, ``$XDG_CACHE_HOME/smartloc/lemsets``,
``~/.cache/smartloc/lemsets``. Deleting the folder (or :func:`clear_cache`) clears it.

Nothing is pruned automatically. :func:`list_cache` lists the files (read from their headers
only), :func:`prune_cache` deletes the least recently used ones beyond a size or those unused
for a time (a set read from the cache has its modification time set to the time of use, so
"modified" means "last written or used"), as ``smartloc lem cache`` does from the command line.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import re
import tempfile
import time
import zipfile
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from smartloc.errors import LemSetFileError, PluginError
from smartloc_lem.lemset import (
    FORMAT_VERSION,
    LemOptions,
    LemSet,
    MapGeometry,
    build_lemset,
    load_lemset,
    save_lemset,
)

__all__ = [
    "BUILDER_VERSION",
    "CACHE_ENV",
    "PARTIAL_STALE_S",
    "CacheEntry",
    "CachedLemSet",
    "EntryStatus",
    "PruneResult",
    "cache_path",
    "cached_lemset",
    "cached_world_lemset",
    "clear_cache",
    "default_cache_dir",
    "default_cache_dir_origin",
    "lemset_key",
    "list_cache",
    "prune_cache",
    "resolve_cache_dir",
]

#: Version of the LEM set builder. Bump it whenever ``build_lemset`` or anything it calls
#: (features, views, templates, profiles) gives a different set for the same geometry,
#: options and seed: every cached set then misses and is rebuilt.
BUILDER_VERSION = 1

#: Environment variable naming smartloc's cache folder (LEM sets go to its ``lemsets``).
CACHE_ENV = "SMARTLOC_CACHE_DIR"

_LOG = logging.getLogger("smartloc.lem.cache")

#: A cache file, or a temporary one left by a writer that was killed.
_CACHE_FILE = re.compile(r"\.?[A-Za-z0-9_.-]+-seed\d+-[0-9a-f]{32}(\.npz|\..+\.tmp\.npz)")

#: The parts of a cache file's name (a temporary one starts with ``.`` and ends ``.tmp.npz``).
_NAME_PARTS = re.compile(
    r"(?P<dot>\.?)(?P<slug>[A-Za-z0-9_.-]+)-seed(?P<seed>\d+)-(?P<key>[0-9a-f]{32})"
    r"(?P<ext>\.npz|\..+\.tmp\.npz)"
)

#: Age, seconds, after which a temporary cache file is taken as left by a killed writer (a
#: writer renames its file into place within seconds: office_floor's 15 MB in 0.6 s).
PARTIAL_STALE_S = 3600.0


@dataclass(frozen=True, eq=False)
class CachedLemSet:
    """A LEM set and where the cache keeps it.

    Attributes:
        lemset: The set.
        path: The cache file holding it; ``None`` when it is not cached (cache off, or the
            folder could not be written).
        loaded: ``True`` when it was read from the cache, ``False`` when it was built now.
    """

    lemset: LemSet
    path: Path | None
    loaded: bool


def default_cache_dir_origin(environ: Mapping[str, str] | None = None) -> str:
    """Which rule of :func:`default_cache_dir` chose the folder.

    Args:
        environ: The environment to read (default: ``os.environ``).

    Returns:
        ``"$SMARTLOC_CACHE_DIR"``, ``"$XDG_CACHE_HOME"`` or ``"~/.cache"``.
    """
    env = os.environ if environ is None else environ
    if env.get(CACHE_ENV, ""):
        return f"${CACHE_ENV}"
    xdg = env.get("XDG_CACHE_HOME", "")
    return "$XDG_CACHE_HOME" if xdg and Path(xdg).is_absolute() else "~/.cache"


def default_cache_dir(environ: Mapping[str, str] | None = None) -> Path:
    """The LEM set cache folder when none is given.

    Args:
        environ: The environment to read (default: ``os.environ``).

    Returns:
        ``$SMARTLOC_CACHE_DIR/lemsets`` when the variable is set, else
        ``$XDG_CACHE_HOME/smartloc/lemsets`` when that is an absolute path (as the XDG
        base-directory spec asks), else ``~/.cache/smartloc/lemsets``.
    """
    env = os.environ if environ is None else environ
    own = env.get(CACHE_ENV, "")
    if own:
        return Path(own).expanduser().absolute() / "lemsets"
    xdg = env.get("XDG_CACHE_HOME", "")
    base = Path(xdg) if xdg and Path(xdg).is_absolute() else Path.home() / ".cache"
    return base / "smartloc" / "lemsets"


def resolve_cache_dir(
    cache: bool, cache_dir: str | Path | None, base_dir: Path | None = None
) -> Path | None:
    """The cache folder a ``lem`` localizer's options ask for.

    Args:
        cache: Whether to cache at all.
        cache_dir: An explicit folder, relative to ``base_dir``; ``None`` for the default.
        base_dir: The config file's folder (default: the current one).

    Returns:
        The folder, or ``None`` when ``cache`` is off.
    """
    if not cache:
        return None
    if cache_dir is None:
        return default_cache_dir()
    folder = Path(cache_dir).expanduser()
    if not folder.is_absolute():
        folder = (base_dir if base_dir is not None else Path.cwd()) / folder
    return folder


def _hash_array(h: Any, label: str, array: npt.ArrayLike) -> None:
    a = np.ascontiguousarray(np.asarray(array, dtype="<f8"))
    h.update(f"{label}:{a.shape}:".encode())
    h.update(a.tobytes())


#: LemOptions fields added after the first cached sets: they enter the key only when they are
#: not at their defaults, so the key of every earlier option set (the default one included)
#: is unchanged (a default value builds exactly what was built before the field existed).
_LATER_FIELDS = ("view_mounts", "view_headings", "view_heading_pooling")


def _key_options(options: LemOptions) -> dict[str, Any]:
    data = options.model_dump(mode="json")
    defaults = LemOptions.model_fields
    for name in _LATER_FIELDS:
        if getattr(options, name) == defaults[name].default:
            data.pop(name)
    return data


def lemset_key(geometry: MapGeometry, options: LemOptions, seed: int) -> str:
    """The cache key of the LEM set ``build_lemset(geometry, options, default_rng(seed))``.

    Args:
        geometry: The map the set is built from.
        options: How it is built.
        seed: The build's seed.

    Returns:
        A SHA-256 hex digest over the geometry's arrays, the options' JSON (the sweep's ring,
        ``view_mounts``, ``view_headings`` and ``view_heading_pooling``, only when not at
        their defaults), the seed,
        the file format version and :data:`BUILDER_VERSION`.
    """
    header = {
        "builder": BUILDER_VERSION,
        "format": FORMAT_VERSION,
        "seed": int(seed),
        "options": _key_options(options),
        "name": geometry.name,
        "cells": [str(cid) for cid, _ in geometry.cells],
        "solids": len(geometry.solids),
    }
    h = hashlib.sha256()
    h.update(json.dumps(header, sort_keys=True, separators=(",", ":")).encode())
    _hash_array(h, "segments", geometry.segments)
    for cid, poly in geometry.cells:
        _hash_array(h, f"cell {cid}", poly)
    for k, solid in enumerate(geometry.solids):
        _hash_array(h, f"solid {k}", solid)
    _hash_array(h, "discs", geometry.discs)
    return h.hexdigest()


def cache_path(cache_dir: Path, geometry: MapGeometry, options: LemOptions, seed: int) -> Path:
    """The file in ``cache_dir`` for a set: ``<world>-seed<seed>-<key>.npz``."""
    slug = re.sub(r"[^A-Za-z0-9_.-]+", "_", geometry.name)[:40] or "world"
    return cache_dir / f"{slug}-seed{int(seed)}-{lemset_key(geometry, options, seed)[:32]}.npz"


def _store(lemset: LemSet, path: Path) -> bool:
    """Write ``lemset`` to ``path`` atomically; ``False`` (and a warning) when it cannot."""
    tmp: str | None = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=".tmp.npz", dir=path.parent)
        os.close(fd)
        save_lemset(lemset, tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
        tmp = None
    except OSError as exc:
        _LOG.warning("LEM set not cached in %s: %s", path.parent, exc)
        return False
    finally:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)
    return True


def _load(path: Path, geometry: MapGeometry, options: LemOptions) -> LemSet | None:
    """The cached set, or ``None`` (with a warning when a file is there but unusable)."""
    if not path.exists():
        return None
    try:
        lemset = load_lemset(path)
    except LemSetFileError as exc:
        reason = exc.diagnostics[0].message if exc.diagnostics else str(exc)
    else:
        ids = tuple(str(cid) for cid, _ in geometry.cells)
        if lemset.name == geometry.name and lemset.options == options and lemset.ids == ids:
            _mark_used(path)
            return lemset
        reason = "its header does not match the key (world name, options or subdivisions)"
    _LOG.warning("LEM set cache file %s is unusable (%s); rebuilding it", path, reason)
    return None


def cached_lemset(
    geometry: MapGeometry,
    options: LemOptions,
    seed: int,
    cache_dir: Path | None,
    build: Callable[[], LemSet] | None = None,
) -> CachedLemSet:
    """The LEM set of ``geometry``: read from the cache, or built (and then cached).

    Args:
        geometry: The map.
        options: How the set is built.
        seed: The build's seed (``numpy.random.default_rng(seed)`` draws the corner noise).
        cache_dir: The cache folder; ``None`` builds without caching.
        build: Builds the set on a miss (default:
            ``build_lemset(geometry, options, default_rng(seed))``); it must build exactly
            that set, as the result is stored under that key.

    Returns:
        The set, its cache file and whether it was loaded.
    """

    def default_build() -> LemSet:
        return build_lemset(geometry, options, np.random.default_rng(seed))

    make = build if build is not None else default_build
    if cache_dir is None:
        return CachedLemSet(make(), None, False)
    path = cache_path(cache_dir, geometry, options, seed)
    found = _load(path, geometry, options)
    if found is not None:
        _LOG.debug("LEM set %s read from the cache", path)
        return CachedLemSet(found, path, True)
    lemset = make()
    return CachedLemSet(lemset, path if _store(lemset, path) else None, False)


def cached_world_lemset(
    world_name: str,
    build_seed: int = 0,
    base_dir: Path | None = None,
    cache_dir: Path | None = None,
    options: LemOptions | None = None,
) -> CachedLemSet:
    """The LEM set of a world's subdivisions, as ``smartloc lem build`` builds it, cached.

    Args:
        world_name: A bundled world name or a world file (relative to ``base_dir``).
        build_seed: The build's seed (``lem build --seed``).
        base_dir: Folder a relative world file resolves against (default: the current one).
        cache_dir: The cache folder (:func:`resolve_cache_dir`); ``None`` builds every time.
        options: How the set is built (the key covers them); ``None``: the defaults, as
            ``lem build`` without options.

    Returns:
        The set, its cache file and whether it was loaded.

    Raises:
        ConfigError: The world cannot be loaded.
        PluginError: The world has no subdivisions.
    """
    from smartloc.bench import lem as bench_lem
    from smartloc.sim.world import load_world

    candidate = Path(world_name)
    if not candidate.is_absolute():
        candidate = (base_dir if base_dir is not None else Path.cwd()) / candidate
    world = load_world(candidate if candidate.is_file() else world_name)
    if not world.cells:
        raise PluginError(
            f"lem: world {world.name!r} has no convex subdivisions; add a 'subdivisions:'"
            " block to the world file (docs/simulator.md) or give a LEM set file as 'lemset'"
        )

    def build() -> LemSet:
        if options is None:
            built: LemSet = bench_lem.lemset_for_world(world, build_seed)
        else:
            built = bench_lem.lemset_for_world(world, build_seed, options)
        return built

    key_options = LemOptions() if options is None else options
    return cached_lemset(bench_lem.world_geometry(world), key_options, build_seed, cache_dir, build)


def clear_cache(cache_dir: Path) -> int:
    """Delete the cached LEM sets (and left-over temporary files) in ``cache_dir``.

    Only files named as :func:`cache_path` names them are deleted, so other files in the
    folder are left alone.

    Returns:
        How many files were deleted.
    """
    if not cache_dir.is_dir():
        return 0
    removed = 0
    for file in cache_dir.iterdir():
        if _CACHE_FILE.fullmatch(file.name) and file.is_file():
            file.unlink(missing_ok=True)
            removed += 1
    return removed


def _mark_used(path: Path) -> None:
    """Set a cache file's modification time to now, so pruning keeps recently used sets."""
    try:
        os.utime(path)
    except OSError:  # a read-only cache folder: the set is still used, only not marked
        _LOG.debug("could not mark %s as used", path)


EntryStatus = Literal["ok", "partial", "unreadable", "other-format"]


@dataclass(frozen=True)
class CacheEntry:
    """One file of the LEM set cache, as :func:`list_cache` finds it.

    Attributes:
        path: The file.
        world: The world name in the set's header (the file name's world part when the
            header cannot be read).
        seed: The build seed, from the file name.
        key: The 32 hex digits of the cache key in the file name.
        size_bytes: The file's size, bytes.
        modified: When it was last written or read from the cache (POSIX time, seconds).
        subdivisions: The number of subdivisions in its header; ``None`` when not read.
        status: ``"ok"`` (a LEM set of the current file format), ``"partial"`` (a temporary
            file: a build being written, or left by a killed writer), ``"unreadable"`` (a
            damaged file; it is rebuilt when next used) or ``"other-format"`` (written by a
            smartloc with another LEM set file format; this version never reads it).
    """

    path: Path
    world: str
    seed: int
    key: str
    size_bytes: int
    modified: float
    subdivisions: int | None
    status: EntryStatus


def _read_header(path: Path) -> tuple[str | None, int | None, EntryStatus]:
    """The world name, subdivision count and status of a cache file, from its header only."""
    try:
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
        return None, None, "unreadable"
    if not isinstance(meta, dict) or meta.get("format") != "smartloc-lemset":
        return None, None, "unreadable"
    name = meta.get("name")
    ids = meta.get("ids")
    world = name if isinstance(name, str) else None
    count = len(ids) if isinstance(ids, list) else None
    return world, count, "ok" if meta.get("version") == FORMAT_VERSION else "other-format"


def list_cache(cache_dir: Path) -> tuple[CacheEntry, ...]:
    """The LEM set cache's files in ``cache_dir``, most recently used first.

    Only files named as :func:`cache_path` (or its temporary files) names them are listed;
    other files in the folder are not the cache's. Each set's header is read (not its
    arrays), so listing is fast whatever the sets' sizes.

    Args:
        cache_dir: The cache folder; a missing one is an empty cache.

    Returns:
        The entries, newest modification time first (ties by file name).
    """
    if not cache_dir.is_dir():
        return ()
    entries = []
    for file in cache_dir.iterdir():
        match = _NAME_PARTS.fullmatch(file.name)
        if match is None or not file.is_file():
            continue
        try:
            stat = file.stat()
        except FileNotFoundError:  # renamed or deleted by another process meanwhile
            continue
        partial = bool(match["dot"]) or match["ext"] != ".npz"
        world: str | None
        count: int | None
        status: EntryStatus
        if partial:
            world, count, status = None, None, "partial"
        else:
            world, count, status = _read_header(file)
        entries.append(
            CacheEntry(
                path=file,
                world=world if world is not None else match["slug"],
                seed=int(match["seed"]),
                key=match["key"],
                size_bytes=stat.st_size,
                modified=stat.st_mtime,
                subdivisions=count,
                status=status,
            )
        )
    entries.sort(key=lambda e: (-e.modified, e.path.name))
    return tuple(entries)


@dataclass(frozen=True)
class PruneResult:
    """What :func:`prune_cache` deleted and kept.

    Attributes:
        removed: The deleted entries (or those that would be, with ``dry_run``), each with
            why: ``"older than the limit"``, ``"over the size limit"`` or ``"left by a
            killed writer"``.
        kept: The entries left, most recently used first.
    """

    removed: tuple[tuple[CacheEntry, str], ...]
    kept: tuple[CacheEntry, ...]

    @property
    def freed_bytes(self) -> int:
        """The bytes the removed files held."""
        return sum(entry.size_bytes for entry, _ in self.removed)

    @property
    def kept_bytes(self) -> int:
        """The bytes the kept files hold."""
        return sum(entry.size_bytes for entry in self.kept)


def prune_cache(
    cache_dir: Path,
    *,
    max_bytes: int | None = None,
    older_than_s: float | None = None,
    now: float | None = None,
    dry_run: bool = False,
) -> PruneResult:
    """Delete cached LEM sets unused for a time, then the least recently used beyond a size.

    In this order:

    1. a temporary file older than :data:`PARTIAL_STALE_S` is deleted (left by a writer that
       was killed); younger ones are kept and do not count towards the size (a build may be
       writing them);
    2. with ``older_than_s``, every set last written or used longer ago than that;
    3. with ``max_bytes``, the least recently used sets until the rest hold at most
       ``max_bytes`` (``0`` deletes them all).

    A set deleted while another process reads it stays readable to that process (POSIX), and
    one deleted before a process looks for it is rebuilt there, so pruning is safe while
    smartloc runs.

    Args:
        cache_dir: The cache folder.
        max_bytes: The most the kept sets may hold, bytes; ``None``: no size limit.
        older_than_s: Delete sets not written or used for this long, seconds; ``None``: no age
            limit.
        now: The current time (POSIX seconds; default: the clock).
        dry_run: Only say what would be deleted.

    Returns:
        What was (or would be) deleted and what is kept.

    Raises:
        ValueError: A negative limit.
    """
    if max_bytes is not None and max_bytes < 0:
        raise ValueError(f"max_bytes must be >= 0, got {max_bytes}")
    if older_than_s is not None and older_than_s < 0:
        raise ValueError(f"older_than_s must be >= 0, got {older_than_s}")
    clock = time.time() if now is None else now
    removed: list[tuple[CacheEntry, str]] = []
    kept: list[CacheEntry] = []
    for entry in list_cache(cache_dir):
        age = clock - entry.modified
        if entry.status == "partial":
            if age > PARTIAL_STALE_S:
                removed.append((entry, "left by a killed writer"))
            else:
                kept.append(entry)
        elif older_than_s is not None and age > older_than_s:
            removed.append((entry, "older than the limit"))
        else:
            kept.append(entry)
    if max_bytes is not None:
        total = sum(e.size_bytes for e in kept if e.status != "partial")
        for entry in sorted(kept, key=lambda e: (e.modified, e.path.name)):  # oldest first
            if total <= max_bytes:
                break
            if entry.status == "partial":
                continue
            removed.append((entry, "over the size limit"))
            kept.remove(entry)
            total -= entry.size_bytes
    if not dry_run:
        for entry, _ in removed:
            entry.path.unlink(missing_ok=True)
    return PruneResult(tuple(removed), tuple(kept))
