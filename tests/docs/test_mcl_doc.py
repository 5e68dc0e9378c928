"""docs/mcl.md names every option of the MCL plugin (and of its nested blocks)."""

from __future__ import annotations

from pathlib import Path

import pytest
from pydantic import BaseModel

from smartloc.maps.likelihood import LikelihoodFieldOptions
from smartloc_mcl.options import KldOptions, MclOptions, MotionNoise, RisfOptions

PAGE = Path(__file__).resolve().parents[2] / "docs" / "mcl.md"

BLOCKS: list[tuple[str, type[BaseModel]]] = [
    ("", MclOptions),
    ("motion.", MotionNoise),
    ("risf.", RisfOptions),
    ("kld.", KldOptions),
    ("likelihood_field.", LikelihoodFieldOptions),
]


@pytest.mark.parametrize(("prefix", "model"), BLOCKS)
def test_every_mcl_option_is_on_the_page(prefix: str, model: type[BaseModel]) -> None:
    text = PAGE.read_text(encoding="utf-8")
    missing = [n for n in model.model_fields if f"`{prefix}{n}`" not in text]
    assert not missing, f"docs/mcl.md lacks {missing}"
