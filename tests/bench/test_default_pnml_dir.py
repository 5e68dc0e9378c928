"""The MCC models' default folder is defined once and is ``../shared/data/pnml``."""

from __future__ import annotations

from smartloc.bench._options import default_pnml_dir
from smartloc.bench.pnml import PnmlBenchOptions
from smartloc.bench.reach import ReachBenchOptions
from tests.conftest import SHARED_DATA


def test_every_mcc_benchmark_defaults_to_the_shared_pnml_folder() -> None:
    expected = (SHARED_DATA / "pnml").resolve()
    assert default_pnml_dir().resolve() == expected
    assert PnmlBenchOptions().pnml_dir.resolve() == expected
    assert ReachBenchOptions().pnml_dir.resolve() == expected
