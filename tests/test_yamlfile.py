from __future__ import annotations

from pathlib import Path

import pytest
from pydantic import BaseModel, ConfigDict, Field

from smartloc.errors import ConfigError, Diagnostic, InputFileError, NetFileError
from smartloc.yamlfile import describe_value, load_model, load_yaml


class Wheel(BaseModel):
    model_config = ConfigDict(extra="forbid")
    radius: float = Field(description="Wheel radius (m).")
    count: int = Field(1, strict=True)


class Robot(BaseModel):
    model_config = ConfigDict(extra="forbid")
    name: str
    wheels: tuple[Wheel, ...] = ()
    speed: float = 0.5
    options: dict[str, str | int | bool | dict[str, int] | None] = Field(default_factory=dict)


def messages(exc: InputFileError) -> list[str]:
    return [d.format() for d in exc.diagnostics]


def test_marks_of_keys_and_values() -> None:
    doc = load_yaml("a: 1\nb:\n  - x\n  - {c: 2}\n", filename="f.yaml")
    assert doc.data == {"a": 1, "b": ["x", {"c": 2}]}
    assert doc.locate(("a",)) == (1, 4)
    assert doc.locate(("a",), at_key=True) == (1, 1)
    assert doc.locate(("b", 1, "c")) == (4, 9)
    assert doc.locate(("b", 1, "c"), at_key=True) == (4, 6)
    # missing child: points at the key of its parent
    assert doc.locate(("b", 1, "zzz")) == (4, 5)
    assert doc.locate(("zz", "y")) == (1, 1)
    assert doc.locate(("a", "y")) == (1, 1)
    assert doc.locate(("nope",)) == (1, 1)


def test_duplicate_keys_all_reported() -> None:
    text = "a: 1\nb: 2\na: 3\nc:\n  d: 1\n  d: 2\n"
    with pytest.raises(ConfigError) as info:
        load_yaml(text, filename="dup.yaml")
    assert messages(info.value) == [
        "dup.yaml:3:1: a: duplicate key 'a' (first given at line 1) (hint: remove one of them;"
        " YAML would silently keep only the last)",
        "dup.yaml:6:3: c.d: duplicate key 'd' (first given at line 5) (hint: remove one of"
        " them; YAML would silently keep only the last)",
    ]


def test_merge_keys_are_not_duplicates() -> None:
    doc = load_yaml("base: &b {x: 1}\nother:\n  <<: *b\n  y: 2\n")
    assert doc.data["other"] == {"x": 1, "y": 2}


def test_syntax_error_located() -> None:
    with pytest.raises(ConfigError) as info:
        load_yaml("a: [1, 2\nb: 3\n", filename="s.yaml")
    (d,) = info.value.diagnostics
    assert d.file == "s.yaml"
    assert d.line == 2
    assert d.message.startswith("YAML syntax error: expected ',' or ']'")


def test_tab_indentation_hint() -> None:
    with pytest.raises(ConfigError) as info:
        load_yaml("a:\n\tb: 1\n", filename="t.yaml")
    (d,) = info.value.diagnostics
    assert (d.line, d.column) == (2, 1)
    assert "tabs" in d.hint


def test_unsafe_tags_refused() -> None:
    with pytest.raises(ConfigError) as info:
        load_yaml("a: !!python/object/apply:os.system ['echo hi']\n", filename="x.yaml")
    assert "custom tags" in info.value.diagnostics[0].hint


@pytest.mark.parametrize("text", ["", "   \n# only a comment\n", "---\n"])
def test_empty_file(text: str) -> None:
    with pytest.raises(ConfigError) as info:
        load_yaml(text, filename="e.yaml", top_level_hint="start with `format: 1`")
    assert messages(info.value) == ["e.yaml:1:1: the file is empty (hint: start with `format: 1`)"]


def test_top_level_list() -> None:
    with pytest.raises(ConfigError) as info:
        load_yaml("- a\n- b\n", filename="l.yaml")
    assert messages(info.value)[0].startswith(
        "l.yaml:1:1: the top level must be a mapping of keys, got a list"
    )


def test_missing_file_and_error_class(tmp_path: Path) -> None:
    with pytest.raises(NetFileError) as info:
        load_yaml(tmp_path / "absent.yaml", error_cls=NetFileError)
    assert info.value.diagnostics[0].message == "file not found"


def test_non_utf8(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_bytes(b"a: \xff\xfe\n")
    with pytest.raises(ConfigError) as info:
        load_yaml(path)
    assert "UTF-8" in info.value.diagnostics[0].message


def test_load_model_ok_from_path(tmp_path: Path) -> None:
    path = tmp_path / "r.yaml"
    path.write_text("name: jinny\nwheels:\n  - {radius: 0.1, count: 2}\n")
    robot = load_model(Robot, path)
    assert robot.wheels[0].count == 2


def test_plain_words_and_locations() -> None:
    text = (
        "name: 3\nwheels:\n  - radius: 0.1\n    count: two\n  - count: 1\n    radiu: 0.2\nsped: 1\n"
    )
    with pytest.raises(ConfigError) as info:
        load_model(Robot, text, filename="r.yaml")
    assert messages(info.value) == [
        "r.yaml:1:7: name: expected a text string, got 3 (hint: put the value in quotes to"
        " make it text)",
        "r.yaml:4:12: wheels[0].count: expected an integer, got 'two' (hint: write a whole"
        " number without quotes, e.g. 2)",
        "r.yaml:5:5: wheels[1].radius: required key 'radius' is missing (hint: add `radius:"
        " ...` — Wheel radius (m))",
        "r.yaml:6:5: wheels[1].radiu: unknown key 'radiu' (hint: did you mean 'radius'?"
        " allowed keys: radius, count)",
        "r.yaml:7:1: sped: unknown key 'sped' (hint: did you mean 'speed'? allowed keys:"
        " name, wheels, speed, options)",
    ]


def test_union_errors_merged() -> None:
    with pytest.raises(ConfigError) as info:
        load_model(Robot, "name: a\noptions:\n  x: [1]\n", filename="u.yaml")
    (d,) = info.value.diagnostics
    assert d.path == ("options", "x")
    assert (d.line, d.column) == (3, 6)
    assert d.message.startswith("expected a text string, an integer, true or false, or a mapping")
    assert d.message.endswith(", got a list")


def test_semantic_checks_are_located() -> None:
    def checks(robot: Robot) -> list[Diagnostic]:
        if robot.speed > 1:
            return [Diagnostic("too fast", path=("speed",), hint="at most 1 m/s")]
        return []

    with pytest.raises(ConfigError) as info:
        load_model(Robot, "name: a\nspeed: 3\n", filename="c.yaml", checks=checks)
    assert messages(info.value) == ["c.yaml:2:1: speed: too fast (hint: at most 1 m/s)"]
    assert load_model(Robot, "name: a\n", checks=checks).speed == 0.5


def test_describe_value() -> None:
    assert describe_value(None) == "nothing (null)"
    assert describe_value(True) == "true"
    assert describe_value("x" * 50).endswith("...'")
    assert describe_value({}) == "a mapping"


def test_load_model_reports_duplicates_with_validation_errors() -> None:
    with pytest.raises(ConfigError) as info:
        load_model(Robot, "name: a\nspeed: fast\nname: b\n", filename="d.yaml")
    assert [(d.line, d.column, d.dotted_path) for d in info.value.diagnostics] == [
        (2, 8, "speed"),
        (3, 1, "name"),
    ]
    assert "duplicate key 'name'" in info.value.diagnostics[1].message


def test_deferred_duplicates_keep_the_last_value() -> None:
    doc = load_yaml("a: 1\na: 2\n", defer_duplicates=True)
    assert doc.data == {"a": 2}
    assert [d.line for d in doc.duplicates] == [2]


REPO = Path(__file__).resolve().parent.parent
YAML_FILES = sorted([*REPO.glob("tests/net/golden/*.yaml"), *REPO.glob("nets/**/*.yaml")], key=str)


def _load_or_messages(path: Path) -> object:
    try:
        doc = load_yaml(path, filename=path.name, defer_duplicates=True)
    except ConfigError as exc:
        return [d.format() for d in exc.diagnostics]
    return (doc.data, dict(doc.values), dict(doc.keys), [d.format() for d in doc.duplicates])


@pytest.mark.parametrize("path", YAML_FILES, ids=lambda p: p.name)
def test_libyaml_and_pure_loader_agree(path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import smartloc.yamlfile as yamlfile

    if yamlfile._FAST_LOADER is None:
        pytest.skip("PyYAML without libyaml: only the pure loader is used")
    fast = _load_or_messages(path)
    monkeypatch.setattr(yamlfile, "_FAST_LOADER", None)
    assert _load_or_messages(path) == fast


@pytest.mark.parametrize("depth", [150, 999, 5000])
@pytest.mark.parametrize("fast", [True, False])
def test_deep_nesting_is_a_located_error(
    depth: int, fast: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    import smartloc.yamlfile as yamlfile

    if not fast:
        monkeypatch.setattr(yamlfile, "_FAST_LOADER", None)
    with pytest.raises(ConfigError) as info:
        load_yaml("a: " + "[" * depth + "]" * depth + "\n", filename="deep.yaml")
    (d,) = info.value.diagnostics
    assert "nest" in d.message
    assert d.line is not None


def test_alias_bomb_is_refused() -> None:
    lines = ["x0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    lines += [f"x{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 9)]
    with pytest.raises(ConfigError) as info:
        load_yaml("\n".join(lines) + "\n", filename="bomb.yaml")
    assert "expands to more than 1,000,000 values" in info.value.diagnostics[0].message


def test_small_aliases_are_fine() -> None:
    doc = load_yaml("base: &b {x: 1}\nuse: [*b, *b]\n")
    assert doc.data["use"] == [{"x": 1}, {"x": 1}]


def test_docstring_examples() -> None:
    import doctest

    import smartloc.yamlfile as module

    result = doctest.testmod(module)
    assert result.attempted > 0
    assert result.failed == 0


def test_str_file_name_hint() -> None:
    with pytest.raises(ConfigError) as info:
        load_yaml("robot.yaml")
    assert "pass a pathlib.Path" in info.value.diagnostics[0].hint


def test_limits_are_configurable() -> None:
    text = "a: [[[1]]]\n"
    assert load_yaml(text).data == {"a": [[[1]]]}
    with pytest.raises(ConfigError, match="nested more than 2 levels"):
        load_yaml(text, max_depth=2)
    with pytest.raises(ConfigError, match="more than 3 values"):
        load_yaml(text, max_expanded_nodes=3)
