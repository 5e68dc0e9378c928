"""The JSON Schema of net files, generated from the pydantic models.

Editors (VS Code with the YAML extension, JetBrains IDEs, ...) use it to autocomplete and check
net files that start with ``# yaml-language-server: $schema=<url of docs/net.schema.json>``.
The committed ``docs/net.schema.json`` is exactly :func:`net_json_schema` (a test enforces it;
refresh with ``smartloc schema -o docs/net.schema.json``).

The schema states what the pydantic models accept: both arc forms (a list of place ids, each
weight 1, or a mapping place -> weight >= 1), tokens >= 0, capacity >= 1, no unknown keys. The
checks across elements (unique ids, arcs to existing places, ...) are beyond JSON Schema; only
``smartloc net check`` does those.
"""

from __future__ import annotations

import json
from typing import Any

from smartloc.net.model import ARC_KINDS, Net

__all__ = ["SCHEMA_DIALECT", "net_json_schema", "net_json_schema_text"]

#: The JSON Schema dialect of the generated schema: draft 7, the newest one the YAML language
#: server (VS Code, ...) fully supports.
SCHEMA_DIALECT = "http://json-schema.org/draft-07/schema#"

_ARC_WORDS = {
    "in": "Input arcs: firing consumes `weight` tokens from each place.",
    "out": "Output arcs: firing puts `weight` tokens into each place.",
    "read": "Read (test) arcs: the place must hold at least `weight` tokens; none is consumed.",
    "inhibit": "Inhibitor arcs: enabled only while the place holds fewer than `weight` tokens.",
}


def _arc_schema(key: str) -> dict[str, Any]:
    return {
        "description": _ARC_WORDS[key] + " A list of place ids (weight 1 each) or a mapping"
        " place id -> weight (tokens, >= 1).",
        "anyOf": [
            {"type": "array", "items": {"type": "string", "minLength": 1}, "uniqueItems": True},
            {
                "type": "object",
                "propertyNames": {"minLength": 1},
                "additionalProperties": {"type": "integer", "minimum": 1},
            },
            {"type": "null"},
        ],
        "default": [],
    }


def _first_paragraph(defn: dict[str, Any]) -> None:
    text = defn.get("description")
    if isinstance(text, str):
        defn["description"] = text.split("\n\n")[0].replace("\n", " ")


def _draft7_refs(node: Any) -> Any:
    """Point ``$ref`` at ``#/definitions/...`` (draft 7) instead of ``#/$defs/...``."""
    if isinstance(node, dict):
        return {
            k: (v.replace("#/$defs/", "#/definitions/") if k == "$ref" else _draft7_refs(v))
            for k, v in node.items()
        }
    if isinstance(node, list):
        return [_draft7_refs(v) for v in node]
    return node


def net_json_schema() -> dict[str, Any]:
    """The JSON Schema (draft 7) of a net file.

    Returns:
        The schema as a JSON-ready mapping.
    """
    schema = Net.model_json_schema(by_alias=True, mode="validation")
    defs: dict[str, Any] = schema["$defs"]
    _first_paragraph(schema)
    for defn in defs.values():
        _first_paragraph(defn)
    place = defs["Place"]["properties"]
    place["tokens"]["minimum"] = 0
    place["capacity"]["anyOf"][0]["minimum"] = 1
    transition = defs["Transition"]["properties"]
    for _, key in ARC_KINDS:
        transition[key] = {"title": transition[key].get("title", key), **_arc_schema(key)}
    schema["properties"]["format"]["description"] = "File format version; must be 1."
    schema["definitions"] = schema.pop("$defs")
    return {
        "$schema": SCHEMA_DIALECT,
        **_draft7_refs(schema),
        "title": "smartloc behaviour net",
    }


def net_json_schema_text() -> str:
    """The schema as the text committed in ``docs/net.schema.json`` (2-space indent, newline)."""
    return json.dumps(net_json_schema(), indent=2, ensure_ascii=False) + "\n"
