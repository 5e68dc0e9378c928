"""The net model: places, transitions, arcs, actions and properties as pydantic models.

This is the *structure* of a net only; what firing means lives in :mod:`smartloc.net.engine`
(pure functions on immutable markings), and the reading and writing of files lives in
:mod:`smartloc.net.yaml_io` and :mod:`smartloc.net.pnml_io`.

Arc mappings are normalised to ``{place_id: weight}``; in YAML either a list of place ids
(weight 1 each) or a mapping is accepted, so ``in: [P2]`` and ``in: {P2: 2}`` both work.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator
from pydantic_core import PydanticCustomError

__all__ = [
    "ARC_KINDS",
    "ActionValue",
    "Net",
    "Place",
    "Property",
    "Transition",
]

#: The four arc kinds of a transition, as (attribute name, YAML key).
ARC_KINDS: tuple[tuple[str, str], ...] = (
    ("inputs", "in"),
    ("outputs", "out"),
    ("read", "read"),
    ("inhibit", "inhibit"),
)

#: The value of one action option: a scalar or a (nested) mapping of scalars.
ActionValue = str | int | float | bool | None | dict[str, Any]

Weight = Annotated[int, Field(strict=True)]


def _normalise_arcs(value: Any) -> Any:
    """Turn ``[P1, P2]`` into ``{P1: 1, P2: 1}``; leave mappings for pydantic to check.

    Errors carry a ``loc_suffix`` context entry (the list index) so file readers can point at
    the offending item (see :mod:`smartloc.yamlfile`).
    """
    if value is None:
        return {}
    if isinstance(value, str | int | float):
        raise PydanticCustomError(
            "arc_form",
            "{message}",
            {
                "message": f"expected a list of place ids or a mapping place -> weight, got"
                f" {value!r}; write [{value}] (weight 1) or {{{value}: 2}}"
            },
        )
    if isinstance(value, list | tuple):
        out: dict[Any, int] = {}
        for index, item in enumerate(value):
            if not isinstance(item, str) or not item:
                raise PydanticCustomError(
                    "arc_place_type",
                    "{message}",
                    {
                        "message": f"expected a place id (text), got {item!r}; write the id"
                        " of a place, in quotes if it looks like a number",
                        "loc_suffix": (index,),
                    },
                )
            if item in out:
                raise PydanticCustomError(
                    "arc_place_repeated",
                    "{message}",
                    {
                        "message": f"place {item!r} is listed twice; write a mapping with a"
                        f" weight instead, e.g. {{{item}: 2}}",
                        "loc_suffix": (index,),
                    },
                )
            out[item] = 1
        return out
    return value


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)


class Place(_Model):
    """A place of the net.

    Attributes:
        id: Unique identifier, used by arcs, actions and property formulas.
        label: Human-readable meaning (e.g. ``"Localization success"``).
        tokens: Initial number of tokens (the initial marking), at least 0.
        capacity: Maximum number of tokens the place may hold, or ``None`` for unbounded.
    """

    id: str = Field(min_length=1, description="Unique place identifier, e.g. `P1`.")
    label: str = Field("", description="Human-readable meaning of the place.")
    tokens: int = Field(0, strict=True, description="Initial tokens (count, >= 0).")
    capacity: int | None = Field(
        None, strict=True, description="Maximum tokens (count, >= 1); omit for unbounded."
    )

    @field_validator("tokens")
    @classmethod
    def _tokens_not_negative(cls, v: int) -> int:
        if v < 0:
            raise ValueError(
                f"initial tokens must be 0 or more, got {v}; write a whole number >= 0"
            )
        return v

    @field_validator("capacity")
    @classmethod
    def _capacity_positive(cls, v: int | None) -> int | None:
        if v is not None and v < 1:
            raise ValueError(f"capacity must be at least 1, got {v}; omit it for unbounded")
        return v


class Transition(_Model):
    """A transition with its arcs.

    Attributes:
        id: Unique identifier.
        label: Human-readable meaning.
        event: The event that lets it fire (e.g. ``"LocSucc"``); ``None`` means *immediate*:
            it fires during the closure as soon as it is enabled.
        priority: Conflict resolution, higher fires first; ties are broken by file order.
        inputs: Input arcs ``{place: weight}``; firing consumes ``weight`` tokens (YAML ``in``).
        outputs: Output arcs ``{place: weight}``; firing produces tokens (YAML ``out``).
        read: Read (test) arcs: the place must hold at least ``weight`` tokens; none consumed.
        inhibit: Inhibitor arcs: enabled only while the place holds fewer than ``weight``.
    """

    id: str = Field(min_length=1, description="Unique transition identifier, e.g. `t1`.")
    label: str = Field("", description="Human-readable meaning of the transition.")
    event: str | None = Field(
        None,
        min_length=1,
        description="Event that fires it (e.g. `LocSucc`); omit for an immediate transition.",
    )
    priority: int = Field(0, strict=True, description="Higher fires first; ties by file order.")
    inputs: dict[str, Weight] = Field(
        default_factory=dict,
        alias="in",
        description="Input arcs: list of place ids (weight 1) or mapping place -> weight.",
    )
    outputs: dict[str, Weight] = Field(
        default_factory=dict,
        alias="out",
        description="Output arcs: list of place ids (weight 1) or mapping place -> weight.",
    )
    read: dict[str, Weight] = Field(
        default_factory=dict,
        description="Read arcs: the place must hold >= weight tokens; nothing is consumed.",
    )
    inhibit: dict[str, Weight] = Field(
        default_factory=dict,
        description="Inhibitor arcs: enabled only while the place holds < weight tokens.",
    )

    @field_validator("inputs", "outputs", "read", "inhibit", mode="before")
    @classmethod
    def _arcs_from_list(cls, value: Any) -> Any:
        return _normalise_arcs(value)

    @field_validator("inputs", "outputs", "read", "inhibit")
    @classmethod
    def _weights_positive(cls, value: dict[str, int]) -> dict[str, int]:
        for place, weight in value.items():
            if not place:
                raise PydanticCustomError(
                    "arc_place_empty",
                    "{message}",
                    {"message": "an arc names an empty place id; write the id of a place"},
                )
            if weight < 1:
                raise PydanticCustomError(
                    "arc_weight",
                    "{message}",
                    {
                        "message": f"arc weight for {place!r} must be at least 1, got"
                        f" {weight}; remove the arc instead of giving it weight {weight}",
                        "loc_suffix": (place,),
                    },
                )
        return value

    @property
    def is_immediate(self) -> bool:
        """True when the transition has no event (it fires during the closure)."""
        return self.event is None

    def arcs(self) -> Iterator[tuple[str, str, int]]:
        """Yield ``(kind, place, weight)`` for every arc; kind is a YAML key (``in``, ...)."""
        for attr, key in ARC_KINDS:
            for place, weight in getattr(self, attr).items():
                yield key, place, weight


class Property(_Model):
    """A property the verifier checks (see ``docs/verification.md`` for the language).

    Attributes:
        name: Short unique name, shown in reports and JUnit test cases.
        formula: The formula, e.g. ``AG (P12 -> P9)`` or a shortcut like ``deadlock_free``.
        graph: ``behaviour`` (stable markings, event-labelled edges) or ``plain``
            (the interleaving reachability graph of the P/T net).
        expected: The verdict the net must give; ``false`` documents a known violation.
        description: Why the property matters.
    """

    name: str = Field(min_length=1, description="Unique property name.")
    formula: str = Field(min_length=1, description="CTL formula or shortcut.")
    graph: Literal["plain", "behaviour"] = Field(
        "behaviour", description="Graph the formula is evaluated on."
    )
    expected: bool = Field(True, description="Expected verdict.")
    description: str = Field("", description="Why the property matters.")


class Net(_Model):
    """A behaviour net: the whole content of a net file.

    Structure only; semantic checks (unique ids, arcs to existing places, capacities, ...) are
    done by :func:`smartloc.net.validate.check_net`, which every reader calls.

    Attributes:
        format: File format version; must be ``1``.
        name: Net name (defaults to the file stem when read from a file).
        description: Free text.
        places: The places, in file order.
        transitions: The transitions, in file order (the runtime tie-break order).
        actions: Place actions: ``{place_id: {action_name: options}}``, carried out by
            behaviour plugins while the place is marked.
        properties: Properties to verify.
    """

    format: Literal[1] = Field(description="File format version; must be 1.")
    name: str = Field("", description="Net name.")
    description: str = Field("", description="Free text describing the net.")
    places: tuple[Place, ...] = Field(default=(), description="The places, in order.")
    transitions: tuple[Transition, ...] = Field(
        default=(), description="The transitions, in order (runtime tie-break order)."
    )
    actions: dict[str, dict[str, ActionValue]] = Field(
        default_factory=dict,
        description="Place actions: place id -> {action name: options}, e.g."
        " `P3: {motion: random}`.",
    )
    properties: tuple[Property, ...] = Field(default=(), description="Properties to verify.")

    @field_validator("actions", mode="before")
    @classmethod
    def _actions_are_mappings(cls, value: Any) -> Any:
        if isinstance(value, dict):
            for place, acts in value.items():
                if acts is not None and not isinstance(acts, dict):
                    raise PydanticCustomError(
                        "action_form",
                        "{message}",
                        {
                            "message": f"the actions of {place!r} must be a mapping of action"
                            f" names to values, got {acts!r}; write e.g."
                            f" `{place}: {{motion: random}}`",
                            "loc_suffix": (place,),
                        },
                    )
        return value

    @field_validator("format", mode="before")
    @classmethod
    def _known_format(cls, value: Any) -> Any:
        if isinstance(value, bool) or value != 1:
            raise PydanticCustomError(
                "format_version",
                "{message}",
                {
                    "message": f"unsupported net file format {value!r}; this version of"
                    " smartloc reads `format: 1`"
                },
            )
        return value

    @property
    def place_ids(self) -> tuple[str, ...]:
        """Place ids in file order."""
        return tuple(p.id for p in self.places)

    @property
    def transition_ids(self) -> tuple[str, ...]:
        """Transition ids in file order."""
        return tuple(t.id for t in self.transitions)

    @property
    def events(self) -> tuple[str, ...]:
        """The distinct event labels, in order of first appearance."""
        seen: dict[str, None] = {}
        for t in self.transitions:
            if t.event is not None:
                seen.setdefault(t.event, None)
        return tuple(seen)

    def place(self, place_id: str) -> Place:
        """The place with this id.

        Raises:
            KeyError: No such place.
        """
        for p in self.places:
            if p.id == place_id:
                return p
        raise KeyError(place_id)

    def transition(self, transition_id: str) -> Transition:
        """The transition with this id.

        Raises:
            KeyError: No such transition.
        """
        for t in self.transitions:
            if t.id == transition_id:
                return t
        raise KeyError(transition_id)

    def initial_tokens(self) -> dict[str, int]:
        """The initial marking as ``{place: tokens}`` for marked places only."""
        return {p.id: p.tokens for p in self.places if p.tokens}
