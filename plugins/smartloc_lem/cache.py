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
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import re
import tempfile
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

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
    "CachedLemSet",
    "cache_path",
    "cached_lemset",
    "cached_world_lemset",
    "clear_cache",
    "default_cache_dir",
    "lemset_key",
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
