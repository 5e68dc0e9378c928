from __future__ import annotations

import copy
import functools
import json
from pathlib import Path
from typing import Any

import jsonschema
import pytest
import yaml
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from smartloc.cli import main
from smartloc.net.model import Net
from smartloc.net.schema import net_json_schema, net_json_schema_text
from smartloc.net.yaml_io import dump_net_yaml
from tests.conftest import REPO
from tests.net.golden.update import GOLDEN
from tests.net.test_yaml_io import valid_nets

COMMITTED = REPO / "docs" / "net.schema.json"


@functools.cache
def validator() -> jsonschema.Draft7Validator:
    schema = net_json_schema()
    jsonschema.Draft7Validator.check_schema(schema)
    return jsonschema.Draft7Validator(schema)


def test_committed_schema_is_current() -> None:
    assert COMMITTED.read_text(encoding="utf-8") == net_json_schema_text(), (
        "docs/net.schema.json is out of date: run `smartloc schema -o docs/net.schema.json`"
    )


def valid_files() -> list[Path]:
    return sorted(GOLDEN.glob("valid_*.yaml")) + sorted((REPO / "nets").glob("*.yaml"))


@pytest.mark.parametrize("path", valid_files(), ids=lambda p: p.name)
def test_valid_nets_pass_the_schema(path: Path) -> None:
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    errors = [e.message for e in validator().iter_errors(data)]
    assert errors == []


def test_shipped_net_is_checked_when_present() -> None:
    shipped = REPO / "nets" / "smart_localization.yaml"
    if not shipped.is_file():
        pytest.skip("nets/smart_localization.yaml not written yet")
    assert shipped in valid_files()


@pytest.mark.parametrize(
    "name",
    [
        "unknown_top_level_key",
        "unknown_transition_key",
        "string_tokens",
        "negative_tokens",
        "zero_weight",
        "negative_weight",
        "missing_format",
        "wrong_format_version",
        "bad_property_graph",
        "list_where_mapping_expected",
        "mapping_where_list_expected",
        "place_listed_twice",
        "capacity_zero",
        "wrong_types",
        "missing_place_id",
    ],
)
def test_structural_errors_fail_the_schema_too(name: str) -> None:
    data = yaml.safe_load((GOLDEN / f"{name}.yaml").read_text(encoding="utf-8"))
    assert list(validator().iter_errors(data)), f"{name}.yaml should not pass the schema"


def test_both_arc_forms_in_schema() -> None:
    v = validator()
    base = {"format": 1, "places": [{"id": "P1", "tokens": 1}]}
    for arcs in (["P1"], {"P1": 2}, None):
        assert v.is_valid({**base, "transitions": [{"id": "t", "event": "E", "in": arcs}]})
    assert not v.is_valid({**base, "transitions": [{"id": "t", "in": {"P1": 0}}]})


def test_descriptions_carry_units() -> None:
    place = net_json_schema()["definitions"]["Place"]["properties"]
    assert "count" in place["tokens"]["description"]
    transition = net_json_schema()["definitions"]["Transition"]["properties"]
    assert "tokens, >= 1" in transition["in"]["description"]


def test_schema_command_stdout_and_file(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["schema"])
    assert result.exit_code == 0
    assert json.loads(result.stdout) == net_json_schema()
    out = tmp_path / "s.json"
    result = CliRunner().invoke(main, ["schema", "-o", str(out), "--format", "json"])
    assert result.exit_code == 0
    assert json.loads(result.stdout) == {"file": str(out), "bytes": out.stat().st_size}
    assert out.read_text(encoding="utf-8") == net_json_schema_text()


def test_schema_command_unwritable(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["schema", "-o", str(tmp_path / "no" / "s.json")])
    assert result.exit_code == 2
    assert "cannot write the file" in result.stderr


# --------------------------------------------------------------------------- schema == model
# The schema and the pydantic model must accept the same documents. One known difference:
# JSON Schema calls 1.0 an integer, the model (strict) wants 1 — net check then says so.

BASE = yaml.safe_load((GOLDEN / "valid_full.yaml").read_text(encoding="utf-8"))
leaves = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-3, 3),
    st.floats(-2, 2, allow_nan=False),
    st.sampled_from(["", "Idle", "x y", "1", "plain", "behaviour"]),
    st.lists(st.sampled_from(["Idle", "Busy", "", 1]), max_size=3),
    st.dictionaries(st.sampled_from(["Idle", "Jobs", ""]), st.integers(-1, 3), max_size=2),
)


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix]
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, (*prefix, i))
    return out


PATHS = _paths(BASE)[1:]


@st.composite
def mutated_documents(draw: st.DrawFn) -> Any:
    doc = copy.deepcopy(BASE)
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(PATHS))
        parent = doc
        for part in path[:-1]:
            if not isinstance(parent, dict | list):
                break
            try:
                parent = parent[part]
            except (KeyError, IndexError, TypeError):
                break
        else:
            if isinstance(parent, dict) and draw(st.booleans()):
                key = draw(st.sampled_from(["extra", "evnt", "tokens", "capacity", "priority"]))
                parent[key] = draw(leaves)
            elif isinstance(parent, dict) or (
                isinstance(parent, list) and isinstance(path[-1], int) and path[-1] < len(parent)
            ):
                parent[path[-1]] = draw(leaves)
    return doc


@settings(max_examples=300, deadline=None)
@given(mutated_documents())
def test_schema_and_model_accept_the_same_documents(doc: Any) -> None:
    schema_ok = validator().is_valid(doc)
    try:
        Net.model_validate(doc)
    except ValidationError as exc:
        if schema_ok:  # only the whole-number float may pass the schema
            for err in exc.errors():
                assert err["type"] == "int_type", err
                assert isinstance(err["input"], float) and err["input"].is_integer(), err
        return
    assert schema_ok, [e.message for e in validator().iter_errors(doc)]


@settings(max_examples=100, deadline=None)
@given(valid_nets())
def test_everything_smartloc_writes_passes_the_schema(net: Net) -> None:
    data = yaml.safe_load(dump_net_yaml(net))
    assert [e.message for e in validator().iter_errors(data)] == []
