"""``smartloc eval ...``: accuracy of trajectories (SLAM relations, absolute trajectory error)."""

from __future__ import annotations

from pathlib import Path

import click
from rich.table import Table

from smartloc.cli._common import emit_json, format_option, out_console

__all__ = ["eval_group"]


@click.group("eval")
def eval_group() -> None:
    """Measure trajectory accuracy.

    \b
    Examples:
      smartloc eval relations ../shared/data/laser/intel-910-gmapping.tum.gz \\
          ../shared/data/laser/intel-910.relations
      smartloc eval ate estimate.tum reference.tum --align
    """


@eval_group.command()
@click.argument("trajectory", type=click.Path(path_type=Path))
@click.argument("relations", type=click.Path(path_type=Path))
@click.option(
    "--max-span",
    type=click.FloatRange(min=0.0, min_open=True),
    default=None,
    help="Keep only relations spanning less than this many seconds.",
)
@click.option(
    "--tolerance", type=float, default=1e-3, show_default=True, help="Stamp match, seconds."
)
@format_option
def relations(
    trajectory: Path, relations: Path, max_span: float | None, tolerance: float, fmt: str
) -> None:
    """Relation errors of TRAJECTORY (TUM) on RELATIONS (Kümmerle et al. 2009).

    \b
    Example:
      smartloc eval relations run/estimate.tum ../shared/data/laser/intel-910.relations \\
          --max-span 60 --format json
    """
    from smartloc.eval.relations import read_relations, relation_errors
    from smartloc.io.tum import read_tum

    result = relation_errors(
        read_tum(trajectory), read_relations(relations), tolerance=tolerance, max_span=max_span
    )
    if fmt == "json":
        emit_json(result.to_dict())
        return
    table = Table(
        title=f"{trajectory} on {result.relations_used} of {result.relations_total} relations"
    )
    for col in ("error", "mean", "std", "max"):
        table.add_column(col, justify="right" if col != "error" else "left")
    for name, stats, unit in (
        ("translation", result.translation_m, "m"),
        ("rotation", result.rotation_deg, "°"),
        ("translation²", result.translation_sq_m2, "m²"),
        ("rotation²", result.rotation_sq_deg2, "deg²"),
    ):
        table.add_row(name, *(f"{stats[k]:.4f} {unit}" for k in ("mean", "std", "max")))
    out_console().print(table)


@eval_group.command()
@click.argument("trajectory", type=click.Path(path_type=Path))
@click.argument("reference", type=click.Path(path_type=Path))
@click.option("--align", is_flag=True, help="Align the estimate rigidly onto the reference first.")
@click.option(
    "--tolerance", type=float, default=1e-3, show_default=True, help="Stamp match, seconds."
)
@format_option
def ate(trajectory: Path, reference: Path, align: bool, tolerance: float, fmt: str) -> None:
    """Absolute trajectory error of TRAJECTORY against REFERENCE (both TUM).

    \b
    Example:
      smartloc eval ate run/estimate.tum ../shared/data/laser/intel-910-gmapping.tum.gz
    """
    from smartloc.eval.ate import absolute_trajectory_error
    from smartloc.io.tum import read_tum

    estimate, ref = read_tum(trajectory), read_tum(reference)
    result = absolute_trajectory_error(estimate, ref, align=align, tolerance=tolerance)
    if fmt == "json":
        emit_json(result.to_dict())
        return
    console = out_console()
    console.print(
        f"ATE over {result.poses_used} poses: RMSE {result.rmse_m:.4f} m, median "
        f"{result.median_m:.4f} m, max {result.max_m:.4f} m, heading RMSE "
        f"{result.heading_rmse_deg:.2f}°" + (" (aligned)" if align else "")
    )
    if not align:
        aligned = absolute_trajectory_error(estimate, ref, align=True, tolerance=tolerance)
        # most of the error is one rigid motion: two frames (a map built from odometry starts
        # at the log's first odometry pose, not in the reference's map frame)
        if aligned.rmse_m < 0.5 * result.rmse_m and result.rmse_m - aligned.rmse_m >= 0.5:
            console.print(
                f"note: moved rigidly onto the reference the RMSE is {aligned.rmse_m:.4f} m;"
                " the two trajectories may be in different frames (add --align)"
            )
