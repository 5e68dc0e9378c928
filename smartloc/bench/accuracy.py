"""``smartloc bench accuracy``: the localization bars on the real logs, sensor models side by side.

Every case is a :func:`smartloc.runs.replay.replay` of a shared log through the whole
smart-localization cycle (MCL, dead reckoning, monitors, net, behaviours), with the robot
config of the log (``configs/replay_intel.yaml``, ``configs/replay_wean.yaml``) and only the
primary localizer's sensor model changed between the models:

- ``plain``: a plain likelihood-field filter (1,000 tracking / 20,000 global particles, 60
  beams, sigma_hit 0.1 m, the default motion noise, no tempering, no refinement), the scale
  the issue quotes;
- ``likelihood_field``: the shipped config;
- ``agreement``: the shipped config with the estimate refinement by beam agreement
  (``refine: {method: agreement}``, ``smartloc_mcl.refine``);
- ``risf`` / ``risf_asf``: the paper's RISF and RISF x ASF weights on the same config, ray
  cast with a 90-heading lookup table.

Cases: *Intel tracking* (the whole log, start at the first GMapping pose); *Intel global* (an
unknown start at ``starts`` scans spread evenly over the log, 60 scans each); *Wean global*
(``robotdata1``, no ground truth: after the first absolute pose, the share of scans whose
reliability at the estimate is at least 80 %, and the absolute (and, separately, odometry)
poses published outside the map's free space), on two maps: the given ``wean.dat`` (10 cm,
the paper-style map) and a 5 cm map that :func:`build_wean_map` builds from the other log,
``robotdata2``, in a temporary folder (the map the robot's own laser agrees with; it judges
the bar). With ``wean_checks`` the built case adds a cross-check (``robotdata2`` on a map
built from ``robotdata1``) and the self-referential upper bound (``robotdata1`` on its own
map). Every Wean case also reports the *reliability ceiling*: on every
``CeilingSearch.every``-th scan after convergence, the highest reliability of any pose near
the published one (:func:`best_reliability_near`), which bounds what any filter could reach
with that map and rule.
Bars (the issue's) are judged for the shipped model; exit 1 when one fails.
"""

from __future__ import annotations

import math
import tempfile
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click
import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field

from smartloc.bench._timing import result_envelope
from smartloc.cli._common import EXIT_CHECK_FAILED, emit_json, format_option, out_console
from smartloc.errors import UserError
from smartloc.se2 import compose, wrap_angle

if TYPE_CHECKING:
    from smartloc.io.records import LaserScan
    from smartloc.maps.grid import OccupancyGrid
    from smartloc.maps.raycast import RayCaster

__all__ = [
    "MODELS",
    "CeilingSearch",
    "best_reliability_near",
    "build_wean_map",
    "command",
    "later_scan_figures",
    "registered_reference",
    "run_accuracy_bench",
    "wean_bar",
]

_ROOT = Path(__file__).resolve().parents[2]
_DATA = _ROOT.parent / "shared" / "data" / "laser"

#: The RISF models ray cast with a 90-heading lookup table capped at 30 m (built in about 5 s
#: on the Intel map; docs/benchmarks.md).
_LUT: dict[str, Any] = {
    "raycast_method": "lut",
    "raycast_theta_bins": 90,
    "raycast_lut_max_range": 30.0,
}

#: Primary-localizer options of each compared model (merged into the log's config).
MODELS: dict[str, dict[str, Any]] = {
    "plain": {
        "sensor_model": "likelihood_field",
        "tracking_samples": 1000,
        "global_samples": 20000,
        "beams": 60,
        "likelihood_field": {"sigma_hit": 0.1},
        "motion": {"alpha1": 0.05, "alpha2": 0.05, "alpha3": 0.05, "alpha4": 0.05},
        "global_tempering": 1.0,
        "refine_steps": None,
    },
    "likelihood_field": {},
    "agreement": {"refine": {"method": "agreement"}},
    "risf": {"sensor_model": "risf", **_LUT},
    "risf_asf": {"sensor_model": "risf_asf", **_LUT},
}

#: The shipped model, whose figures the bars judge.
SHIPPED = "likelihood_field"
GLOBAL_WITHIN_SCANS = 60


class CeilingSearch(BaseModel):
    """The local search of :func:`best_reliability_near`: a coarse, then a fine pose grid."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    coarse_m: float = Field(0.6, gt=0, description="Coarse grid half-width in x and y, metres.")
    coarse_step_m: float = Field(0.1, gt=0, description="Coarse grid step in x and y, metres.")
    coarse_deg: float = Field(6.0, ge=0, description="Coarse grid half-width in heading, deg.")
    coarse_step_deg: float = Field(1.0, gt=0, description="Coarse heading step, degrees.")
    fine_m: float = Field(0.08, ge=0, description="Fine grid half-width in x and y, metres.")
    fine_step_m: float = Field(0.02, gt=0, description="Fine grid step in x and y, metres.")
    fine_deg: float = Field(1.0, ge=0, description="Fine grid half-width in heading, degrees.")
    fine_step_deg: float = Field(0.2, gt=0, description="Fine heading step, degrees.")
    tolerance: float = Field(
        0.10, gt=0, description="A beam agrees when |z - ẑ| < tolerance x ẑ (fraction) [S]."
    )
    every: int = Field(30, ge=1, description="Wean case: search every n-th later scan.")


def _offsets(half_m: float, step_m: float, half_deg: float, step_deg: float) -> npt.NDArray[Any]:
    n_xy = round(half_m / step_m)
    n_th = round(half_deg / step_deg)
    xy = np.arange(-n_xy, n_xy + 1) * step_m
    th = np.radians(np.arange(-n_th, n_th + 1) * step_deg)
    gx, gy, gt = np.meshgrid(xy, xy, th, indexing="ij")
    return np.stack([gx.ravel(), gy.ravel(), gt.ravel()], axis=1)


def _agreement(
    raycaster: RayCaster, scan: LaserScan, poses: npt.NDArray[Any], tolerance: float
) -> npt.NDArray[np.float64]:
    z = np.asarray(scan.ranges, dtype=np.float64)
    returned = np.isfinite(z) & (z > 0) & (z < scan.max_range)
    lasers = compose(poses, np.asarray(scan.laser_offset, dtype=np.float64))
    zh = np.asarray(raycaster.ranges(lasers, scan.angles, scan.max_range), dtype=np.float64)
    agree = (np.abs(z - zh) < tolerance * zh) & returned
    return np.asarray(agree.sum(axis=1) / max(1, int(returned.sum())), dtype=np.float64)


def best_reliability_near(
    raycaster: RayCaster,
    scan: LaserScan,
    pose: npt.ArrayLike,
    search: CeilingSearch | None = None,
) -> tuple[float, npt.NDArray[np.float64]]:
    """The highest reliability of any pose on a coarse-then-fine grid around ``pose``.

    The reliability is the filter's: the share of the returned beams (finite, positive, below
    the maximum range) with ``|z - ẑ| < tolerance * ẑ``, ray cast from the laser pose (the
    robot pose composed with the scan's ``laser_offset``).

    Args:
        raycaster: Expected ranges in the map.
        scan: The measured scan.
        pose: ``(x, y, theta)`` robot pose to search around, metres and radians.
        search: Grid sizes and the tolerance; the defaults when omitted.

    Returns:
        ``(reliability, robot pose)`` of the best pose found (the first one on ties).
    """
    s = search or CeilingSearch()
    p = np.asarray(pose, dtype=np.float64).reshape(3)
    coarse = p + _offsets(s.coarse_m, s.coarse_step_m, s.coarse_deg, s.coarse_step_deg)
    r = _agreement(raycaster, scan, coarse, s.tolerance)
    centre = coarse[int(np.argmax(r))]
    fine = centre + _offsets(s.fine_m, s.fine_step_m, s.fine_deg, s.fine_step_deg)
    r = _agreement(raycaster, scan, fine, s.tolerance)
    best = fine[int(np.argmax(r))].copy()
    best[2] = float(wrap_angle(best[2]))
    return float(r.max()), best


def _need(path: Path) -> Path:
    if not path.is_file():
        raise UserError(f"{path} is missing; bench accuracy needs the shared logs (see README)")
    return path


def _intel(**kw: Any) -> Any:
    from smartloc.runs.replay import ReplayOptions

    return ReplayOptions(
        log=_need(_DATA / "intel-910-raw.clf.gz"),
        reference=_need(_DATA / "intel-910-gmapping.tum.gz"),
        config=_ROOT / "configs" / "replay_intel.yaml",
        **kw,
    )


def _tracking(model: dict[str, Any], seed: int) -> dict[str, Any]:
    from smartloc.runs.replay import replay

    s = replay(_intel(primary_options=model, seed=seed)).summary
    pos = s["position_error_m"]
    return {
        "position_error_m": pos,
        "heading_error_deg": s["heading_error_deg"],
        "wrong_absolute_poses": s["wrong_absolute_poses"],
        "pose_source_share": s["pose_source_share"],
        "ms_per_cycle": s["ms_per_cycle"],
        "passed": pos is not None
        and pos["median"] <= 0.04
        and pos["p95"] <= 0.10
        and pos["max"] <= 0.30
        and s["wrong_absolute_poses"] == 0,
    }


def _global(model: dict[str, Any], starts: int, seed: int) -> dict[str, Any]:
    from smartloc.runs.replay import replay

    n_scans = 910
    first = [round(i * (n_scans - GLOBAL_WITHIN_SCANS) / starts) for i in range(starts)]
    runs = []
    for start in first:
        s = replay(
            _intel(
                primary_options=model,
                seed=seed,
                global_localization=True,
                start_scan=start,
                max_scans=GLOBAL_WITHIN_SCANS,
            )
        ).summary
        conv = s["converged_after_scans"]
        err = s["error_at_convergence_m"]
        runs.append(
            {
                "start_scan": start,
                "converged_after_scans": conv,
                "error_at_convergence_m": err,
                "wrong_absolute_poses": s["wrong_absolute_poses"],
                "localized": conv is not None and err is not None and err < 0.3,
            }
        )
    localized = sum(r["localized"] for r in runs)
    wrong = sum(int(r["wrong_absolute_poses"] or 0) for r in runs)
    need = math.ceil(0.8 * starts)
    return {
        "starts": starts,
        "localized_within_60_scans": localized,
        "wrong_absolute_poses_total": wrong,
        "scans_to_convergence": [r["converged_after_scans"] for r in runs],
        "runs": runs,
        "passed": localized >= need and wrong == 0,
    }


def _ceiling(
    grid: Any, log: Path, later: list[dict[str, Any]], start_scan: int = 0
) -> dict[str, Any]:
    """The best reachable reliability near the published pose on every n-th later scan."""
    from smartloc.io.robot_log import read_log
    from smartloc.maps.raycast import make_raycaster

    search = CeilingSearch()
    scans = read_log(log).scans
    raycaster = make_raycaster(grid, "edt")
    picked = [c for c in later[:: search.every] if c["pose"] is not None]
    best = np.array(
        [
            best_reliability_near(raycaster, scans[start_scan + c["cycle"]], c["pose"], search)[0]
            for c in picked
        ]
    )
    if not best.size:
        return {"scans": 0}
    return {
        "scans": int(best.size),
        "every": search.every,
        "median": float(np.median(best)),
        "p10": float(np.percentile(best, 10)),
        "max": float(best.max()),
        "at_least_80_share": float(np.mean(best >= 0.8)),
    }


def build_wean_map(
    log: Path,
    out: Path,
    *,
    resolution: float = 0.05,
    trajectory: Path | None = None,
    start_scan: int = 0,
    max_scans: int | None = None,
) -> dict[str, Any]:
    """Build a map from a Wean log and write it as a ROS map, like ``smartloc map build``.

    The builder runs with the ``map build`` defaults (scan registration, modified HIMM); no
    line detector is attached because without ``--features`` the Hough gate's decision only
    moves the mapping net's method token and never changes the map (the map is byte for byte
    the one ``smartloc map build LOG --out DIR`` writes).

    Args:
        log: The log (``robotdata2.log.gz`` for the built-map case).
        out: The ``map.yaml`` to write (its ``map.pgm`` beside it); overwritten.
        resolution: Cell size, metres.
        trajectory: Also write the registered pose of every scan there (TUM).
        start_scan: Skip the first scans (``map build --start-scan``).
        max_scans: Use at most this many scans from ``start_scan`` on (``--max-scans``).

    Returns:
        ``{"log", "start_scan", "scans", "accepted", "discarded", "resolution_m", "seconds"}``.
    """
    from smartloc.io.robot_log import read_log
    from smartloc.mapping import MapBuilder, MapBuilderOptions
    from smartloc.maps.himm import HimmOptions
    from smartloc.maps.ros_map import write_ros_map

    started = time.perf_counter()
    builder = MapBuilder(
        MapBuilderOptions(himm=HimmOptions(method="modified", resolution=resolution))
    )
    end = None if max_scans is None else start_scan + max_scans
    builder.add_all(read_log(_need(log)).scans[start_scan:end])
    write_ros_map(builder.grid.to_occupancy_grid(), out, overwrite=True)
    if trajectory is not None:
        from smartloc.io.tum import write_tum

        write_tum(trajectory, *builder.trajectory(), comment=f"registered poses of {log.name}")
    summary = builder.summary()
    return {
        "log": log.name,
        "start_scan": start_scan,
        "scans": summary["scans"],
        "accepted": summary["accepted"],
        "discarded": summary["discarded"],
        "resolution_m": resolution,
        "seconds": round(time.perf_counter() - started, 3),
    }


def registered_reference(
    trajectory: Path, built_map: Path, target_map: Path, out: Path
) -> dict[str, Any]:
    """Carry a log's registered trajectory into another map's frame: a reference without truth.

    The map built from the log (:func:`build_wean_map`) is laid onto ``target_map`` by
    :func:`smartloc.mapping.overlay.overlay_maps`; the same transform carries every registered
    pose. It is the log's own scan registration, independent of the localizer, so a published
    pose far from it is a wrong fix (or a registration or overlay error: the overlay's
    near-wall fraction is returned to judge that).

    Args:
        trajectory: The registered poses (TUM), in the built map's frame.
        built_map: The map built from the same log.
        target_map: The map the log is localized on.
        out: The TUM file to write, in ``target_map``'s frame.

    Returns:
        The overlay figures (:meth:`OverlayResult.to_dict`).
    """
    from smartloc.io.tum import read_tum, write_tum
    from smartloc.mapping.overlay import overlay_maps
    from smartloc.maps.formats import load_map

    fit = overlay_maps(load_map(built_map), load_map(target_map))
    poses = read_tum(trajectory)
    carried = compose(np.asarray(fit.transform, dtype=np.float64), poses.poses)
    carried[:, 2] = wrap_angle(carried[:, 2])
    write_tum(
        out,
        poses.timestamps,
        carried,
        comment=f"{trajectory.name} carried into the frame of {target_map.name}",
    )
    return fit.to_dict()


def _published_reliability(figures: Mapping[str, Any]) -> float:
    """The reliability at the published pose: after an agreement refinement, its own figure."""
    if "reliability_published" in figures:
        return float(figures["reliability_published"])
    return float(figures.get("reliability", 0.0))


def later_scan_figures(
    cycles: Sequence[Mapping[str, Any]], converged_after: int | None, grid: OccupancyGrid
) -> dict[str, Any]:
    """The Wean bar's figures over the cycles from the first absolute pose on.

    Args:
        cycles: Replay cycle records (``figures.reliability``, ``pose``, ``pose_source``).
        converged_after: The 1-based cycle of the first absolute pose; None if there was none.
        grid: The map the run localized on; its free cells are the free space.

    Returns:
        ``later_scans`` (counted from the converging scan), ``reliability_at_least_80_share``
        and ``reliability_median`` (None without later scans; a cycle without a reliability
        counts as 0), and the published poses outside free space (outside the grid, or on an
        occupied or unknown cell) by source, ``localizer`` and ``odometry``.
    """
    later = [] if converged_after is None else list(cycles[converged_after - 1 :])
    rel = np.array([_published_reliability(c["figures"]) for c in later])
    own = np.array([float(c["figures"].get("reliability", 0.0)) for c in later])
    off_free = {"localizer": 0, "odometry": 0}
    for c in later:
        if c["pose"] is None or c["pose_source"] not in off_free:
            continue
        rc = grid.world_to_cell(np.asarray(c["pose"][:2]))
        inside = bool(grid.contains_cell(rc))
        if not inside or not bool(grid.free[int(rc[0]), int(rc[1])]):
            off_free[c["pose_source"]] += 1
    return {
        "later_scans": len(later),
        "reliability_at_least_80_share": float(np.mean(rel >= 0.8)) if rel.size else None,
        "reliability_median": float(np.median(rel)) if rel.size else None,
        "filter_reliability_at_least_80_share": float(np.mean(own >= 0.8)) if own.size else None,
        "absolute_poses_outside_free_space": off_free["localizer"],
        "odometry_poses_outside_free_space": off_free["odometry"],
    }


def wean_bar(
    log: Path,
    map_path: Path,
    model: dict[str, Any],
    seed: int,
    *,
    config: Path | None = None,
    ceiling: bool = True,
    reference: Path | None = None,
    start_scan: int = 0,
    max_scans: int | None = None,
) -> dict[str, Any]:
    """The issue's Wean bar for one log on one map: a global replay, then the later scans.

    Args:
        log: The Wean log to localize (``robotdata1.log.gz`` for the bar).
        map_path: The map to localize on (``wean.dat.gz`` or a built ROS map).
        model: Primary-localizer options merged into the config.
        seed: The replay's seed.
        config: Robot config; ``configs/replay_wean.yaml`` when omitted.
        ceiling: Also search the reliability ceiling (:func:`best_reliability_near`).
        reference: A reference trajectory in the map's frame (:func:`registered_reference`);
            only compared, never given to the localizer.
        start_scan: Skip the first scans of the log (``replay --start-scan``).
        max_scans: Replay at most this many scans (``replay --max-scans``).

    Returns:
        The map and log names, the scans, the convergence, :func:`later_scan_figures`, the
        ``reliability_ceiling`` (``{"scans": 0}`` when not searched), with a reference the
        ``position_error_m`` of the absolute poses and the ``wrong_absolute_poses`` (more than
        0.5 m off), the pose-source shares, the replay's seconds and ``passed`` (the bar as
        the issue states it: at least 80 % on at least 90 % of the later scans and no
        absolute pose outside free space).
    """
    from smartloc.maps.formats import load_map
    from smartloc.runs.replay import ReplayOptions, replay

    result = replay(
        ReplayOptions(
            log=_need(log),
            map=_need(map_path),
            config=config or _ROOT / "configs" / "replay_wean.yaml",
            reference=reference,
            global_localization=True,
            primary_options=model,
            seed=seed,
            start_scan=start_scan,
            max_scans=max_scans,
        )
    )
    grid = load_map(map_path)
    conv = result.summary["converged_after_scans"]
    figures = later_scan_figures(result.cycles, conv, grid)
    later = [] if conv is None else list(result.cycles[conv - 1 :])
    share = figures["reliability_at_least_80_share"]
    return {
        "log": log.name,
        "map": map_path.name,
        "start_scan": start_scan,
        "scans": result.summary["cycles"],
        "converged_after_scans": conv,
        **figures,
        "reliability_ceiling": _ceiling(grid, log, later, start_scan) if ceiling else {"scans": 0},
        "position_error_m": result.summary["position_error_m"],
        "wrong_absolute_poses": result.summary["wrong_absolute_poses"],
        "pose_source_share": result.summary["pose_source_share"],
        "replay_seconds": result.summary["seconds"],
        "passed": share is not None
        and share >= 0.9
        and figures["absolute_poses_outside_free_space"] == 0,
    }


def _wean(model: dict[str, Any], seed: int) -> dict[str, Any]:
    """robotdata1 on the given ``wean.dat`` (the paper-style map), with its registered reference."""
    folder = _DATA / "cmu-wean"
    log1, given = folder / "robotdata1.log.gz", folder / "wean.dat.gz"
    with tempfile.TemporaryDirectory(prefix="smartloc-wean-") as tmp:
        t = Path(tmp)
        build_wean_map(log1, t / "robotdata1.yaml", trajectory=t / "robotdata1.tum")
        fit = registered_reference(
            t / "robotdata1.tum", t / "robotdata1.yaml", given, t / "ref.tum"
        )
        out = wean_bar(log1, given, model, seed, reference=t / "ref.tum")
    out["reference"] = {"from": "robotdata1 registered, laid onto wean.dat", **fit}
    return out


def _wean_built(model: dict[str, Any], seed: int, *, checks: bool) -> dict[str, Any]:
    """robotdata1 on a 5 cm map built from robotdata2 (and, with ``checks``, the others).

    The maps are built into a temporary folder and removed afterwards. The reference of every
    case is the localized log's own registered trajectory carried into the map's frame
    (:func:`registered_reference`; the identity for the self map). ``checks`` adds the
    cross-check (robotdata2 on a map built from robotdata1) and the self-referential upper
    bound (robotdata1 on its own map), which never judge the bar.
    """
    folder = _DATA / "cmu-wean"
    log1, log2 = folder / "robotdata1.log.gz", folder / "robotdata2.log.gz"
    config = _ROOT / "configs" / "replay_wean.yaml"
    with tempfile.TemporaryDirectory(prefix="smartloc-wean-") as tmp:
        t = Path(tmp)
        map1, map2 = t / "robotdata1.yaml", t / "robotdata2.yaml"
        built2 = build_wean_map(log2, map2, trajectory=t / "robotdata2.tum")
        built1 = build_wean_map(log1, map1, trajectory=t / "robotdata1.tum")
        fit = registered_reference(t / "robotdata1.tum", map1, map2, t / "ref1_in_2.tum")
        out: dict[str, Any] = {"map_build": built2}
        out.update(wean_bar(log1, map2, model, seed, config=config, reference=t / "ref1_in_2.tum"))
        out["reference"] = {"from": "robotdata1 registered, laid onto the robotdata2 map", **fit}
        if checks:
            fit2 = registered_reference(t / "robotdata2.tum", map2, map1, t / "ref2_in_1.tum")
            cross = wean_bar(
                log2, map1, model, seed, config=config, ceiling=False, reference=t / "ref2_in_1.tum"
            )
            cross["reference"] = {
                "from": "robotdata2 registered, laid onto the robotdata1 map",
                **fit2,
            }
            self_map = wean_bar(
                log1, map1, model, seed, config=config, reference=t / "robotdata1.tum"
            )
            self_map["reference"] = {"from": "robotdata1 registered, its own frame"}
            for case in (cross, self_map):
                case["map_build"] = built1
                case["judges_the_bar"] = False
            out["cross_check"] = cross
            out["self_map_upper_bound"] = self_map
    return out


#: The same-day splits of robotdata1 (713 scans): the robot drives the corridor out from the
#: side room to its east end (scans 0-224), back west past the side room (225-424), to the
#: west end and back (425-712). Each split maps one part and localizes globally on another
#: part that drives the same corridor: ``(name, map scans, localized scans)`` as
#: ``(start, count)``, count None = to the end.
WEAN_SPLITS: tuple[tuple[str, tuple[int, int | None], tuple[int, int | None]], ...] = (
    ("later_part_map", (225, None), (0, 225)),
    ("earlier_part_map", (0, 225), (225, 200)),
)


def _wean_split(model: dict[str, Any], seed: int) -> dict[str, Any]:
    """robotdata1 on maps built from another part of robotdata1 (:data:`WEAN_SPLITS`).

    Same-day maps that are not self-referential: the localized scans never went into the
    map. The reference is robotdata1's whole registered trajectory carried into each split
    map's frame (:func:`registered_reference`). They never judge the bar: each localizes a
    part of the log, not the whole log.
    """
    log1 = _DATA / "cmu-wean" / "robotdata1.log.gz"
    config = _ROOT / "configs" / "replay_wean.yaml"
    out: dict[str, Any] = {}
    with tempfile.TemporaryDirectory(prefix="smartloc-wean-") as tmp:
        t = Path(tmp)
        whole = t / "robotdata1.yaml"
        build_wean_map(log1, whole, trajectory=t / "robotdata1.tum")
        for name, (m_start, m_count), (l_start, l_count) in WEAN_SPLITS:
            split_map = t / f"{name}.yaml"
            built = build_wean_map(log1, split_map, start_scan=m_start, max_scans=m_count)
            ref = t / f"{name}.tum"
            fit = registered_reference(t / "robotdata1.tum", whole, split_map, ref)
            case = wean_bar(
                log1,
                split_map,
                model,
                seed,
                config=config,
                reference=ref,
                start_scan=l_start,
                max_scans=l_count,
            )
            case["map_build"] = built
            case["reference"] = {
                "from": "robotdata1 registered (all scans), laid onto the split map",
                **fit,
            }
            case["judges_the_bar"] = False
            out[name] = case
    return out


def run_accuracy_bench(
    models: list[str],
    global_models: list[str],
    *,
    starts: int,
    wean: bool,
    seed: int,
    wean_built: bool = True,
    wean_checks: bool = False,
    wean_split: bool = False,
) -> dict[str, Any]:
    """Run the cases for the given models (see the module docstring).

    Args:
        models: Models of the Intel tracking case.
        global_models: Models of the Intel global and the Wean cases.
        starts: Intel global starts.
        wean: Run the Wean cases.
        seed: Seed of every replay.
        wean_built: With ``wean``, also the built-map case (robotdata1 on a map built from
            robotdata2), which then judges the Wean bar.
        wean_checks: With ``wean_built``, the cross-check and the self-map upper bound.
        wean_split: With ``wean``, also the same-day split maps (:func:`_wean_split`).

    Returns:
        ``{"tracking": {model: ...}, "global": {model: ...}, "wean": {model: ...},
        "wean_built": {model: ...}, "wean_split": {model: ...}, "bars_passed": bool |
        None}`` (None when the shipped model was not run). The Wean bar is judged on the
        built map when it ran, else on ``wean.dat``; the split maps never judge it.
    """
    out: dict[str, Any] = {
        "tracking": {},
        "global": {},
        "wean": {},
        "wean_built": {},
        "wean_split": {},
    }
    for name in models:
        out["tracking"][name] = _tracking(MODELS[name], seed)
    for name in global_models:
        out["global"][name] = _global(MODELS[name], starts, seed)
        if wean:
            out["wean"][name] = _wean(MODELS[name], seed)
            if wean_built:
                out["wean_built"][name] = _wean_built(MODELS[name], seed, checks=wean_checks)
            if wean_split:
                out["wean_split"][name] = _wean_split(MODELS[name], seed)
    judged = ("tracking", "global", "wean_built" if out["wean_built"] else "wean")
    verdicts = [out[case][SHIPPED]["passed"] for case in judged if SHIPPED in out[case]]
    out["bars_passed"] = all(verdicts) if verdicts else None
    return out


@click.command("accuracy")
@click.option(
    "--model",
    "models",
    multiple=True,
    type=click.Choice(list(MODELS)),
    default=tuple(MODELS),
    show_default=True,
    help="Models for Intel tracking (repeatable).",
)
@click.option(
    "--global-model",
    "global_models",
    multiple=True,
    type=click.Choice(list(MODELS)),
    default=("plain", "likelihood_field"),
    show_default=True,
    help="Models for the global cases (repeatable).",
)
@click.option("--starts", type=click.IntRange(min=1), default=20, show_default=True)
@click.option("--wean/--no-wean", default=True, show_default=True, help="CMU Wean cases.")
@click.option(
    "--wean-built/--no-wean-built",
    default=True,
    show_default=True,
    help="Wean on a map built from robotdata2 (in a temporary folder); it judges the bar.",
)
@click.option(
    "--wean-checks/--no-wean-checks",
    default=False,
    show_default=True,
    help="Also robotdata2 on a map from robotdata1, and robotdata1 on its own map (an upper "
    "bound, never the bar).",
)
@click.option(
    "--wean-split/--no-wean-split",
    default=False,
    show_default=True,
    help="Also robotdata1 on same-day maps built from another part of robotdata1 (scans "
    "0-224 on a map of 225-712, and 225-424 on a map of 0-224); never the bar.",
)
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True)
@format_option
def command(
    models: tuple[str, ...],
    global_models: tuple[str, ...],
    starts: int,
    wean: bool,
    wean_built: bool,
    wean_checks: bool,
    wean_split: bool,
    seed: int,
    fmt: str,
) -> None:
    """Localization accuracy on the real logs, sensor models side by side (slow: minutes).

    Exits 1 when a bar fails for the shipped model (Intel tracking median <= 0.04 m, p95 <=
    0.10 m, max <= 0.30 m, no wrong absolute pose; Intel global: 16 of 20 starts absolute
    within 60 scans below 0.3 m, no wrong absolute pose; Wean: reliability >= 80 % on 90 % of
    the scans after convergence, never outside free space, judged on a 5 cm map built from
    robotdata2 in a temporary folder; wean.dat is reported beside it).

    \b
    Example:
      smartloc bench accuracy --format json > accuracy.json
      smartloc bench accuracy --model likelihood_field --global-model likelihood_field --no-wean
      smartloc bench accuracy --model likelihood_field --global-model likelihood_field \\
          --starts 1 --wean-checks --format json
      smartloc bench accuracy --model likelihood_field --global-model likelihood_field \\
          --starts 1 --no-wean-built --wean-split --format json
    """
    results = run_accuracy_bench(
        list(models),
        list(global_models),
        starts=starts,
        wean=wean,
        seed=seed,
        wean_built=wean_built,
        wean_checks=wean_checks,
        wean_split=wean_split,
    )
    envelope = result_envelope(
        "accuracy",
        results,
        params={
            "models": list(models),
            "global_models": list(global_models),
            "starts": starts,
            "wean": wean,
            "wean_built": wean_built,
            "wean_checks": wean_checks,
            "wean_split": wean_split,
            "seed": seed,
        },
        notes=[
            "bars are judged for the shipped model (likelihood_field)",
            "the Wean bar is judged on the map built from robotdata2 when it ran",
        ],
    )
    if fmt == "json":
        emit_json(envelope)
    else:
        console = out_console()
        for name, r in results["tracking"].items():
            p = r["position_error_m"]
            console.print(
                f"Intel tracking {name:>16}: median {p['median']:.3f} m, p95 {p['p95']:.3f} m, "
                f"max {p['max']:.3f} m, wrong {r['wrong_absolute_poses']}"
            )
        for name, r in results["global"].items():
            console.print(
                f"Intel global   {name:>16}: {r['localized_within_60_scans']}/{r['starts']} "
                f"localized, wrong absolute poses {r['wrong_absolute_poses_total']}"
            )
        for name, r in results["wean"].items():
            _print_wean(console, f"Wean global    {name:>16} on wean.dat", r)
        for name, r in results["wean_built"].items():
            _print_wean(console, f"Wean global    {name:>16} on the robotdata2 map", r)
            for key, label in (
                ("cross_check", "cross-check: robotdata2 on the robotdata1 map"),
                ("self_map_upper_bound", "upper bound: robotdata1 on its own map"),
            ):
                if key in r:
                    _print_wean(console, f"  {label}", r[key])
        for name, r in results["wean_split"].items():
            for key, case in r.items():
                _print_wean(console, f"Wean split     {name:>16} {key}", case)
    if results["bars_passed"] is False:
        raise SystemExit(EXIT_CHECK_FAILED)


def _print_wean(console: Any, label: str, r: Mapping[str, Any]) -> None:
    share = r["reliability_at_least_80_share"]
    console.print(
        f"{label}: converged after {r['converged_after_scans']}, reliability >= 80 % on "
        f"{'-' if share is None else f'{share:.3f}'} of later scans, "
        f"{r['absolute_poses_outside_free_space']} absolute poses outside free space, "
        f"{r['wrong_absolute_poses']} more than 0.5 m from the registered reference"
    )
    ceil = r["reliability_ceiling"]
    if ceil["scans"]:
        console.print(
            f"  best reliability near the published pose ({ceil['scans']} scans): "
            f"median {ceil['median']:.2f}, max {ceil['max']:.2f}, "
            f">= 80 % on {ceil['at_least_80_share']:.2f}"
        )
