"""What a plugin part offers a robot config: its kind, plugin, options, events and actions.

``smartloc plugins NAME`` shows it, so the options of a third-party localizer or monitor (and
the events a monitor raises) can be read without its source: each option's name as written in
a config, its type, its default and the description of its pydantic field (units included,
by the project's convention).
"""

from __future__ import annotations

import difflib
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel
from pydantic_core import PydanticUndefined, to_jsonable_python

from smartloc.errors import UserError
from smartloc.registry import Provided, Registry

__all__ = ["OptionInfo", "PartInfo", "describe_part", "option_infos"]

#: The part kinds of a robot config, in the order the config lists them.
_KINDS = ("localizer", "monitor", "behaviour", "source")


@dataclass(frozen=True)
class OptionInfo:
    """One option of a part.

    Attributes:
        name: The key a config writes (the field's alias when it has one).
        type: The option's type, as written in Python (``float``, ``Literal['a', 'b']``).
        default: Its default, JSON-ready (``None`` when required or computed).
        required: Whether a config must give it.
        description: The field's description (what it means, its unit).
    """

    name: str
    type: str
    default: Any
    required: bool
    description: str

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready mapping."""
        return {
            "name": self.name,
            "type": self.type,
            "default": self.default,
            "required": self.required,
            "description": self.description,
        }


@dataclass(frozen=True)
class PartInfo:
    """One localizer, monitor, behaviour or source as a config uses it.

    Attributes:
        name: The name a config writes after ``plugin:``.
        kind: ``localizer``, ``monitor``, ``behaviour`` or ``source``.
        plugin: The plugin that provides it.
        description: The spec's one-line description.
        options: Its options, in the model's field order.
        events: The events a monitor declares (empty for other kinds).
        actions: The place actions a behaviour carries out (empty for other kinds).
        values: The words a behaviour's actions accept, by action.
    """

    name: str
    kind: str
    plugin: str
    description: str
    options: tuple[OptionInfo, ...]
    events: tuple[str, ...] = ()
    actions: tuple[str, ...] = ()
    values: Mapping[str, tuple[str, ...]] | None = None

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready mapping."""
        out: dict[str, Any] = {
            "name": self.name,
            "kind": self.kind,
            "plugin": self.plugin,
            "description": self.description,
            "options": [o.to_json() for o in self.options],
        }
        if self.kind == "monitor":
            out["events"] = list(self.events)
        if self.kind == "behaviour":
            out["actions"] = list(self.actions)
            out["values"] = {k: list(v) for k, v in (self.values or {}).items()}
        return out


def _type_name(annotation: Any) -> str:
    if annotation is None or annotation is type(None):
        return "None"
    origin = typing.get_origin(annotation)
    if origin is None:
        return getattr(annotation, "__name__", str(annotation).replace("typing.", ""))
    args = typing.get_args(annotation)
    if origin is typing.Literal:
        return "Literal[" + ", ".join(repr(a) for a in args) + "]"
    if origin in (typing.Union, types.UnionType):
        return " | ".join(_type_name(a) for a in args)
    if origin is typing.Annotated:
        return _type_name(args[0])
    name = getattr(origin, "__name__", str(origin).replace("typing.", ""))
    inner = ", ".join("..." if a is Ellipsis else _type_name(a) for a in args)
    return f"{name}[{inner}]" if args else name


def option_infos(model: type[BaseModel]) -> tuple[OptionInfo, ...]:
    """The options of a part's pydantic options model, in field order.

    Args:
        model: The spec's ``options_model``.

    Returns:
        One :class:`OptionInfo` per field.
    """
    out: list[OptionInfo] = []
    for name, field in model.model_fields.items():
        required = field.is_required()
        default: Any = None
        if not required and field.default is not PydanticUndefined:
            default = to_jsonable_python(field.default, fallback=repr)
        elif not required and field.default_factory is not None:
            factory: Any = field.default_factory
            default = to_jsonable_python(factory(), fallback=repr)
        out.append(
            OptionInfo(
                name=field.alias or name,
                type=_type_name(field.annotation),
                default=default,
                required=required,
                description=" ".join((field.description or "").split()),
            )
        )
    return tuple(out)


def _tables(registry: Registry) -> dict[str, Mapping[str, Provided[Any]]]:
    return {
        "localizer": registry.localizers,
        "monitor": registry.monitors,
        "behaviour": registry.behaviours,
        "source": registry.sources,
    }


def describe_part(registry: Registry, name: str) -> tuple[PartInfo, ...]:
    """Every part called ``name`` (a localizer and a monitor may share a name).

    Args:
        registry: The plugins.
        name: A name a robot config writes after ``plugin:``.

    Returns:
        One :class:`PartInfo` per kind that has a part of that name.

    Raises:
        UserError: No part has that name (with a did-you-mean and the way to list them).
    """
    found: list[PartInfo] = []
    tables = _tables(registry)
    for kind in _KINDS:
        provided = tables[kind].get(name)
        if provided is None:
            continue
        spec = provided.spec
        found.append(
            PartInfo(
                name=name,
                kind=kind,
                plugin=provided.plugin,
                description=spec.description,
                options=option_infos(spec.options_model),
                events=tuple(getattr(spec, "events", ())),
                actions=tuple(getattr(spec, "actions", ())),
                values={k: tuple(v) for k, v in (getattr(spec, "values", None) or {}).items()},
            )
        )
    if not found:
        names = sorted({n for table in tables.values() for n in table})
        close = difflib.get_close_matches(name, names, n=1)
        guess = f"did you mean {close[0]!r}? " if close else ""
        raise UserError(
            f"no localizer, monitor, behaviour or source is called {name!r} (hint: {guess}"
            "`smartloc plugins` lists the parts every installed plugin provides)"
        )
    return tuple(found)
