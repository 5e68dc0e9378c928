"""A bad item of a ``tuple[..., ...]`` field with ``min_length`` gives only the item's error.

Found walking the journeys: a figures file with one row whose ``reliability`` was a word said
both what was wrong with the row and "cycles: expected at least 1 items, got 0" (pydantic
counts only the items that validated).
"""

from __future__ import annotations

import pytest
from pydantic import BaseModel, ConfigDict, Field

from smartloc.errors import ConfigError
from smartloc.yamlfile import load_model


class Row(BaseModel):
    """One row."""

    model_config = ConfigDict(extra="forbid")

    value: float = Field(description="A number, m.")


class Rows(BaseModel):
    """Rows, at least two."""

    model_config = ConfigDict(extra="forbid")

    rows: tuple[Row, ...] = Field(min_length=2, description="Two rows or more.")


def _problems(text: str) -> list[str]:
    with pytest.raises(ConfigError) as info:
        load_model(Rows, text, filename="rows.yaml")
    return [d.format() for d in info.value.diagnostics]


def test_a_bad_item_is_the_only_problem() -> None:
    assert _problems("rows:\n  - {value: 1.0}\n  - {value: far}\n") == [
        "rows.yaml:3:13: rows[1].value: expected a number, got 'far'"
        " (hint: write a number without quotes, e.g. 0.5)"
    ]


def test_too_few_items_is_still_reported() -> None:
    assert _problems("rows:\n  - {value: 1.0}\n") == [
        "rows.yaml:2:3: rows: expected at least 2 items, got 1 (hint: Two rows or more)"
    ]


def test_too_few_items_and_a_bad_one_are_both_reported() -> None:
    problems = _problems("rows:\n  - {value: far}\n")
    assert len(problems) == 2
    assert any("rows: expected at least 2 items, got 1" in p for p in problems)  # not 0
    assert any("rows[0].value: expected a number, got 'far'" in p for p in problems)
