"""bench accuracy: the published-pose reliability, scan ranges and the same-day Wean splits."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from smartloc.bench.accuracy import WEAN_SPLITS, build_wean_map, later_scan_figures
from smartloc.io.tum import read_tum
from smartloc.maps.grid import OccupancyGrid
from tests.conftest import shared_file


def _grid() -> OccupancyGrid:
    occ = np.zeros((20, 20), dtype=bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    return OccupancyGrid.from_masks(occ, 0.1)


def _cycle(own: float, published: float | None) -> dict[str, object]:
    figures: dict[str, float] = {"reliability": own}
    if published is not None:
        figures["reliability_published"] = published
    return {"figures": figures, "pose": [1.0, 1.0, 0.0], "pose_source": "localizer"}


def test_the_bar_reads_the_reliability_at_the_published_pose() -> None:
    cycles = [_cycle(0.6, 0.85), _cycle(0.7, 0.9), _cycle(0.9, None), _cycle(0.5, 0.7)]
    f = later_scan_figures(cycles, 1, _grid())
    assert f["reliability_at_least_80_share"] == 0.75  # 0.85, 0.9, 0.9 (no refinement there)
    assert f["filter_reliability_at_least_80_share"] == 0.25  # only the 0.9
    assert f["absolute_poses_outside_free_space"] == 0


def test_the_splits_localize_scans_their_map_never_saw() -> None:
    n = 713
    for _, (m_start, m_count), (l_start, l_count) in WEAN_SPLITS:
        mapped = set(range(m_start, n if m_count is None else m_start + m_count))
        localized = set(range(l_start, n if l_count is None else l_start + l_count))
        assert localized and mapped and not mapped & localized


def test_a_map_of_a_scan_range_holds_only_those_scans(tmp_path: Path) -> None:
    log = shared_file("laser/intel-910-raw.clf.gz")
    out = tmp_path / "part.yaml"
    built = build_wean_map(log, out, start_scan=40, max_scans=15, trajectory=tmp_path / "part.tum")
    assert built["scans"] == 15 and built["start_scan"] == 40
    assert len(read_tum(tmp_path / "part.tum").timestamps) == 15
    assert out.is_file()
