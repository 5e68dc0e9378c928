"""``smartloc lem build`` and ``smartloc lem render``: the offline LEM set of seed 000."""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

import click

from smartloc.cli._common import emit_json, format_option, out_console
from smartloc.cli.lem_cache_cmd import lem_cache

__all__ = ["lem"]


@click.group()
def lem() -> None:
    """LEM global localization: build and draw the offline LEM set, manage its cache (docs/lem.md).

    \b
    Examples:
      smartloc lem build office_floor --out office.npz
      smartloc lem render office.npz --out office_lem.png
      smartloc lem cache list
    """


@lem.command("build")
@click.argument("world_name", metavar="WORLD")
@click.option("--out", "out", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="LEM set file to write (.npz).")  # fmt: skip
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
              help="Seeds the simulated corner measurements.")  # fmt: skip
@click.option("--cell", "cell_m", type=click.FloatRange(min=0, min_open=True), default=0.1,
              show_default=True, help="Template cell size, metres [G].")  # fmt: skip
@click.option("--size", type=click.IntRange(min=8, max=1024), default=128, show_default=True,
              help="Template side D in cells (even) [G].")  # fmt: skip
@click.option("--circle-scale", type=click.FloatRange(min=0, min_open=True), default=1.0,
              show_default=True, help="c in r = c·√a [G].")  # fmt: skip
@click.option("--source", type=click.Choice(["viewpoints", "walls", "visible"]),
              default="viewpoints", show_default=True,
              help="Templates per viewpoint [G], the paper's TLEM from the walls, or one TLEM "
                   "from the union of views [G].")  # fmt: skip
@click.option("--spacing", "spacing_m", type=click.FloatRange(min=0, min_open=True),
              default=0.3, show_default=True,
              help="Viewpoint grid pitch for --source viewpoints, metres [G].")  # fmt: skip
@click.option("--sonar-mounts", "sonar_file", type=click.Path(dir_okay=False, path_type=Path),
              default=None,
              help="Draw the viewpoint templates with this robot's sonar ring: a simulator "
                   "options file (sonar: mounts:, as 'smartloc sim --options'); default: an "
                   "even ring at the robot's centre.")  # fmt: skip
@click.option("--view-headings", type=click.IntRange(min=1), default=None,
              help="With --sonar-mounts: robot headings whose sweeps are pooled into each "
                   "viewpoint's template [default: 24].")  # fmt: skip
@click.option("--overwrite", "--force", "overwrite", is_flag=True, help="Replace an existing file.")
@click.option("--no-cache", is_flag=True,
              help="Build even when the LEM set cache holds the set, and do not cache it "
                   "(the cache: docs/lem.md).")  # fmt: skip
@format_option
def build(
    world_name: str,
    out: Path,
    seed: int,
    cell_m: float,
    size: int,
    circle_scale: float,
    source: str,
    spacing_m: float,
    sonar_file: Path | None,
    view_headings: int | None,
    overwrite: bool,
    no_cache: bool,
    fmt: str,
) -> None:
    """Build the target LEM of every convex subdivision of a world and store them.

    WORLD is a bundled world name or a world file. The set is kept in the LEM set cache
    (docs/lem.md); building the same set again copies it from there (--no-cache builds).
    The templates are drawn with the robot's sonar ring when --sonar-mounts names it (the
    lem localizer refuses readings of another ring).

    \b
    Examples:
      smartloc lem build office_floor --out office.npz
      smartloc lem build office_floor --out pioneer.npz --sonar-mounts pioneer_sim.yaml
      smartloc lem build my_world.yaml --out my.npz --cell 0.2 --size 96 --format json
    """
    import numpy as np

    from smartloc.bench.lem import lemset_for_world, read_sonar_ring, world_geometry
    from smartloc.errors import ConfigError, Diagnostic, OutputFileError
    from smartloc.sim.world import load_world
    from smartloc_lem.cache import cached_lemset, default_cache_dir
    from smartloc_lem.lemset import LemOptions, save_lemset
    from smartloc_lem.template import TemplateOptions
    from smartloc_lem.views import describe_ring

    if out.suffix != ".npz":
        raise OutputFileError(f"{out}: a LEM set is an .npz file; name it e.g. {out.stem}.npz")
    if out.exists() and not overwrite:
        raise OutputFileError(f"{out} exists; pass --overwrite to replace it")
    if size % 2:
        raise click.BadParameter(f"the template side must be even, got {size}", param_hint="--size")
    mounts = read_sonar_ring(sonar_file) if sonar_file is not None else None
    if sonar_file is not None and source != "viewpoints":
        raise click.BadParameter(
            f"the sonar ring draws the viewpoint templates; --source {source} does not use it"
            " (leave --sonar-mounts out, or build --source viewpoints)",
            param_hint="--sonar-mounts",
        )
    if view_headings is not None and mounts is None:
        raise click.BadParameter(
            "only a mounted ring is swept at several headings; give --sonar-mounts with a ring"
            " that is not the even ring at the centre",
            param_hint="--view-headings",
        )
    world = load_world(world_name)
    if not world.cells:
        raise ConfigError(
            [
                Diagnostic(
                    message=f"world {world.name!r} has no convex subdivisions",
                    file=world.source,
                    hint="add a 'subdivisions:' block (free_space: or a list of polygons)",
                )
            ]
        )
    options = LemOptions(
        template=TemplateOptions(size=size, cell_m=cell_m),
        circle_scale=circle_scale,
        tlem_source=source,
        viewpoint_spacing_m=spacing_m,
        view_mounts=mounts,
        **({} if view_headings is None else {"view_headings": view_headings}),
    )
    got = cached_lemset(
        world_geometry(world),
        options,
        seed,
        None if no_cache else default_cache_dir(),
        lambda: lemset_for_world(world, seed, options),
    )
    lemset = got.lemset
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(suffix=".npz", dir=out.parent)
    os.close(fd)
    try:
        if got.path is not None:  # the cache file is this set's file: copy its bytes
            shutil.copyfile(got.path, tmp)
        else:
            save_lemset(lemset, tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    info = {
        "world": world.name,
        "output": str(out),
        "subdivisions": len(lemset),
        "template": {"size": size, "cell_m": cell_m},
        "rotations": options.rotations,
        "source": source,
        "templates": len(lemset.views),
        "sonar_ring": describe_ring(options.view_mount_poses()),
        "view_headings": options.view_headings if mounts is not None else None,
        "occupied_cells": [int(n) for n in np.count_nonzero(lemset.rasters, axis=(1, 2))],
        "from_cache": got.loaded,
    }
    if fmt == "json":
        emit_json(info)
    else:
        out_console().print(
            f"wrote {out}: {len(lemset)} target LEMs of {world.name} "
            f"({size}×{size} template, {cell_m:g} m cells, {options.rotations} rotations; "
            f"{len(lemset.views)} matched templates, source {source}; sonar ring: "
            f"{describe_ring(options.view_mount_poses())})"
            + (" from the LEM set cache" if got.loaded else "")
        )


def _draw(lemset: Any, output: Path, template: str | None) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.patches import Circle, Polygon

    ncols = 2 if template else 1
    fig, axes = plt.subplots(1, ncols, figsize=(11 if template else 8, 5), squeeze=False)
    ax = axes[0, 0]
    for cid, poly, feats, centre in zip(
        lemset.ids, lemset.polygons, lemset.features, lemset.centres, strict=True
    ):
        ax.add_patch(Polygon(poly, closed=True, fill=False, ec="0.6", lw=0.6, ls="--"))
        for x, y, r in feats.discs:
            ax.add_patch(Circle((x, y), r, fc="tab:red", ec="none", alpha=0.5))
        for x0, y0, r0, x1, y1, r1 in feats.capsules:
            d = np.array([x1 - x0, y1 - y0])
            n = np.hypot(*d)
            if n == 0:
                continue
            perp = np.array([-d[1], d[0]]) / n
            quad = [
                (x0 + perp[0] * r0, y0 + perp[1] * r0),
                (x1 + perp[0] * r1, y1 + perp[1] * r1),
                (x1 - perp[0] * r1, y1 - perp[1] * r1),
                (x0 - perp[0] * r0, y0 - perp[1] * r0),
            ]
            ax.add_patch(Polygon(quad, closed=True, fc="tab:blue", ec="none", alpha=0.35))
        ax.text(*centre, cid, ha="center", va="center", fontsize=7)
    if len(lemset.views) > len(lemset):
        vp = lemset.views.points
        ax.plot(vp[:, 0], vp[:, 1], ".", color="tab:green", ms=2, label="viewpoints")
        ax.legend(loc="upper right", fontsize=7)
    allp = np.vstack(lemset.polygons)
    pad = 1.0
    ax.set_xlim(allp[:, 0].min() - pad, allp[:, 0].max() + pad)
    ax.set_ylim(allp[:, 1].min() - pad, allp[:, 1].max() + pad)
    ax.set_aspect("equal")
    ax.set_title(f"{lemset.name}: LEMs (circles: maximum error circles, bands: connections)")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if template:
        j = lemset.index(template)
        half = lemset.options.template.extent_m / 2
        ax2 = axes[0, 1]
        ax2.imshow(lemset.rasters[j], origin="lower", cmap="Greys",
                   extent=(-half, half, -half, half))  # fmt: skip
        ax2.set_title(f"{template} in the {lemset.options.template.size}² background template")
        ax2.set_xlabel("x from P_b (m)")
    fig.tight_layout()
    fig.savefig(output, dpi=130)
    plt.close(fig)


@lem.command("render")
@click.argument("lemset_path", metavar="LEMSET", type=click.Path(path_type=Path))
@click.option("--out", "out", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="Image to write (.png, .svg or .pdf).")  # fmt: skip
@click.option("--template", "template", default=None, metavar="ID",
              help="Also show this subdivision's TLEM in the background template.")  # fmt: skip
@click.option(
    "--overwrite", "--force", "overwrite", is_flag=True, help="Replace the image if it exists."
)
@format_option
def render(lemset_path: Path, out: Path, template: str | None, overwrite: bool, fmt: str) -> None:
    """Draw a LEM set like the paper's Fig. 2: every subdivision's circles and connections.

    \b
    Examples:
      smartloc lem render office.npz --out office_lem.png
      smartloc lem render office.npz --out e4.png --template E4
    """
    from smartloc.errors import OutputFileError, UnknownNameError
    from smartloc_lem.lemset import load_lemset

    if out.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise OutputFileError(f"{out}: write a .png, .svg or .pdf image")
    if out.exists() and not overwrite:
        raise OutputFileError(
            f"{out} exists; nothing was written (hint: choose another --out, or pass --overwrite)"
        )
    lemset = load_lemset(lemset_path)
    if template is not None and template not in lemset.ids:
        raise UnknownNameError(
            f"{lemset_path}: no subdivision {template!r}; it has {', '.join(lemset.ids)}"
        )
    _draw(lemset, out, template)
    if fmt == "json":
        emit_json({"lemset": str(lemset_path), "output": str(out), "subdivisions": len(lemset)})
    else:
        out_console().print(f"wrote {out} ({lemset.name}, {len(lemset)} subdivisions)")


lem.add_command(lem_cache)
