"""``report.html``: one self-contained page with the plots of a run (matplotlib, embedded PNG).

The page holds the summary figures as a table and five plots, each a base64 PNG inside the
HTML (no external file, script or style sheet): the map with the true and estimated
trajectories, particle snapshots at the key moments, the position error over time with the
pose source as a coloured band, a Gantt chart of the marked places and the event timeline.
"""

from __future__ import annotations

import base64
import html
import io
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from smartloc.maps.grid import OccupancyGrid
from smartloc.runs.summary import error_series

__all__ = ["ParticleSnapshot", "render_report"]

FloatArray = npt.NDArray[np.float64]

#: Colours of the pose sources in every plot.
SOURCE_COLOURS = {"localizer": "#2ca02c", "odometry": "#ff7f0e", "none": "#bbbbbb"}


@dataclass(frozen=True, eq=False)
class ParticleSnapshot:
    """The particles of the primary localizer at one cycle.

    Attributes:
        cycle: The cycle number.
        label: Why this moment matters ("start", "first absolute pose", ...).
        samples: ``(N, 3)`` particle poses.
        pose: The published pose then, if any.
        truth: The true pose then, if known.
    """

    cycle: int
    label: str
    samples: FloatArray
    pose: tuple[float, float, float] | None = None
    truth: tuple[float, float, float] | None = None


def _png(fig: Any) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90, bbox_inches="tight")
    import matplotlib.pyplot as plt

    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def _extent(grid: OccupancyGrid) -> tuple[float, float, float, float]:
    ox, oy = float(grid.origin.x), float(grid.origin.y)
    return (ox, ox + grid.width * grid.resolution, oy, oy + grid.height * grid.resolution)


def _draw_map(ax: Any, grid: OccupancyGrid | None) -> None:
    if grid is None:
        ax.set_aspect("equal")
        return
    img = np.full(grid.values.shape, 0.75)
    img[grid.free] = 1.0
    img[grid.occupied] = 0.0
    ax.imshow(img, cmap="gray", vmin=0, vmax=1, origin="lower", extent=_extent(grid))
    ax.set_aspect("equal")


def _poses(cycles: Sequence[Mapping[str, Any]], key: str) -> FloatArray:
    rows = []
    for c in cycles:
        p = c.get("pose") if key == "pose" else (c.get("inputs") or {}).get("truth")
        rows.append([np.nan] * 3 if p is None else p)
    return np.asarray(rows, dtype=np.float64).reshape(-1, 3)


def _trajectory_plot(cycles: Sequence[Mapping[str, Any]], grid: OccupancyGrid | None) -> str:
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 7))
    _draw_map(ax, grid)
    truth = _poses(cycles, "truth")
    est = _poses(cycles, "pose")
    if np.isfinite(truth).any():
        ax.plot(truth[:, 0], truth[:, 1], "-", color="#1f77b4", lw=1.2, label="truth")
    sources = [str(c.get("pose_source", "none")) for c in cycles]
    for name, colour in SOURCE_COLOURS.items():
        sel = np.array([s == name for s in sources]) & np.isfinite(est[:, 0])
        if sel.any():
            ax.plot(est[sel, 0], est[sel, 1], ".", ms=3, color=colour, label=f"estimate ({name})")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if ax.get_legend_handles_labels()[0]:  # a run without any pose has nothing to name
        ax.legend(loc="best", fontsize=8)
    ax.set_title("Map, true and published trajectories")
    return _png(fig)


def _snapshot_plot(snapshots: Sequence[ParticleSnapshot], grid: OccupancyGrid | None) -> str:
    import matplotlib.pyplot as plt

    n = max(1, len(snapshots))
    cols = min(n, 2)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5.5 * cols, 5 * rows), squeeze=False)
    for ax in axes.ravel()[len(snapshots) :]:
        ax.axis("off")
    for ax, snap in zip(axes.ravel(), snapshots, strict=False):
        _draw_map(ax, grid)
        s = snap.samples
        ax.plot(s[:, 0], s[:, 1], ".", ms=1.5, color="#d62728", alpha=0.5, label="particles")
        if snap.truth is not None:
            ax.plot(*snap.truth[:2], "o", mfc="none", mec="#1f77b4", ms=10, label="truth")
        if snap.pose is not None:
            ax.plot(*snap.pose[:2], "x", color="#2ca02c", ms=10, label="published")
        ax.set_title(f"cycle {snap.cycle}: {snap.label} ({len(s)} particles)", fontsize=9)
        ax.legend(loc="best", fontsize=7)
    return _png(fig)


def _bands(ax: Any, sources: Sequence[str]) -> None:
    start = 0
    for i in range(1, len(sources) + 1):
        if i == len(sources) or sources[i] != sources[start]:
            colour = SOURCE_COLOURS.get(sources[start], "#dddddd")
            ax.axvspan(start - 0.5, i - 0.5, color=colour, alpha=0.25, lw=0)
            start = i


def _error_plot(cycles: Sequence[Mapping[str, Any]], threshold: float) -> str:
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    series = error_series(cycles)
    sources = [str(c.get("pose_source", "none")) for c in cycles]
    fig, ax = plt.subplots(figsize=(10, 3.6))
    _bands(ax, sources)
    x = np.array([int(c.get("cycle", i)) for i, c in enumerate(cycles)])
    if np.isfinite(series.position_m).any():
        ax.plot(x, series.position_m, "-", color="black", lw=1, label="position error")
        ax.axhline(threshold, color="#d62728", ls="--", lw=1, label=f"{threshold:g} m")
        ax.set_yscale("symlog", linthresh=0.1)
    else:
        ax.text(0.5, 0.5, "no truth: error unknown", transform=ax.transAxes, ha="center")
    handles = [Patch(color=c, alpha=0.4, label=f"source: {s}") for s, c in SOURCE_COLOURS.items()]
    ax.legend(handles=ax.get_legend_handles_labels()[0] + handles, fontsize=8, loc="upper right")
    ax.set_xlabel("cycle")
    ax.set_ylabel("error [m]")
    ax.set_title("Position error of the published pose; band = pose source")
    return _png(fig)


def _gantt_plot(cycles: Sequence[Mapping[str, Any]], places: Sequence[str]) -> str:
    import matplotlib.pyplot as plt

    marked = [set((c.get("marking") or {}).keys()) for c in cycles]
    names = list(places) if places else sorted(set().union(*marked))
    fig, ax = plt.subplots(figsize=(10, 0.3 * len(names) + 1.2))
    for row, place in enumerate(names):
        spans: list[tuple[int, int]] = []
        start: int | None = None
        for i, m in enumerate(marked):
            if place in m and start is None:
                start = i
            if place not in m and start is not None:
                spans.append((start, i - start))
                start = None
        if start is not None:
            spans.append((start, len(marked) - start))
        ax.broken_barh(spans, (row - 0.4, 0.8), color="#9467bd")
    ax.set_yticks(range(len(names)))
    ax.set_yticklabels(names, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("cycle")
    ax.set_title("Marked places (Gantt)")
    return _png(fig)


def _event_plot(cycles: Sequence[Mapping[str, Any]]) -> str:
    import matplotlib.pyplot as plt

    names = sorted({e for c in cycles for e in c.get("events", ())})
    fig, ax = plt.subplots(figsize=(10, 0.3 * max(1, len(names)) + 1.2))
    for row, name in enumerate(names):
        xs = [i for i, c in enumerate(cycles) if name in c.get("events", ())]
        ax.plot(xs, [row] * len(xs), "|", ms=8, color="#17becf")
    fired = [i for i, c in enumerate(cycles) if any(ts for _, ts in c.get("fired", ()))]
    if fired:
        ax.plot(fired, [-1] * len(fired), "v", ms=4, color="#d62728")
        names = ["(a transition fired)", *names]
        ax.set_yticks(range(-1, len(names) - 1))
    else:
        ax.set_yticks(range(len(names)))
    ax.set_yticklabels(names, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("cycle")
    ax.set_title("Event timeline")
    return _png(fig)


def _cell(value: Any) -> str:
    """A summary value for people: 4 significant digits, mappings as ``key value, ...``."""
    if isinstance(value, bool) or value is None:
        return "-" if value is None else str(value).lower()
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, Mapping):
        return ", ".join(f"{k} {_cell(v)}" for k, v in value.items()) or "-"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_cell(v) for v in value) + "]"
    return str(value)


def _table(summary: Mapping[str, Any]) -> str:
    rows = []
    for key, value in summary.items():
        text = _cell(value)
        rows.append(f"<tr><th>{html.escape(str(key))}</th><td>{html.escape(text)}</td></tr>")
    return "<table>" + "".join(rows) + "</table>"


def render_report(
    cycles: Sequence[Mapping[str, Any]],
    summary: Mapping[str, Any],
    *,
    grid: OccupancyGrid | None = None,
    snapshots: Sequence[ParticleSnapshot] = (),
    places: Sequence[str] = (),
    title: str = "smartloc run",
) -> str:
    """The report page of a run.

    Args:
        cycles: The cycle records (JSON mappings).
        summary: The run's figures (shown as a table).
        grid: The map, drawn under the trajectories and particles.
        snapshots: Particle snapshots at the key moments.
        places: The net's places in order (Gantt rows); default: the places ever marked.
        title: The page title.

    Returns:
        The HTML text (self-contained).
    """
    import matplotlib

    matplotlib.use("Agg")
    threshold = float(summary.get("wrong_threshold_m", 0.5))
    figures = [
        ("Trajectories", _trajectory_plot(cycles, grid)),
        ("Particle snapshots", _snapshot_plot(snapshots, grid) if snapshots else None),
        ("Error over time", _error_plot(cycles, threshold)),
        ("Marked places", _gantt_plot(cycles, places)),
        ("Events", _event_plot(cycles)),
    ]
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
        f"<title>{html.escape(title)}</title>",
        "<style>body{font-family:sans-serif;margin:2em;max-width:1100px}"
        "table{border-collapse:collapse}th,td{border:1px solid #ccc;padding:2px 8px;"
        "text-align:left;font-size:13px}img{max-width:100%}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
        "<h2>Summary</h2>",
        _table(summary),
    ]
    for heading, png in figures:
        if png is None:
            continue
        alt = html.escape(heading)
        parts.append(f"<h2>{alt}</h2><img alt='{alt}' src='data:image/png;base64,{png}'>")
    parts.append("</body></html>")
    return "\n".join(parts)
