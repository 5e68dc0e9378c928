"""Accuracy of the smart-localization replay on the real Intel log against GMapping poses.

Tracking runs the whole log (910 scans); global localization runs from the start scans where
an untempered 20,000-sample filter converged on a look-alike office 14 to 29 m away (90, 360,
450). The bars are the issue's: tracking median <= 0.04 m, p95 <= 0.10 m, max <= 0.30 m and
no absolute pose more than 0.5 m off; global: absolute within 60 scans, then below 0.3 m.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from smartloc.runs.replay import ReplayOptions, replay
from tests.conftest import REPO, shared_file

CONFIG = REPO / "configs" / "replay_intel.yaml"


def _options(**kw: object) -> ReplayOptions:
    return ReplayOptions(
        log=shared_file("laser/intel-910-raw.clf.gz"),
        reference=shared_file("laser/intel-910-gmapping.tum.gz"),
        config=CONFIG,
        **kw,  # type: ignore[arg-type]
    )


def test_intel_tracking_over_the_whole_log() -> None:
    s = replay(_options()).summary
    assert s["cycles"] == 910
    assert s["wrong_absolute_poses"] == 0
    assert s["position_error_m"]["max"] <= 0.30
    assert s["position_error_m"]["median"] <= 0.04
    assert s["position_error_m"]["p95"] <= 0.10
    assert s["heading_error_deg"]["median"] <= 1.0
    assert s["pose_source_share"]["localizer"] >= 0.95


@pytest.mark.parametrize("start", [90, 360, 450])
def test_intel_global_localization_never_publishes_a_look_alike(start: int) -> None:
    s = replay(_options(global_localization=True, start_scan=start, max_scans=60)).summary
    assert s["start"] == "global"
    assert s["converged_after_scans"] is not None and s["converged_after_scans"] <= 60
    assert s["error_at_convergence_m"] < 0.3
    assert s["wrong_absolute_poses"] == 0


def test_the_built_in_config_is_the_intel_config(tmp_path: Path) -> None:
    from smartloc.runs.replay import load_replay_config
    from smartloc.runtime.config import load_config

    builtin, registry = load_replay_config(None, Path("log.clf"))
    shipped = load_config(CONFIG, registry)
    assert [p.options for p in builtin.localizers] == [p.options for p in shipped.localizers]
    assert [p.options for p in builtin.monitors] == [p.options for p in shipped.monitors]
