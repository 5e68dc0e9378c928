"""The run directory (the same for ``smartloc run``, ``replay`` and the demo).

::

    DIR/cycles.jsonl   the run record: a header line, then one line per cycle (written by the
                       runtime's RunWriter while the run goes, so a stopped run keeps its cycles)
    DIR/estimate.tum   the published poses (TUM: t x y z qx qy qz qw), cycles without one skipped
    DIR/truth.tum      the true / reference poses, when the source knows them
    DIR/summary.json   the run's figures (smartloc.runs.summary) plus what the caller adds
    DIR/report.html    one self-contained page with the plots (smartloc.runs.report)
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from smartloc.errors import UserError
from smartloc.io.tum import write_tum
from smartloc.maps.grid import OccupancyGrid
from smartloc.runs.report import ParticleSnapshot, render_report
from smartloc.runtime.record import RunWriter

__all__ = ["RUN_FILES", "OutputDirError", "RunDirectory"]

#: The files a run directory holds.
RUN_FILES = ("cycles.jsonl", "estimate.tum", "truth.tum", "summary.json", "report.html")


class OutputDirError(UserError):
    """The output directory cannot be used (exists with a run in it, or is a file)."""


def _json_ready(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {str(k): _json_ready(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_ready(v) for v in value]
    if isinstance(value, np.generic):
        return _json_ready(value.item())
    return value


class RunDirectory:
    """Writes one run directory.

    Args:
        path: The directory (created).
        overwrite: Replace the files of an earlier run in it; without it an existing run
            (any of :data:`RUN_FILES`) is an error, so nothing is lost.

    Raises:
        OutputDirError: ``path`` is a file, or holds a run and ``overwrite`` is false.
    """

    def __init__(self, path: Path, *, overwrite: bool = False) -> None:
        if path.exists() and not path.is_dir():
            raise OutputDirError(f"{path} exists and is not a directory; give a new --out")
        existing = [name for name in RUN_FILES if (path / name).exists()]
        if existing and not overwrite:
            raise OutputDirError(
                f"{path} already holds a run ({', '.join(existing)}); give another --out or "
                "pass --force to replace it"
            )
        path.mkdir(parents=True, exist_ok=True)
        for name in existing:
            (path / name).unlink()
        self.path = path
        self.writer = RunWriter(path / "cycles.jsonl")

    def finish(
        self,
        cycles: Sequence[Mapping[str, Any]],
        summary: Mapping[str, Any],
        *,
        grid: OccupancyGrid | None = None,
        snapshots: Sequence[ParticleSnapshot] = (),
        places: Sequence[str] = (),
        title: str = "smartloc run",
    ) -> dict[str, str]:
        """Close the record and write the trajectories, the summary and the report.

        Args:
            cycles: The cycle records (JSON mappings), in order.
            summary: The figures for summary.json and the report.
            grid: The map for the report.
            snapshots: Particle snapshots for the report.
            places: The net's places, in order, for the Gantt chart.
            title: The report's title.

        Returns:
            File kind -> path of every file written.
        """
        self.writer.close()
        out = {"cycles": str(self.writer.path)}
        times = np.array([float(c["time"]) for c in cycles if c.get("pose") is not None])
        poses = np.array([c["pose"] for c in cycles if c.get("pose") is not None])
        est = self.path / "estimate.tum"
        write_tum(est, times, poses.reshape(-1, 3), comment="published poses (smartloc)")
        out["estimate"] = str(est)
        truth_rows = [
            (float(c["time"]), c["inputs"]["truth"])
            for c in cycles
            if (c.get("inputs") or {}).get("truth") is not None
        ]
        if truth_rows:
            truth = self.path / "truth.tum"
            write_tum(
                truth,
                [t for t, _ in truth_rows],
                np.array([p for _, p in truth_rows], dtype=np.float64),
                comment="true / reference poses at the scans",
            )
            out["truth"] = str(truth)
        summary_path = self.path / "summary.json"
        summary_path.write_text(
            json.dumps(_json_ready(dict(summary)), indent=2, allow_nan=False) + "\n",
            encoding="utf-8",
        )
        out["summary"] = str(summary_path)
        report = self.path / "report.html"
        report.write_text(
            render_report(
                cycles, summary, grid=grid, snapshots=snapshots, places=places, title=title
            ),
            encoding="utf-8",
        )
        out["report"] = str(report)
        return out
