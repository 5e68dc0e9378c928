"""``smartloc map overlay``: how well a built map lies on a given map."""

from __future__ import annotations

from pathlib import Path

import click

from smartloc.cli._common import EXIT_CHECK_FAILED, emit_json, format_option, out_console

__all__ = ["overlay"]


@click.command()
@click.argument("built_file", type=click.Path(path_type=Path))
@click.argument("given_file", type=click.Path(path_type=Path))
@click.option(
    "--tolerance",
    type=click.FloatRange(min=0.0, min_open=True),
    default=0.10,
    show_default=True,
    help="A built cell is on a wall within this, metres.",
)
@click.option(
    "--image",
    type=click.Path(path_type=Path),
    default=None,
    help="Save a PNG: the given map with the built map's occupied cells over it (green "
    "within the tolerance of a wall, red not).",
)
@click.option(
    "--min-fraction",
    type=click.FloatRange(0.0, 1.0),
    default=None,
    help="Exit 1 when fewer built cells than this fraction lie on a given wall.",
)
@click.option("--force", is_flag=True, help="Replace the --image file if it exists.")
@format_option
@click.pass_context
def overlay(
    ctx: click.Context,
    built_file: Path,
    given_file: Path,
    tolerance: float,
    image: Path | None,
    min_fraction: float | None,
    force: bool,
    fmt: str,
) -> None:
    """Align BUILT_FILE onto GIVEN_FILE (ROS YAML or wean.dat) and measure the overlay.

    The built map (any frame) is laid onto the given map by a global SE(2) search; the result
    is the transform and the fraction of the built map's occupied cells within --tolerance of
    a given wall cell.

    \b
    Example:
      smartloc map build ../shared/data/laser/cmu-wean/robotdata1.log.gz --out runs/wean
      smartloc map overlay runs/wean/map.yaml ../shared/data/laser/cmu-wean/wean.dat.gz \\
          --image runs/wean/overlay.png
    """
    from smartloc.errors import OutputFileError, UserError
    from smartloc.mapping.overlay import OverlayOptions, overlay_maps, render_overlay
    from smartloc.maps.formats import load_map
    from smartloc.maps.image_map import write_image

    if image is not None and image.exists() and not force:
        raise OutputFileError(
            f"{image} exists; nothing was written (hint: choose another --image, or pass --force)"
        )
    built = load_map(built_file)
    given = load_map(given_file)
    try:
        result = overlay_maps(built, given, OverlayOptions(tolerance=tolerance))
    except ValueError as exc:
        raise UserError(f"{built_file} on {given_file}: {exc}") from None
    if image is not None:
        write_image(image, render_overlay(built, given, result))
    data = {"built": str(built_file), "given": str(given_file), **result.to_dict()}
    failed = min_fraction is not None and result.fraction_within < min_fraction
    if fmt == "json":
        emit_json(data)
    else:
        t = result.transform
        out_console().print(
            f"{result.fraction_within:.1%} of {result.built_cells} occupied cells within"
            f" {tolerance * 100:g} cm of a wall (median {result.median_distance * 100:.1f} cm);"
            f" built frame at x={t.x:.2f} m, y={t.y:.2f} m, θ={data['transform']['theta_deg']:.2f}°"
            " in the given map"
        )
    if failed:
        ctx.exit(EXIT_CHECK_FAILED)
