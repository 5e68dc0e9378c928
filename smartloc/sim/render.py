"""Pictures of worlds (matplotlib): walls, obstacles, subdivisions with ids, people's routes.

Also draws a simulated trajectory when given one (true and odometry paths).
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import numpy.typing as npt
from matplotlib import patches

from smartloc.sim.world import LoopRoute, SimWorld, WanderRoute

__all__ = ["render_world"]


def render_world(
    world: SimWorld,
    out: str | Path,
    *,
    show_subdivisions: bool = True,
    show_routes: bool = True,
    truth: npt.ArrayLike | None = None,
    odometry: npt.ArrayLike | None = None,
    people: npt.ArrayLike | None = None,
    robot: tuple[float, float, float] | None = None,
    scan: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
    dpi: int = 110,
) -> Path:
    """Draw a world to an image file (format from the suffix: .png, .svg, .pdf).

    Args:
        world: The world.
        out: The image file to write.
        show_subdivisions: Shade the convex subdivisions and write their ids.
        show_routes: Draw people's loops (dashed) and wander regions (hatched).
        truth: Optional ``(N, 3)`` true poses to draw as a path.
        odometry: Optional ``(N, 3)`` odometry poses to draw as a dotted path.
        people: Optional ``(P, 3)`` people discs ``x, y, r`` to draw (a snapshot).
        robot: Optional robot pose ``(x, y, theta)`` (radians) to draw instead of the start.
        scan: Optional laser end points ``(xs, ys)`` in the world frame to draw.
        dpi: Resolution of raster output.

    Returns:
        The path written.
    """
    xmin, ymin, xmax, ymax = world.bounds
    w, h = xmax - xmin, ymax - ymin
    scale = 9.0 / max(w, h)
    fig, ax = plt.subplots(figsize=(max(w * scale, 3.0) + 0.8, max(h * scale, 3.0) + 0.6))
    try:
        if show_subdivisions and world.cells:
            cmap = plt.get_cmap("tab20")
            for k, cell in enumerate(world.cells):
                ax.add_patch(
                    patches.Polygon(
                        cell.polygon,
                        closed=True,
                        facecolor=cmap(k % 20),
                        alpha=0.25,
                        lw=0.6,
                        edgecolor="0.45",
                        linestyle="--",
                    )
                )
                ax.text(*cell.centroid, cell.id, ha="center", va="center", fontsize=7, color="0.2")
        for room in world.model.rooms:
            poly = np.asarray(room.polygon)
            cx, top = float(poly[:, 0].mean()), float(poly[:, 1].max())
            ax.text(
                cx,
                top - 0.15,
                room.id,
                ha="center",
                va="top",
                fontsize=6,
                color="tab:blue",
                style="italic",
            )
        if show_routes:
            for route in world.model.routes:
                if isinstance(route, LoopRoute):
                    pts = np.asarray([*route.waypoints, route.waypoints[0]])
                    ax.plot(pts[:, 0], pts[:, 1], "--", color="tab:orange", lw=0.8, alpha=0.9)
                elif isinstance(route, WanderRoute):
                    ax.add_patch(
                        patches.Polygon(
                            route.region,
                            closed=True,
                            fill=False,
                            hatch="...",
                            edgecolor="tab:orange",
                            lw=0.5,
                            alpha=0.6,
                        )
                    )
        for poly in world.solid_polygons:
            ax.add_patch(patches.Polygon(poly, closed=True, facecolor="0.3", edgecolor="k"))
        for x0, y0, x1, y1 in world.shapes.segments:
            ax.plot([x0, x1], [y0, y1], "-", color="k", lw=1.4, solid_capstyle="round")
        for cx, cy, r, start, sweep in world.shapes.arcs:
            ax.add_patch(
                patches.Arc(
                    (cx, cy),
                    2 * r,
                    2 * r,
                    theta1=math.degrees(start),
                    theta2=math.degrees(start + sweep),
                    color="k",
                    lw=1.4,
                )
            )
        for cx, cy, r in world.shapes.discs:
            ax.add_patch(patches.Circle((cx, cy), r, facecolor="0.35", edgecolor="k"))
        if truth is not None:
            t = np.asarray(truth).reshape(-1, 3)
            ax.plot(t[:, 0], t[:, 1], "-", color="tab:green", lw=1.0, label="true path")
        if odometry is not None:
            o = np.asarray(odometry).reshape(-1, 3)
            ax.plot(o[:, 0], o[:, 1], ":", color="tab:red", lw=1.0, label="odometry")
        if people is not None:
            for px, py, pr in np.asarray(people, dtype=float).reshape(-1, 3):
                ax.add_patch(patches.Circle((px, py), pr, facecolor="tab:red", alpha=0.7, lw=0))
        if scan is not None:
            xs, ys = (np.asarray(v, dtype=float) for v in scan)
            ax.plot(xs, ys, ".", color="tab:blue", ms=2.0)
        if robot is None:
            sx, sy, sdeg = world.model.robot.start
            sth = math.radians(sdeg)
        else:
            sx, sy, sth = robot
        ax.add_patch(patches.Circle((sx, sy), world.model.robot.radius_m, color="tab:green"))
        th = sth
        ax.arrow(sx, sy, 0.6 * math.cos(th), 0.6 * math.sin(th), width=0.05, color="tab:green")
        for gx, gy in world.model.goals:
            ax.plot(gx, gy, "*", color="tab:purple", ms=8)
        if truth is not None or odometry is not None:
            ax.legend(loc="upper right", fontsize=7)
        ax.set_aspect("equal")
        ax.set_xlim(xmin - 0.5, xmax + 0.5)
        ax.set_ylim(ymin - 0.5, ymax + 0.5)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        cells = f" ({len(world.cells)} convex subdivisions)" if world.cells else ""
        ax.set_title(world.name + cells, fontsize=9)
        fig.tight_layout()
        path = Path(out)
        fig.savefig(
            path,
            dpi=dpi,
            bbox_inches="tight",
            metadata={"Software": None} if path.suffix == ".png" else None,
        )
    finally:
        plt.close(fig)
    return path
