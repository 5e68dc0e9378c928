"""The summary table of report.html is for people: rounded numbers, mappings as words.

Found walking the replay journey: the table showed raw JSON with 16 significant digits
(``{"median": 0.02470549563842906, "p95": ...}``).
"""

from __future__ import annotations

import re

from smartloc.runs.report import render_report

SUMMARY = {
    "log": "../shared/data/laser/intel-910-raw.clf.gz",
    "has_truth": True,
    "initial_pose": [0.600266, -0.032033, -0.3546650008571257],
    "cycles": 910,
    "position_error_m": {"median": 0.02470549563842906, "p95": 0.07201029090140443},
    "converged_after_scans": None,
    "pose_source_share": {"localizer": 0.9166666666666666, "none": 0.08333333333333333},
    "events": {"LocSucc": 910, "NotObstacles": 909},
    "faults": {},
}


def _cells(page: str) -> dict[str, str]:
    table = page.split("<h2>Summary</h2>", 1)[1].split("</table>", 1)[0]
    return dict(re.findall(r"<tr><th>(.*?)</th><td>(.*?)</td></tr>", table))


def test_summary_cells_are_rounded_and_readable() -> None:
    cycles = [{"cycle": 0, "events": [], "marking": {"P1": 1}, "pose_source": "none"}]
    cells = _cells(render_report(cycles, SUMMARY))
    assert cells == {
        "log": "../shared/data/laser/intel-910-raw.clf.gz",
        "has_truth": "true",
        "initial_pose": "[0.6003, -0.03203, -0.3547]",
        "cycles": "910",
        "position_error_m": "median 0.02471, p95 0.07201",
        "converged_after_scans": "-",
        "pose_source_share": "localizer 0.9167, none 0.08333",
        "events": "LocSucc 910, NotObstacles 909",
        "faults": "-",
    }


def test_a_run_without_any_pose_draws_without_a_legend_warning() -> None:
    import warnings

    cycles = [{"cycle": 0, "events": [], "marking": {"P1": 1}, "pose_source": "none"}]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        page = render_report(cycles, SUMMARY)
    assert "<h2>Trajectories</h2><img" in page
