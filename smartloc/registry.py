"""The plugin manager: hookspecs, then every ``smartloc`` entry point, then ``check_pending``.

Nothing is registered at import time; :func:`build_registry` builds a fresh manager on each
call. The built-in plugins of ``plugins/`` are found through the same entry-point group as any
third-party package (``[project.entry-points.smartloc]`` in its ``pyproject.toml``).

A plugin whose hook implementation does not match its specification (an argument the hook does
not have, a misspelt hook name) is refused with a :class:`~smartloc.errors.PluginError` naming
the plugin, the hook and the argument. Setting ``SMARTLOC_TRACE_HOOKS=1`` traces every hook call
on standard error.
"""

from __future__ import annotations

import importlib.metadata as metadata
import os
import sys
import traceback
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Generic, TypeVar

import pluggy

from smartloc import hookspecs
from smartloc.errors import PluginError
from smartloc.hookspecs import (
    PROJECT_NAME,
    BehaviourSpec,
    LocalizerSpec,
    MonitorSpec,
    SourceSpec,
)

__all__ = [
    "TRACE_ENV",
    "PluginInfo",
    "Provided",
    "Registry",
    "build_registry",
]

#: Environment variable that turns hook-call tracing on (value ``1``).
TRACE_ENV = "SMARTLOC_TRACE_HOOKS"

S = TypeVar("S", LocalizerSpec[Any], MonitorSpec[Any], BehaviourSpec[Any], SourceSpec[Any])

_PROVIDER_HOOKS: Mapping[str, tuple[str, type]] = MappingProxyType(
    {
        "localizers": ("smartloc_localizers", LocalizerSpec),
        "monitors": ("smartloc_monitors", MonitorSpec),
        "behaviours": ("smartloc_behaviours", BehaviourSpec),
        "sources": ("smartloc_sources", SourceSpec),
    }
)


@dataclass(frozen=True)
class Provided(Generic[S]):
    """A spec and the plugin that provided it.

    Attributes:
        spec: The localizer, monitor, behaviour or source spec.
        plugin: The name of the plugin that provided it.
    """

    spec: S
    plugin: str


@dataclass(frozen=True)
class PluginInfo:
    """What ``smartloc plugins`` shows about one plugin.

    Attributes:
        name: The plugin's registered name (its entry-point name).
        module: The module or object registered.
        distribution: The distribution it came from, or ``None`` for plugins registered in
            Python.
        version: That distribution's version, or ``None``.
        hooks: The hooks it implements, sorted.
        localizers: Names of the localizers it provides.
        monitors: Names of the monitors it provides.
        behaviours: Names of the behaviours it provides.
        sources: Names of the input sources it provides.
    """

    name: str
    module: str
    distribution: str | None
    version: str | None
    hooks: tuple[str, ...]
    localizers: tuple[str, ...] = ()
    monitors: tuple[str, ...] = ()
    behaviours: tuple[str, ...] = ()
    sources: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready mapping."""
        return {
            "name": self.name,
            "module": self.module,
            "distribution": self.distribution,
            "version": self.version,
            "hooks": list(self.hooks),
            "localizers": list(self.localizers),
            "monitors": list(self.monitors),
            "behaviours": list(self.behaviours),
            "sources": list(self.sources),
        }


@dataclass(frozen=True, eq=False)
class Registry:
    """A built plugin manager and what its plugins provide.

    Attributes:
        pm: The pluggy plugin manager (use ``pm.hook.<name>(...)`` to call observers).
        distributions: Plugin name -> (distribution name, version) for entry-point plugins.
        localizers: Localizer name -> spec and providing plugin.
        monitors: Monitor name -> spec and providing plugin.
        behaviours: Behaviour name -> spec and providing plugin.
        sources: Source name -> spec and providing plugin.
    """

    pm: pluggy.PluginManager
    distributions: Mapping[str, tuple[str, str]] = field(default_factory=dict)
    localizers: Mapping[str, Provided[LocalizerSpec[Any]]] = field(default_factory=dict)
    monitors: Mapping[str, Provided[MonitorSpec[Any]]] = field(default_factory=dict)
    behaviours: Mapping[str, Provided[BehaviourSpec[Any]]] = field(default_factory=dict)
    sources: Mapping[str, Provided[SourceSpec[Any]]] = field(default_factory=dict)

    def plugins(self) -> list[PluginInfo]:
        """Every registered plugin, sorted by name."""
        out: list[PluginInfo] = []
        for name, plugin in sorted(self.pm.list_name_plugin(), key=lambda item: str(item[0])):
            if plugin is None or name is None:
                continue
            callers = self.pm.get_hookcallers(plugin) or []
            dist = self.distributions.get(name)

            def provided(
                table: Mapping[str, Provided[Any]], plugin_name: str = name
            ) -> tuple[str, ...]:
                return tuple(sorted(k for k, v in table.items() if v.plugin == plugin_name))

            out.append(
                PluginInfo(
                    name=name,
                    module=getattr(plugin, "__name__", type(plugin).__name__),
                    distribution=dist[0] if dist else None,
                    version=dist[1] if dist else None,
                    hooks=tuple(sorted(c.name for c in callers)),
                    localizers=provided(self.localizers),
                    monitors=provided(self.monitors),
                    behaviours=provided(self.behaviours),
                    sources=provided(self.sources),
                )
            )
        return out

    def idle_plugins(self) -> dict[str, tuple[str, ...]]:
        """Plugins that implement no hook, with their functions named like a hook.

        pluggy registers such a plugin without a word: its functions lack the
        ``@smartloc.hookimpl`` mark (or carry another project's marker), so it provides
        nothing and a config naming its parts reads "no plugin provides ...".

        Returns:
            Plugin name -> the names of its unmarked hook-named functions (may be empty).
        """
        hook_names = {name for name in dir(self.pm.hook) if name.startswith("smartloc_")}
        idle: dict[str, tuple[str, ...]] = {}
        for name, plugin in self.pm.list_name_plugin():
            if plugin is None or name is None or self.pm.get_hookcallers(plugin):
                continue
            unmarked = tuple(sorted(n for n in hook_names if callable(getattr(plugin, n, None))))
            idle[str(name)] = unmarked
        return idle

    def _lookup(self, kind: str, table: Mapping[str, Provided[S]], name: str) -> Provided[S]:
        try:
            return table[name]
        except KeyError:
            import difflib

            close = difflib.get_close_matches(name, list(table), n=1)
            hint = f"did you mean {close[0]!r}? " if close else ""
            raise PluginError(
                f"no plugin provides a {kind} named {name!r}; {hint}available: "
                f"{', '.join(sorted(table)) or 'none'} (see `smartloc plugins`)"
            ) from None

    def localizer(self, name: str) -> Provided[LocalizerSpec[Any]]:
        """The localizer called ``name``.

        Raises:
            PluginError: No plugin provides it (with a did-you-mean).
        """
        return self._lookup("localizer", self.localizers, name)

    def monitor(self, name: str) -> Provided[MonitorSpec[Any]]:
        """The monitor called ``name``.

        Raises:
            PluginError: No plugin provides it.
        """
        return self._lookup("monitor", self.monitors, name)

    def behaviour(self, name: str) -> Provided[BehaviourSpec[Any]]:
        """The behaviour called ``name``.

        Raises:
            PluginError: No plugin provides it.
        """
        return self._lookup("behaviour", self.behaviours, name)

    def source(self, name: str) -> Provided[SourceSpec[Any]]:
        """The input source called ``name``.

        Raises:
            PluginError: No plugin provides it.
        """
        return self._lookup("source", self.sources, name)


def _refuse(exc: pluggy.PluginValidationError, plugin_name: str) -> PluginError:
    text = str(exc).strip().replace("\n", "; ")
    return PluginError(
        f"plugin {plugin_name!r} is refused: {text}"
        " (fix the hook implementation to match its specification in docs/plugins.md)"
    )


def _register(pm: pluggy.PluginManager, plugin: object, name: str) -> None:
    try:
        pm.register(plugin, name=name)
    except pluggy.PluginValidationError as exc:
        raise _refuse(exc, name) from exc
    except ValueError as exc:  # duplicate name or plugin
        raise PluginError(f"plugin {name!r} cannot be registered: {exc}") from exc


def _load_entry_points(pm: pluggy.PluginManager, distributions: dict[str, tuple[str, str]]) -> None:
    for ep in sorted(metadata.entry_points(group=PROJECT_NAME), key=lambda e: e.name):
        if pm.has_plugin(ep.name) or pm.is_blocked(ep.name):
            continue
        dist = ep.dist
        where = f"{dist.metadata['Name']} {dist.version}" if dist is not None else "unknown"
        try:
            plugin = ep.load()
        except Exception as exc:
            uninstall = (
                f"pip uninstall {dist.metadata['Name']}" if dist is not None else "remove it"
            )
            raise PluginError(
                f"plugin {ep.name!r} (entry point {ep.value!r} of distribution {where}) failed"
                f" to import{_failed_at(exc)}: {type(exc).__name__}: {exc} (hint: every smartloc"
                f" command loads every installed plugin; fix that module, or {uninstall})"
            ) from exc
        _register(pm, plugin, ep.name)
        if dist is not None:
            distributions[ep.name] = (str(dist.metadata["Name"]), str(dist.version))


def _failed_at(exc: BaseException) -> str:
    """Where an import failed, as `` at FILE:LINE`` (innermost file frame, or the syntax error)."""
    if isinstance(exc, SyntaxError) and exc.filename:
        return f" at {exc.filename}:{exc.lineno}"
    frames = [f for f in traceback.extract_tb(exc.__traceback__) if not f.filename.startswith("<")]
    if not frames:
        return ""
    return f" at {frames[-1].filename}:{frames[-1].lineno}"


def _collect(pm: pluggy.PluginManager, hook_name: str, spec_type: type) -> dict[str, Provided[Any]]:
    table: dict[str, Provided[Any]] = {}
    caller = getattr(pm.hook, hook_name)
    for impl in caller.get_hookimpls():  # registration order (pluggy calls them LIFO)
        try:
            result = impl.function()
        except Exception as exc:
            raise PluginError(
                f"plugin {impl.plugin_name!r} failed in hook {hook_name!r}:"
                f" {type(exc).__name__}: {exc}"
            ) from exc
        if result is None:
            continue
        if not isinstance(result, Sequence) or isinstance(result, str | bytes):
            raise PluginError(
                f"plugin {impl.plugin_name!r}: hook {hook_name!r} must return a list of"
                f" {spec_type.__name__}, got {type(result).__name__}"
            )
        for raw in result:
            if not isinstance(raw, spec_type):
                raise PluginError(
                    f"plugin {impl.plugin_name!r}: hook {hook_name!r} returned"
                    f" {type(raw).__name__}, expected {spec_type.__name__}"
                )
            item: Any = raw
            if item.name in table:
                raise PluginError(
                    f"{spec_type.__name__} name {item.name!r} is provided twice: by plugin"
                    f" {table[item.name].plugin!r} and by {impl.plugin_name!r}; rename one"
                )
            table[item.name] = Provided(item, impl.plugin_name)
    return table


def _enable_tracing(pm: pluggy.PluginManager) -> None:
    def write(message: str) -> None:
        sys.stderr.write(message)

    pm.trace.root.setwriter(write)
    pm.enable_tracing()


def build_registry(
    *,
    entry_points: bool = True,
    extra: Iterable[tuple[str, object]] = (),
    block: Iterable[str] = (),
    trace: bool | None = None,
) -> Registry:
    """Build a plugin manager and collect what the plugins provide.

    Order: the hookspecs of :mod:`smartloc.hookspecs`, then every entry point of the
    ``smartloc`` group (built-ins included), then ``extra`` plugins, then ``check_pending()``.

    Args:
        entry_points: Load the ``smartloc`` entry points (turn off for isolated tests).
        extra: ``(name, plugin)`` pairs registered after the entry points (plugins built in
            Python, e.g. in a notebook or a test).
        block: Plugin names not to load (e.g. a broken third-party plugin).
        trace: Trace hook calls on standard error; default from ``SMARTLOC_TRACE_HOOKS=1``.

    Returns:
        The registry.

    Raises:
        PluginError: A plugin does not import, does not match its hook specifications,
            implements an unknown hook, returns malformed specs, or two plugins provide the
            same name.
    """
    pm = pluggy.PluginManager(PROJECT_NAME)
    pm.add_hookspecs(hookspecs)
    for name in block:
        pm.set_blocked(name)
    distributions: dict[str, tuple[str, str]] = {}
    if entry_points:
        _load_entry_points(pm, distributions)
    for name, plugin in extra:
        if not pm.is_blocked(name):
            _register(pm, plugin, name)
    try:
        pm.check_pending()
    except pluggy.PluginValidationError as exc:
        plugin_name = pm.get_name(exc.plugin) or repr(exc.plugin)
        raise _refuse(exc, plugin_name) from exc
    if trace if trace is not None else os.environ.get(TRACE_ENV) == "1":
        _enable_tracing(pm)
    tables = {
        kind: _collect(pm, hook, spec_type) for kind, (hook, spec_type) in _PROVIDER_HOOKS.items()
    }
    return Registry(
        pm=pm,
        distributions=distributions,
        localizers=tables["localizers"],
        monitors=tables["monitors"],
        behaviours=tables["behaviours"],
        sources=tables["sources"],
    )
