"""A safe XML parse into a small element tree that remembers where each element starts.

The parse goes through defusedxml's ``DefusedXMLParser`` (expat) with DTDs, entity declarations
and external references all forbidden, so an entity bomb ("billion laughs") or an external
entity (``<!ENTITY x SYSTEM "file:///etc/passwd">``) is refused before anything is expanded or
fetched. Every element keeps its 1-based line and column, so the PNML reader can point at the
exact element of an error.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

from defusedxml import DTDForbidden, EntitiesForbidden, ExternalReferenceForbidden
from defusedxml.ElementTree import DefusedXMLParser

from smartloc.errors import NetFileError

__all__ = ["XmlNode", "parse_xml"]


@dataclass
class XmlNode:
    """One XML element with its position in the file.

    Attributes:
        tag: Local name, without namespace (``place``, ``initialMarking``, ...).
        namespace: Namespace URI, or ``""`` when the element has none.
        attrib: Attributes by local name.
        line: 1-based line of the start tag.
        column: 1-based column of the start tag.
        children: Child elements in document order.
        text: Character data directly inside the element (not stripped).
    """

    tag: str
    namespace: str
    attrib: dict[str, str]
    line: int
    column: int
    children: list[XmlNode] = field(default_factory=list)
    text: str = ""

    def find(self, tag: str) -> XmlNode | None:
        """The first child with this local name, or ``None``."""
        for child in self.children:
            if child.tag == tag:
                return child
        return None

    def findall(self, tag: str) -> list[XmlNode]:
        """All children with this local name, in order."""
        return [child for child in self.children if child.tag == tag]

    def iter(self) -> Iterator[XmlNode]:
        """This element and all its descendants, depth first in document order."""
        stack = [self]
        while stack:
            node = stack.pop()
            yield node
            stack.extend(reversed(node.children))


class _PositionTarget:
    """An ElementTree parser target that builds :class:`XmlNode` trees with positions."""

    def __init__(self) -> None:
        self.root: XmlNode | None = None
        self.expat: Any = None  # the parser's expat object, for the current position
        self._stack: list[XmlNode] = []
        self._text: list[list[str]] = []

    def position(self) -> tuple[int, int]:
        """The parser's current (line, column), both 1-based."""
        if self.expat is None:  # pragma: no cover - set right after the parser is made
            return 1, 1
        return int(self.expat.CurrentLineNumber), int(self.expat.CurrentColumnNumber) + 1

    def start(self, tag: str, attrib: dict[str, str]) -> None:
        namespace, local = _split(tag)
        line, column = self.position()
        node = XmlNode(local, namespace, {_split(k)[1]: v for k, v in attrib.items()}, line, column)
        if self._stack:
            self._stack[-1].children.append(node)
        else:
            self.root = node
        self._stack.append(node)
        self._text.append([])

    def end(self, tag: str) -> None:
        node = self._stack.pop()
        node.text = "".join(self._text.pop())

    def data(self, text: str) -> None:
        if self._text:
            self._text[-1].append(text)

    def close(self) -> XmlNode | None:
        return self.root


def _split(name: str) -> tuple[str, str]:
    """``{uri}local`` -> (uri, local); ``local`` -> ("", local)."""
    if name.startswith("{"):
        uri, _, local = name[1:].partition("}")
        return uri, local
    return "", name


def parse_xml(data: bytes, filename: str) -> XmlNode:
    """Parse XML bytes safely into an :class:`XmlNode` tree.

    The parser is defusedxml's ``DefusedXMLParser`` (expat underneath) with DTDs, entity
    declarations and external references forbidden; a custom target records where each
    element starts.

    Args:
        data: The raw file content (any encoding expat knows: UTF-8, UTF-16, ISO-8859-1, ...).
        filename: The file name used in error messages.

    Returns:
        The root element.

    Raises:
        NetFileError: The XML is malformed, or it declares a DTD, an entity or an external
            reference (all refused).
    """
    target = _PositionTarget()
    parser = DefusedXMLParser(
        target=target, forbid_dtd=True, forbid_entities=True, forbid_external=True
    )
    target.expat = parser.parser
    hint_dtd = (
        "PNML needs no DTD; remove the <!DOCTYPE ...> block (smartloc refuses DTDs because they"
        " can declare entity bombs and read local files)"
    )
    try:
        parser.feed(data)
        parser.close()
    except DTDForbidden as exc:
        line, column = target.position()
        raise NetFileError.single(
            f"refused a document type declaration (<!DOCTYPE {exc.name} ...>)",
            file=filename,
            line=line,
            column=column,
            hint=hint_dtd,
        ) from None
    except EntitiesForbidden as exc:
        line, column = target.position()
        raise NetFileError.single(
            f"refused an entity declaration ({exc.name!r})",
            file=filename,
            line=line,
            column=column,
            hint=hint_dtd,
        ) from None
    except ExternalReferenceForbidden as exc:
        line, column = target.position()
        raise NetFileError.single(
            f"refused an external reference ({exc.sysid!r})",
            file=filename,
            line=line,
            column=column,
            hint="remove the reference; smartloc never reads other files or URLs from a net",
        ) from None
    except ET.ParseError as exc:
        line, column = exc.position
        message = str(exc).rsplit(": line", 1)[0]
        raise NetFileError.single(
            f"not well-formed XML: {message}",
            file=filename,
            line=line,
            column=column + 1,
            hint="check the file is complete and every tag is closed",
        ) from None
    if target.root is None:  # pragma: no cover - expat reports an empty document itself
        raise NetFileError.single("the file holds no XML element", file=filename)
    return target.root
