"""Reading PNML labels: names, initial markings and arc inscriptions, in every dialect.

The standard grammar (ISO/IEC 15909-2) puts a label's value in ``<text>``; PIPE and Jarp put it
in ``<value>``. PIPE writes token counts either plain (``1``) or per token class
(``Default,1``). These helpers accept all of them and fail loudly, with the element id and the
line, on anything they cannot read as a count. Nothing here guesses a silent zero.
"""

from __future__ import annotations

import re

from smartloc.errors import Diagnostic
from smartloc.net.pnml.xmltree import XmlNode

__all__ = ["label_text", "read_count"]

_INT = re.compile(r"[+-]?\d+")


def label_text(node: XmlNode, tag: str = "name") -> str:
    """The stripped text of the label ``tag`` of ``node`` (``<text>`` or ``<value>``), or ``""``.

    Args:
        node: A place, transition or net element.
        tag: The label element, ``name`` by default.

    Returns:
        The label's text without surrounding white space; ``""`` when the label is absent.
    """
    label = node.find(tag)
    if label is None:
        return ""
    for inner in ("text", "value"):
        child = label.find(inner)
        if child is not None:
            return child.text.strip()
    return label.text.strip()


def _parse_count(raw: str) -> int | str:
    """An integer from ``raw`` (plain or PIPE ``Class,n,...``), or a message saying why not."""
    text = raw.strip()
    if not text:
        return "is empty"
    if _INT.fullmatch(text):
        return int(text)
    parts = [p.strip() for p in text.split(",")]
    if len(parts) % 2 == 0 and all(_INT.fullmatch(p) for p in parts[1::2]):
        counts = {parts[i]: int(parts[i + 1]) for i in range(0, len(parts), 2)}
        nonzero = {k: v for k, v in counts.items() if v != 0}
        if len(nonzero) > 1:
            return (
                f"has tokens of several colours ({text!r}); smartloc reads plain P/T nets,"
                " one token class only"
            )
        return next(iter(nonzero.values()), 0)
    return f"is not a whole number: {text!r}"


def _example(value_node: XmlNode, label: XmlNode, n: int) -> str:
    """A correct value in the file's own spelling.

    ``<value>1</value>`` where the label holds ``<value>``, ``<value>Default,1</value>`` where
    it writes PIPE token classes, else the standard ``<text>1</text>``.
    """
    if value_node is label:
        return f"<text>{n}</text>"
    if value_node.tag == "value" and "," in value_node.text:
        token = value_node.text.split(",", 1)[0].strip() or "Default"
        return f"<value>{token},{n}</value>"
    return f"<{value_node.tag}>{n}</{value_node.tag}>"


def read_count(
    owner: XmlNode,
    tag: str,
    *,
    element_id: str,
    what: str,
    minimum: int,
    default: int,
    filename: str,
    empty_is_default: bool = False,
) -> int | Diagnostic:
    """Read an integer label such as ``initialMarking`` or ``inscription``.

    An absent label gives ``default`` (the standard's defaults: no tokens, weight 1). A label
    that is present but has no ``<text>``/``<value>`` or holds anything but a whole number of at
    least ``minimum`` is an error: a reader that silently used zero would load a different net.

    Args:
        owner: The place or arc element.
        tag: The label element, ``initialMarking`` or ``inscription``.
        element_id: The owner's id, for the message.
        what: ``"place"`` or ``"arc"``, for the message.
        minimum: The smallest valid value.
        default: The value when the label is absent.
        filename: The file name, for the message.
        empty_is_default: Read a label without a value, or with an empty one, as ``default``
            (PIPE writes ``<value></value>`` for an empty place and omits default weights).

    Returns:
        The count, or a located :class:`Diagnostic` when it cannot be read.
    """
    label = owner.find(tag)
    if label is None:
        return default
    value_node = label.find("text")
    if value_node is None:
        value_node = label.find("value")
    if empty_is_default and (value_node is None or not value_node.text.strip()):
        return default
    if value_node is None:
        if label.children or not label.text.strip():
            return Diagnostic(
                f"{tag} of {what} {element_id!r} has no <text> (or <value>) holding the number",
                file=filename,
                line=label.line,
                column=label.column,
                element=element_id,
                hint=f"write <{tag}><text>1</text></{tag}>, or remove the element",
            )
        value_node = label
    parsed = _parse_count(value_node.text)
    if isinstance(parsed, str):
        return Diagnostic(
            f"{tag} of {what} {element_id!r} {parsed}",
            file=filename,
            line=value_node.line,
            column=value_node.column,
            element=element_id,
            hint=f"write a whole number of at least {minimum}, e.g. "
            + _example(value_node, label, max(minimum, 1)),
        )
    if parsed < minimum:
        return Diagnostic(
            f"{tag} of {what} {element_id!r} is {parsed}; it must be at least {minimum}",
            file=filename,
            line=value_node.line,
            column=value_node.column,
            element=element_id,
            hint="remove the arc instead of giving it weight 0"
            if tag == "inscription"
            else "use 0 or more tokens",
        )
    return parsed
