"""Run directories: summary figures, trajectories, the HTML report, and log replay."""

from __future__ import annotations

from smartloc.runs.directory import RUN_FILES, OutputDirError, RunDirectory
from smartloc.runs.report import ParticleSnapshot, render_report
from smartloc.runs.summary import WRONG_THRESHOLD_M, ErrorSeries, error_series, summarize_cycles

__all__ = [
    "RUN_FILES",
    "WRONG_THRESHOLD_M",
    "ErrorSeries",
    "OutputDirError",
    "ParticleSnapshot",
    "RunDirectory",
    "error_series",
    "render_report",
    "summarize_cycles",
]
