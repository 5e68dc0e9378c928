"""``smartloc bench mcl --refine agreement`` times the update with the estimate refinement."""

from __future__ import annotations

import json

from click.testing import CliRunner

from smartloc.cli import main
from tests.conftest import shared_file


def test_the_refined_update_is_timed_and_labelled() -> None:
    shared_file("laser/intel-910-raw.clf.gz")
    args = ["bench", "mcl", "--size", "200x20", "--model", "likelihood_field", "--scans", "5"]
    result = CliRunner().invoke(main, [*args, "--refine", "agreement", "--format", "json"])
    assert result.exit_code == 0, result.output
    env = json.loads(result.output)
    assert env["params"]["refine"] == "agreement"
    (case,) = env["results"]["cases"]
    assert case["refine"] == "agreement" and case["updates"] == 5
    assert 0 < case["min_ms"] <= case["median_ms"]
