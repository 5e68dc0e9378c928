"""The robot configuration file: which net, source, localizers, monitors, behaviours, sensors.

A robot config is YAML, validated like a net file: every problem is reported at once with the
file, line, column and key path, including the options blocks of the plugins (each plugin part
contributes a pydantic options model, see :mod:`smartloc.hookspecs`)::

    format: 1
    net: smart_localization            # a shipped net, or a path relative to this file
    source: {plugin: recorded, options: {path: frames.jsonl}}
    localizers:
      - {plugin: replay_figures, options: {path: fig8.figures.yaml}}
      - {plugin: dead_reckoning}
    pose_sources: {localizer: replay_figures, odometry: dead_reckoning}
    monitors:
      - {plugin: smart_monitors, options: {reliability_min: 0.5}}
    behaviours:
      - {plugin: motion}
      - {plugin: pose_source}
      - {plugin: update_gate}
      - {plugin: speech}
      - {plugin: samples}
    sensors: {laser: {offset: [0.0, 0.0, 0.0], max_range: 8.0}}
    seed: 0

Beyond the schema the loader checks that every named plugin part exists (with a did-you-mean),
part names are unique, the pose sources name configured localizers, every action of the net is
carried out by a configured behaviour, and a net that can ask for ``pose_source: odometry`` has
an odometry localizer.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from smartloc.errors import ConfigError, Diagnostic, NetFileError
from smartloc.filekinds import other_kind
from smartloc.net.io import load_net
from smartloc.net.model import Net
from smartloc.registry import Provided, Registry
from smartloc.resources import find_bundled_net
from smartloc.yamlfile import KeyPath, LocatedYaml, load_yaml, validate_located
from smartloc.yamlfile import validation_diagnostics as _validation_diagnostics

__all__ = [
    "LaserConfig",
    "LoadedConfig",
    "PartConfig",
    "PoseSourcesConfig",
    "ResolvedPart",
    "RobotConfig",
    "SensorsConfig",
    "SourceConfig",
    "load_config",
    "resolve_config",
]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class PartConfig(_Model):
    """One plugin part (a localizer, monitor or behaviour) and its options."""

    plugin: str = Field(min_length=1, description="Provider name, as `smartloc plugins` lists.")
    name: str | None = Field(
        None, min_length=1, description="Name of this part in the run (default: the plugin)."
    )
    options: dict[str, Any] = Field(
        default_factory=dict, description="The plugin's options (validated by its model)."
    )

    @property
    def part_name(self) -> str:
        """The part's name in the run."""
        return self.name or self.plugin


class SourceConfig(_Model):
    """The input source."""

    plugin: str = Field("recorded", min_length=1, description="Source provider name.")
    options: dict[str, Any] = Field(default_factory=dict, description="The source's options.")


class LaserConfig(_Model):
    """Laser geometry."""

    offset: tuple[float, float, float] = Field(
        (0.0, 0.0, 0.0), description="Mounting pose on the robot [x m, y m, theta rad]."
    )
    max_range: float | None = Field(None, gt=0, description="Maximum range, metres.")


class SensorsConfig(_Model):
    """Sensor geometry."""

    laser: LaserConfig = Field(default_factory=LaserConfig, description="The planar laser.")


class PoseSourcesConfig(_Model):
    """Which localizers the ``pose_source`` actions refer to."""

    localizer: str | None = Field(
        None, description="Part published for `pose_source: localizer` (default: the first)."
    )
    odometry: str | None = Field(
        None,
        description="Part published for `pose_source: odometry`, anchored at every absolute"
        " fix (default: the first `dead_reckoning` part).",
    )


class RobotConfig(_Model):
    """The whole robot config file."""

    format: Literal[1] = Field(description="File format version; must be 1.")
    name: str = Field("", description="Name of the robot or experiment.")
    description: str = Field("", description="Free text.")
    net: str = Field(min_length=1, description="Behaviour net: shipped net name or file path.")
    map: str | None = Field(
        None,
        description="The map, relative to this file: a ROS map_server YAML, a BeeSoft .dat"
        " (CMU Wean) or an image with map_resolution; omit for none (or the source's own).",
    )
    map_resolution: float | None = Field(
        None, gt=0, description="Metres per pixel of an image map (other formats state it)."
    )
    source: SourceConfig = Field(description="Where the frames come from.")
    localizers: tuple[PartConfig, ...] = Field(min_length=1, description="Localizers, in order.")
    pose_sources: PoseSourcesConfig = Field(
        default_factory=PoseSourcesConfig, description="Parts behind the pose sources."
    )
    monitors: tuple[PartConfig, ...] = Field((), description="Monitors, in evaluation order.")
    behaviours: tuple[PartConfig, ...] = Field((), description="Behaviours, in order.")
    sensors: SensorsConfig = Field(default_factory=SensorsConfig, description="Geometry.")
    seed: int = Field(0, ge=0, description="Seed of every random generator of the run.")
    closure_bound: int = Field(
        1000, ge=1, description="Maximum firings of one closure before a livelock error."
    )


@dataclass(frozen=True)
class ResolvedPart:
    """A config part bound to its provider and its validated options.

    Attributes:
        name: The part's name in the run.
        provided: The spec and the plugin providing it.
        options: The validated options model instance.
        index: Position in its list in the config (for the seed).
    """

    name: str
    provided: Provided[Any]
    options: BaseModel
    index: int


@dataclass(frozen=True)
class LoadedConfig:
    """A validated robot config with everything it names resolved.

    Attributes:
        config: The validated file.
        path: The config file (``None`` for in-memory text).
        base_dir: Folder relative paths resolve against.
        net: The behaviour net.
        net_path: Where the net was read from.
        source: The input-source part.
        localizers: The localizer parts, in order.
        monitors: The monitor parts, in order.
        behaviours: The behaviour parts, in order.
        primary: Name of the localizer behind ``pose_source: localizer``.
        odometry: Name of the localizer behind ``pose_source: odometry``, if any.
        warnings: Things that are allowed but probably unintended.
    """

    config: RobotConfig
    path: Path | None
    base_dir: Path
    net: Net
    net_path: Path
    source: ResolvedPart
    localizers: tuple[ResolvedPart, ...]
    monitors: tuple[ResolvedPart, ...]
    behaviours: tuple[ResolvedPart, ...]
    primary: str
    odometry: str | None
    warnings: tuple[str, ...] = field(default_factory=tuple)

    def resolve(self, path: str) -> Path:
        """A path from the config, relative to the config's folder."""
        p = Path(path)
        return p if p.is_absolute() else self.base_dir / p


def _subdoc(doc: LocatedYaml, prefix: KeyPath) -> LocatedYaml:
    """The part of a document under ``prefix``, with its marks re-keyed."""
    n = len(prefix)
    data: Any = doc.data
    for part in prefix:
        if isinstance(data, dict):
            data = data.get(part, {})
        elif isinstance(data, list) and isinstance(part, int) and 0 <= part < len(data):
            data = data[part]
        else:
            data = {}
    return LocatedYaml(
        data=data,
        filename=doc.filename,
        values={k[n:]: v for k, v in doc.values.items() if k[:n] == prefix},
        keys={k[n:]: v for k, v in doc.keys.items() if k[:n] == prefix and len(k) > n},
    )


def _strict(model: type[BaseModel]) -> type[BaseModel]:
    """``model``, or a subclass refusing unknown keys when it would silently ignore them.

    Pydantic's default (``extra="ignore"``) drops a misspelt option without a word; a
    third-party options model that forgot ``extra="forbid"`` would turn a config typo into a
    default value. Only ``extra="allow"`` keeps unknown keys on purpose.
    """
    if model.model_config.get("extra") in ("forbid", "allow"):
        return model
    config = ConfigDict(**{**model.model_config, "extra": "forbid"})
    return type(model.__name__, (model,), {"model_config": config})


def _options_diagnostics(
    doc: LocatedYaml, prefix: KeyPath, model: type[BaseModel], values: dict[str, Any]
) -> tuple[BaseModel | None, list[Diagnostic]]:
    checked = _strict(model)
    try:
        if checked is not model:  # a typo check only: the part gets its own model's instance
            checked.model_validate(values)
        return model.model_validate(values), []
    except ValidationError as exc:
        sub = _subdoc(doc, prefix)
        out = []
        for d in _validation_diagnostics(exc, sub, checked):
            out.append(replace(d, path=prefix + d.path))
        return None, out


def _idle_plugins_hint(idle: Mapping[str, tuple[str, ...]]) -> str:
    """A sentence about installed plugins that implement no hook (``""`` when none).

    Args:
        idle: :meth:`smartloc.registry.Registry.idle_plugins`.
    """
    if not idle:
        return ""
    parts = []
    for plugin, unmarked in sorted(idle.items()):
        named = f" ({', '.join(unmarked)} not marked)" if unmarked else ""
        parts.append(f"{plugin!r}{named}")
    return (
        f"; plugin{'s' if len(parts) > 1 else ''} {', '.join(parts)} implement"
        f"{'' if len(parts) > 1 else 's'} no hook: mark its functions with @hookimpl"
        " (from smartloc import hookimpl)"
    )


def _unknown(
    kind: str,
    name: str,
    table: dict[str, Any],
    path: KeyPath,
    idle: Mapping[str, tuple[str, ...]] | None = None,
) -> Diagnostic:
    close = difflib.get_close_matches(name, list(table), n=1)
    hint = f"did you mean {close[0]!r}? " if close else ""
    return Diagnostic(
        message=f"no plugin provides a {kind} named {name!r}",
        path=path,
        hint=f"{hint}available: {', '.join(sorted(table)) or 'none'} (see `smartloc plugins`)"
        + _idle_plugins_hint(idle or {}),
    )


def _load_net(config: RobotConfig, base_dir: Path, doc: LocatedYaml) -> tuple[Net, Path]:
    candidate = Path(config.net)
    path = candidate if candidate.is_absolute() else base_dir / candidate
    if not path.is_file():
        bundled = find_bundled_net(config.net)
        if bundled is None:
            line, column = doc.locate(("net",))
            raise ConfigError.single(
                f"net {config.net!r} is neither a file (looked for {path}) nor a shipped net",
                file=doc.filename,
                line=line,
                column=column,
                path=("net",),
                hint="give a path relative to this config file, or `smart_localization`",
            )
        path = bundled
    try:
        return load_net(path), path
    except NetFileError:
        raise
    except OSError as exc:  # pragma: no cover - load_net reports missing files itself
        raise ConfigError.single(f"cannot read the net: {exc}", file=str(path)) from exc


def _check_action_values(
    net: Net, net_path: Path, behaviours: list[ResolvedPart]
) -> list[Diagnostic]:
    """Net actions whose value a configured behaviour does not accept, located in the net."""
    allowed: dict[str, tuple[str, tuple[str, ...]]] = {}
    for b in behaviours:
        for action, words in b.provided.spec.values.items():
            allowed.setdefault(action, (b.name, tuple(words)))
    found: list[Diagnostic] = []
    for place, acts in net.actions.items():
        for action, value in acts.items():
            if action in allowed and value not in allowed[action][1]:
                behaviour, words = allowed[action]
                close = difflib.get_close_matches(str(value), list(words), n=1)
                found.append(
                    Diagnostic(
                        message=f"action {action}: {value!r} is not one of {', '.join(words)}"
                        f" (behaviour {behaviour})",
                        file=str(net_path),
                        path=("actions", place, action),
                        element=place,
                        hint=f"did you mean {close[0]!r}?" if close else "fix the net's action",
                    )
                )
    if found and net_path.suffix.lower() in (".yaml", ".yml"):
        doc = load_yaml(net_path, error_cls=ConfigError)
        found = [doc.located(d) for d in found]
    return found


def resolve_config(
    doc: LocatedYaml, registry: Registry, *, path: Path | None = None
) -> LoadedConfig:
    """Validate a loaded config document against the registry's plugins.

    Args:
        doc: The loaded YAML document.
        registry: The plugins available.
        path: The config file, for resolving relative paths (``None``: current folder).

    Returns:
        The resolved config.

    Raises:
        ConfigError: Every problem found, located.
        NetFileError: The net the config names is invalid.
    """
    try:
        config = validate_located(RobotConfig, doc, error_cls=ConfigError)
    except ConfigError as exc:  # a net or a scenario given as the config: the first line says so
        wrong_kind = other_kind(doc.data, "robot config", file=doc.filename)
        if wrong_kind is None:
            raise
        raise ConfigError([wrong_kind, *exc.diagnostics]) from None
    base_dir = path.parent if path is not None else Path.cwd()
    diags: list[Diagnostic] = []
    warnings: list[str] = []
    idle = registry.idle_plugins()

    def resolve(
        kind: str, table: dict[str, Any], key: str, parts: tuple[PartConfig, ...]
    ) -> list[ResolvedPart]:
        out: list[ResolvedPart] = []
        seen: dict[str, int] = {}
        for i, part in enumerate(parts):
            if part.part_name in seen:
                diags.append(
                    Diagnostic(
                        message=f"{kind} name {part.part_name!r} is used twice (also item"
                        f" {seen[part.part_name]})",
                        path=(key, i, "name" if part.name else "plugin"),
                        hint="give one of them a distinct `name:`",
                    )
                )
            seen[part.part_name] = i
            if part.plugin not in table:
                diags.append(_unknown(kind, part.plugin, table, (key, i, "plugin"), idle))
                continue
            provided = table[part.plugin]
            options, found = _options_diagnostics(
                doc, (key, i, "options"), provided.spec.options_model, part.options
            )
            diags.extend(found)
            if options is not None:
                out.append(ResolvedPart(part.part_name, provided, options, i))
        return out

    localizers = resolve("localizer", dict(registry.localizers), "localizers", config.localizers)
    monitors = resolve("monitor", dict(registry.monitors), "monitors", config.monitors)
    behaviours = resolve("behaviour", dict(registry.behaviours), "behaviours", config.behaviours)
    sources = dict(registry.sources)
    source: ResolvedPart | None = None
    if config.source.plugin not in sources:
        diags.append(_unknown("source", config.source.plugin, sources, ("source", "plugin"), idle))
    else:
        provided = sources[config.source.plugin]
        options, found = _options_diagnostics(
            doc, ("source", "options"), provided.spec.options_model, config.source.options
        )
        diags.extend(found)
        if options is not None:
            source = ResolvedPart(config.source.plugin, provided, options, 0)

    names = [p.part_name for p in config.localizers]
    primary = config.pose_sources.localizer or names[0]
    if primary not in names:
        diags.append(
            Diagnostic(
                message=f"pose source localizer {primary!r} is not a configured localizer",
                path=("pose_sources", "localizer"),
                hint=f"one of: {', '.join(names)}",
            )
        )
    odometry = config.pose_sources.odometry
    if odometry is None:
        odometry = next(
            (p.part_name for p in config.localizers if p.plugin == "dead_reckoning"), None
        )
    elif odometry not in names:
        diags.append(
            Diagnostic(
                message=f"pose source odometry {odometry!r} is not a configured localizer",
                path=("pose_sources", "odometry"),
                hint=f"one of: {', '.join(names)}",
            )
        )
    if diags:
        raise ConfigError([doc.located(d, at_key=True) for d in diags])
    assert source is not None  # no diagnostics means the source resolved

    net, net_path = _load_net(config, base_dir, doc)
    handled = {a for b in behaviours for a in b.provided.spec.actions}
    known = sorted(handled | {a for p in registry.behaviours.values() for a in p.spec.actions})
    unknown: list[Diagnostic] = []  # action names no installed behaviour knows: in the net
    for place, acts in net.actions.items():
        for action, value in acts.items():
            if action not in handled:
                providers = sorted(
                    name for name, p in registry.behaviours.items() if action in p.spec.actions
                )
                if not providers:
                    close = difflib.get_close_matches(action, known, n=1)
                    unknown.append(
                        Diagnostic(
                            message=f"action {action!r} is not carried out by any installed"
                            " behaviour",
                            file=str(net_path),
                            path=("actions", place, action),
                            element=place,
                            hint=(f"did you mean {close[0]!r}? " if close else "")
                            + f"known actions: {', '.join(known)} (or install a plugin whose"
                            " behaviour handles it)",
                        )
                    )
                    continue
                diags.append(
                    Diagnostic(
                        message=f"the net's place {place} has action {action!r} but no"
                        " configured behaviour carries it out",
                        path=("behaviours",),
                        hint=(
                            f"add `- plugin: {providers[0]}`"
                            if providers
                            else "install a plugin whose behaviour handles it"
                        ),
                    )
                )
            if action == "pose_source" and value == "odometry" and odometry is None:
                diags.append(
                    Diagnostic(
                        message=f"the net's place {place} asks for the odometry pose but no"
                        " localizer provides it",
                        path=("localizers",),
                        hint="add `- plugin: dead_reckoning` or set pose_sources.odometry",
                    )
                )
    if unknown and net_path.suffix.lower() in (".yaml", ".yml"):
        net_doc = load_yaml(net_path, error_cls=ConfigError)
        unknown = [net_doc.located(d, at_key=True) for d in unknown]
    if diags or unknown:
        raise ConfigError([*unknown, *(doc.located(d, at_key=True) for d in diags)])
    bad_values = _check_action_values(net, net_path, behaviours)
    if bad_values:
        raise ConfigError(bad_values)
    net_events = set(net.events)
    for m in monitors:
        silent = [e for e in m.provided.spec.events if e not in net_events]
        if silent:
            warnings.append(
                f"monitor {m.name}: events {', '.join(silent)} label no transition of net"
                f" {net.name or net_path.name}; they are recorded but change nothing"
            )
    return LoadedConfig(
        config=config,
        path=path,
        base_dir=base_dir,
        net=net,
        net_path=net_path,
        source=source,
        localizers=tuple(localizers),
        monitors=tuple(monitors),
        behaviours=tuple(behaviours),
        primary=primary,
        odometry=odometry,
        warnings=tuple(warnings),
    )


def load_config(path: str | Path, registry: Registry) -> LoadedConfig:
    """Load and validate a robot config file.

    Args:
        path: The YAML file.
        registry: The plugins available (:func:`smartloc.registry.build_registry`).

    Returns:
        The resolved config.

    Raises:
        ConfigError: The file is missing or invalid; every problem, located (plugin option
            blocks included).
        NetFileError: The net it names is invalid.
    """
    p = Path(path)
    doc = load_yaml(p, error_cls=ConfigError)
    return resolve_config(doc, registry, path=p)
