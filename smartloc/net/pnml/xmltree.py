"""A safe XML parse into a small element tree that remembers where each element starts.

The parse goes through defusedxml's expat SAX driver with DTDs, entity declarations and external
references all forbidden, so an entity bomb ("billion laughs") or an ``<!ENTITY x SYSTEM
"file:///etc/passwd">`` is refused before anything is expanded or fetched. Every element keeps
its 1-based line and column, so the PNML reader can point at the exact element of an error.
"""

from __future__ import annotations

import io
import xml.sax
import xml.sax.handler
import xml.sax.xmlreader
from collections.abc import Iterator
from dataclasses import dataclass, field

from defusedxml import DTDForbidden, EntitiesForbidden, ExternalReferenceForbidden
from defusedxml.expatreader import DefusedExpatParser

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


class _TreeHandler(xml.sax.handler.ContentHandler):
    """Builds :class:`XmlNode` trees from namespace-aware SAX events."""

    def __init__(self) -> None:
        super().__init__()
        self.root: XmlNode | None = None
        self._stack: list[XmlNode] = []
        self._text: list[list[str]] = []
        self._locator: xml.sax.xmlreader.Locator | None = None

    def setDocumentLocator(self, locator: xml.sax.xmlreader.Locator) -> None:  # noqa: N802
        self._locator = locator

    def position(self) -> tuple[int, int]:
        """The parser's current (line, column), both 1-based."""
        if self._locator is None:  # pragma: no cover - expat always sets a locator
            return 1, 1
        line = self._locator.getLineNumber()
        column = self._locator.getColumnNumber()
        return line or 1, (column or 0) + 1

    def startElementNS(  # noqa: N802
        self,
        name: tuple[str | None, str],
        qname: str | None,
        attrs: xml.sax.xmlreader.AttributesNSImpl,
    ) -> None:
        namespace, local = name
        attrib = {key[1]: value for key, value in attrs.items()}
        line, column = self.position()
        node = XmlNode(local, namespace or "", attrib, line, column)
        if self._stack:
            self._stack[-1].children.append(node)
        else:
            self.root = node
        self._stack.append(node)
        self._text.append([])

    def endElementNS(self, name: tuple[str | None, str], qname: str | None) -> None:  # noqa: N802
        node = self._stack.pop()
        node.text = "".join(self._text.pop())

    def characters(self, content: str) -> None:
        if self._text:
            self._text[-1].append(content)


def parse_xml(data: bytes, filename: str) -> XmlNode:
    """Parse XML bytes safely into an :class:`XmlNode` tree.

    Args:
        data: The raw file content (any encoding expat knows: UTF-8, UTF-16, ISO-8859-1, ...).
        filename: The file name used in error messages.

    Returns:
        The root element.

    Raises:
        NetFileError: The XML is malformed, or it declares a DTD, an entity or an external
            reference (all refused).
    """
    handler = _TreeHandler()
    parser = DefusedExpatParser(forbid_dtd=True, forbid_entities=True, forbid_external=True)
    parser.setFeature(xml.sax.handler.feature_namespaces, True)
    parser.setFeature(xml.sax.handler.feature_external_ges, False)
    parser.setContentHandler(handler)
    source = xml.sax.xmlreader.InputSource(filename)
    source.setByteStream(io.BytesIO(data))
    hint_dtd = (
        "PNML needs no DTD; remove the <!DOCTYPE ...> block (smartloc refuses DTDs because they"
        " can declare entity bombs and read local files)"
    )
    try:
        parser.parse(source)
    except DTDForbidden as exc:
        line, column = handler.position()
        raise NetFileError.single(
            f"refused a document type declaration (<!DOCTYPE {exc.name} ...>)",
            file=filename,
            line=line,
            column=column,
            hint=hint_dtd,
        ) from None
    except EntitiesForbidden as exc:
        line, column = handler.position()
        raise NetFileError.single(
            f"refused an entity declaration ({exc.name!r})",
            file=filename,
            line=line,
            column=column,
            hint=hint_dtd,
        ) from None
    except ExternalReferenceForbidden as exc:
        line, column = handler.position()
        raise NetFileError.single(
            f"refused an external reference ({exc.sysid!r})",
            file=filename,
            line=line,
            column=column,
            hint="remove the reference; smartloc never reads other files or URLs from a net",
        ) from None
    except xml.sax.SAXParseException as exc:
        raise NetFileError.single(
            f"not well-formed XML: {exc.getMessage()}",
            file=filename,
            line=exc.getLineNumber(),
            column=(exc.getColumnNumber() or 0) + 1,
            hint="check the file is complete and every tag is closed",
        ) from None
    if handler.root is None:  # pragma: no cover - expat reports an empty document itself
        raise NetFileError.single("the file holds no XML element", file=filename)
    return handler.root
