from __future__ import annotations

import functools
import json
from pathlib import Path

import jsonschema
import pytest
import yaml
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.net.schema import net_json_schema, net_json_schema_text
from tests.conftest import REPO
from tests.net.golden.update import GOLDEN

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
