"""The ``lem`` localizer and ``lem_monitor``: a distribution over subdivisions every cycle.

The localizer keeps the sonar ring readings (and, optionally, the laser scans) of the last
``window_s`` seconds with their odometry poses. At each update it chains them into the current
robot frame, runs one LEM matching step (:func:`smartloc_lem.match.match`) and one Bayes step
over the subdivisions: the prediction with the transition matrix from the odometer travel
since the previous update (Eq. 5–6), the update with the normalised ``p_rpt·p_2d`` (Eq. 7),
and ``P_final`` with the direction rate (Eq. 8). The estimate is the most probable
subdivision's centroid with the heading of its best 2DSM angle; its covariance is that of a
uniform position over the subdivision's bounding box. Figures: ``lem_p_best`` (``P_final`` of
the best subdivision), ``lem_best`` (its index), ``lem_stable_cycles`` (updates it has stayed
the best) and ``lem_located`` (1 when ``lem_p_best ≥ locate_threshold`` for at least
``stable_cycles`` updates, else 0). While located, the estimate's ``region`` is the located
subdivision (its id and polygon), which the ``seed`` behaviour passes on to MCL; with
``region: posterior`` it is a :class:`SubdivisionPosterior`: the most probable subdivision
with, as weighted parts, the fewest most probable subdivisions holding ``posterior_mass`` of
``P_final`` (at most ``posterior_max_parts``), so MCL is seeded in each in proportion to its
probability.

``lem_monitor`` raises ``SubdivisionLocated`` on every cycle in which a localizer reports
``lem_located = 1`` (a level, not an edge: the net decides what to do with it).
"""

from __future__ import annotations

import logging
import math
from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field, model_validator

from smartloc.errors import PluginError
from smartloc.hookspecs import (
    CycleView,
    Estimate,
    MonitorOutput,
    Region,
    SampleMode,
    SetupContext,
)
from smartloc.io.records import LaserScan
from smartloc.se2 import Pose2D, inverse, transform_points
from smartloc.sim.sensors import SonarMount
from smartloc.sources import Frame
from smartloc_lem.bayes import (
    BayesOptions,
    final_probability,
    predict,
    transition_matrix,
    update,
)
from smartloc_lem.lemset import LemOptions, LemSet, load_lemset
from smartloc_lem.match import match
from smartloc_lem.views import describe_ring, ring_mismatch

__all__ = [
    "LemLocalizer",
    "LemLocalizerOptions",
    "LemMonitor",
    "LemMonitorOptions",
    "SubdivisionPosterior",
    "create_localizer",
    "create_monitor",
    "posterior_parts",
    "world_lemset",
]

FloatArray = npt.NDArray[np.float64]


class LemLocalizerOptions(BaseModel):
    """Options of the ``lem`` localizer."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    lemset: str | None = Field(
        None,
        description="LEM set file from 'smartloc lem build' (relative to the config file).",
    )
    world: str | None = Field(
        None,
        description=(
            "Instead of a LEM set file: a bundled world name or world file (relative to the"
            " config file) whose subdivisions are built at start-up, as 'smartloc lem build'"
            " builds them (7-9 s CPU for office_floor; kept in the LEM set cache, see 'cache')."
        ),
    )
    build_seed: int = Field(
        0, ge=0, description="Seed of the LEM set built from 'world' (as 'lem build --seed')."
    )
    view_mounts: tuple[SonarMount, ...] | None = Field(
        None,
        min_length=1,
        description=(
            "With 'world': the robot's sonar ring the viewpoint templates are drawn with, each"
            " sonar's mounting pose {x_m, y_m, theta_deg} in the robot frame (the simulator's"
            " sonar.mounts; as 'lem build --sonar-mounts'); none: the even ring at the"
            " robot's centre [G]."
        ),
    )
    view_headings: int | None = Field(
        None,
        ge=1,
        description=(
            "With view_mounts: robot headings, evenly spread, whose sweeps of the ring are"
            " pooled into each viewpoint's template (as 'lem build --view-headings');"
            " none: LemOptions' 24 [G, measured: docs/lem.md]."
        ),
    )
    cache: bool = Field(
        True,
        description=(
            "With 'world': keep the built LEM set in a file cache and reuse it at the next"
            " start (keyed by the world's geometry, build_seed, the LEM options and the"
            " builder's version; docs/lem.md); false builds it at every start."
        ),
    )
    cache_dir: str | None = Field(
        None,
        description=(
            "Folder of that cache (relative to the config file); default"
            " $SMARTLOC_CACHE_DIR/lemsets, else ~/.cache/smartloc/lemsets"
            " ($XDG_CACHE_HOME respected)."
        ),
    )
    sensor: Literal["sonar", "laser", "both"] = Field(
        "sonar", description="Which readings build the CLEM [S sonar; laser optional]."
    )
    window_s: float = Field(2.0, gt=0, description="Accumulation window, seconds [G].")
    sonar_max_range_m: float = Field(5.0, gt=0, description="Sonar no-return range, m [S].")
    locate_threshold: float = Field(
        0.5, gt=0, le=1, description="Located needs P_final of the best at least this [G]."
    )
    stable_cycles: int = Field(3, ge=1, description="...for this many updates in a row [G].")
    update_every_s: float = Field(
        0.0,
        ge=0,
        description=(
            "Run the matching and Bayes step at most once per this many seconds, the first"
            " this long after the first reading (0: at every update) [G]. With window_s the"
            " steps see (nearly) independent readings instead of counting one window many"
            " times."
        ),
    )
    first_step_s: float | None = Field(
        None,
        gt=0,
        description=(
            "With update_every_s: the first matching step this many seconds after the first"
            " reading (an earlier first guess from a shorter accumulation); none: update_every_s"
            " [G]."
        ),
    )
    region: Literal["best", "posterior"] = Field(
        "best",
        description=(
            "What a located estimate's region is: 'best', the most probable subdivision;"
            " 'posterior', that subdivision with the fewest most probable subdivisions holding"
            " posterior_mass of P_final as weighted parts (MCL is seeded in each in proportion"
            " to its probability) [G]."
        ),
    )
    posterior_mass: float = Field(
        0.95,
        gt=0,
        le=1,
        description="With region: posterior, the share of P_final the parts hold (fraction) [G].",
    )
    posterior_max_parts: int | None = Field(
        None,
        ge=1,
        description=(
            "With region: posterior, at most this many parts (the most probable; P_final is"
            " flat after a short window, so posterior_mass alone may keep most of the map);"
            " none: as many as posterior_mass needs [G]."
        ),
    )
    use_orientation: bool = Field(True, description="Use p_dir in Eq. (8).")
    bayes: BayesOptions = Field(default_factory=BayesOptions)
    ring_tolerance_m: float = Field(
        0.02,
        ge=0,
        description="A reading's sonar may sit this far from the set's ring's, metres [G].",
    )
    ring_tolerance_deg: float = Field(
        2.0, ge=0, description="...and face this far from its heading, degrees [G]."
    )
    ring_mismatch: Literal["warn", "error"] = Field(
        "warn",
        description=(
            "Readings of another sonar ring than the LEM set's templates were drawn with:"
            " 'warn' logs a warning once and matches them (Pioneer readings matched the centre"
            " ring's set as well as their own ring's on office_floor, docs/lem.md); 'error'"
            " raises a PluginError once (a LocalizerFault) and ignores those readings."
        ),
    )

    @model_validator(mode="after")
    def _one_lemset(self) -> LemLocalizerOptions:
        if (self.lemset is None) == (self.world is None):
            raise ValueError(
                "give exactly one of 'lemset' (a file from 'smartloc lem build') and 'world'"
                " (a world whose LEM set is built at start-up)"
            )
        if self.world is None and (self.view_mounts, self.view_headings) != (None, None):
            raise ValueError(
                "view_mounts and view_headings shape the LEM set built from 'world'; a"
                " 'lemset' file keeps the ring it was built with (rebuild it with 'smartloc"
                " lem build WORLD --out SET.npz --sonar-mounts SIM.yaml', or give 'world')"
            )
        if self.view_headings is not None and self.view_mounts is None:
            raise ValueError(
                "view_headings needs view_mounts: only a mounted ring is swept at several"
                " headings (the even ring at the centre is the same at every heading)"
            )
        return self

    def world_lem_options(self) -> LemOptions:
        """The options the LEM set of ``world`` is built with (the ring ones set, else defaults).

        ``lem build WORLD --sonar-mounts SIM.yaml --view-headings N`` builds with the same.
        """
        return LemOptions(
            view_mounts=self.view_mounts,
            **({} if self.view_headings is None else {"view_headings": self.view_headings}),
        )


@dataclass(frozen=True, eq=False)
class SubdivisionPosterior(Region):
    """A located region with LEM's posterior: the best subdivision and the weighted parts.

    ``id`` and ``polygon`` are the most probable subdivision's (a consumer that does not know
    parts seeds there); ``parts`` are the fewest most probable subdivisions holding the
    localizer's ``posterior_mass`` of ``P_final`` (at most ``posterior_max_parts``), most
    probable first, and ``part_weights`` their ``P_final`` (not renormalised). MCL and the seed
    behaviour read them as a ``smartloc.hookspecs.WeightedRegions``.
    """

    parts: tuple[Region, ...]
    part_weights: FloatArray


def posterior_parts(final: FloatArray, mass: float) -> npt.NDArray[np.int64]:
    """Indices of the fewest most probable entries holding at least ``mass`` of ``final``.

    Args:
        final: ``(M,)`` probabilities (any non-negative weights; normalised here).
        mass: The share to hold, in (0, 1].

    Returns:
        The indices, most probable first (ties: the lower index first); at least one.
    """
    p = np.asarray(final, dtype=np.float64)
    total = float(p.sum())
    order = np.argsort(-p, kind="stable")
    if total <= 0 or not np.isfinite(total):
        return order[:1].astype(np.int64)
    held = np.cumsum(p[order]) / total
    count = int(np.searchsorted(held, mass - 1e-12)) + 1
    return order[: min(count, len(p))].astype(np.int64)


class LemLocalizer:
    """Global localization over the convex subdivisions of a LEM set."""

    def __init__(
        self, options: LemLocalizerOptions, lemset: LemSet, log: logging.Logger | None = None
    ) -> None:
        self.options = options
        self.lemset = lemset
        self._log = log or logging.getLogger("smartloc.plugin.lem")
        self._ring_ok: FloatArray | None = None  # the last ring found to match
        self._ring_bad: FloatArray | None = None  # the last ring found not to match
        m = len(lemset)
        self.probability: FloatArray = np.full(m, 1.0 / m)
        self.final: FloatArray = np.full(m, 1.0 / m)
        self._heading: FloatArray = np.zeros(m)
        self._readings: deque[tuple[float, FloatArray, FloatArray]] = deque()
        self._odom = np.zeros(3)
        self._time = 0.0
        self._travel = 0.0
        self._best = -1
        self._stable = 0
        self._last_step: float | None = None
        self._stepped = False  # a matching step has run (the first one waits first_step_s)
        lo = np.array([p.min(axis=0) for p in lemset.polygons])
        hi = np.array([p.max(axis=0) for p in lemset.polygons])
        self._var_xy = (hi - lo) ** 2 / 12.0

    def _add(self, time: float, odom: FloatArray, local: FloatArray, ranges: FloatArray) -> None:
        self._readings.append((time, transform_points(odom, local), ranges))
        while self._readings and self._readings[0][0] < time - self.options.window_s:
            self._readings.popleft()

    def predict(self, motion: Pose2D, frame: Frame) -> None:
        """Keep every sonar ring reading of the frame and the odometer travel.

        Each reading is placed with its own geometry and odometry: sonar ``i``'s return is
        ``mounts[i] ⊕ (range, 0)`` in the robot frame at the reading's time, carried into the
        odom frame by the odometry pose of that time (the frame's, when the reading has none).
        Returns at or beyond the reading's ``max_range`` or ``sonar_max_range_m`` are dropped.
        The first reading of each ring is checked against the ring the set's templates were
        drawn with (:meth:`_ring_matches`, ``ring_mismatch``).
        """
        self._travel += math.hypot(motion.x, motion.y)
        self._odom = frame.odometry.as_array()
        self._time = frame.time
        if self.options.sensor not in ("sonar", "both"):
            return
        for reading in frame.sonar:
            if not self._ring_matches(reading.mounts):
                continue
            local, ranges = reading.points(self.options.sonar_max_range_m)
            odom = self._odom if reading.odometry is None else reading.odometry.as_array()
            self._add(reading.timestamp, odom, local, ranges)

    def _ring_matches(self, mounts: FloatArray) -> bool:
        """Whether readings of this ring may be matched against the set (checked once per ring).

        Per-viewpoint templates are drawn with one ring geometry (``LemOptions.view_mounts``);
        the paper's TLEMs (``walls``, ``visible``) do not depend on it.

        Raises:
            PluginError: The first reading of a ring that does not match, with
                ``ring_mismatch: error`` (later readings of that ring are ignored).
        """
        for known, verdict in ((self._ring_ok, True), (self._ring_bad, False)):
            if known is not None and known.shape == mounts.shape and np.array_equal(known, mounts):
                return verdict
        opts = self.lemset.options
        wrong = (
            None
            if opts.tlem_source != "viewpoints"
            else ring_mismatch(
                opts.view_mount_poses(),
                mounts,
                self.options.ring_tolerance_m,
                self.options.ring_tolerance_deg,
            )
        )
        if wrong is None:
            self._ring_ok = np.array(mounts)
            return True
        message = (
            f"lem: the sonar readings' ring ({describe_ring(mounts)}) is not the ring the LEM"
            f" set {self.lemset.name!r} was drawn with ({describe_ring(opts.view_mount_poses())}):"
            f" {wrong}. Rebuild the set with the robot's ring: smartloc lem build WORLD --out"
            " SET.npz --sonar-mounts SIM.yaml (the sonar: block of 'smartloc sim --options')"
            " and give it as 'lemset', or give a 'world:' localizer the ring as 'view_mounts'"
            " (docs/lem.md, 'The sonar ring of the templates')"
        )
        if self.options.ring_mismatch == "warn":
            self._ring_ok = np.array(mounts)
            self._log.warning(
                "%s; matching them anyway (ring_mismatch: warn; error refuses them)", message
            )
            return True
        self._ring_bad = np.array(mounts)
        raise PluginError(message + "; its readings are ignored")

    def update(self, scan: LaserScan, world_map: Any) -> None:
        """One LEM matching step and one Bayes step over the subdivisions."""
        if self.options.sensor in ("laser", "both"):
            r = np.asarray(scan.ranges, dtype=np.float64)
            a = scan.angle_min + scan.angle_increment * np.arange(len(r))
            ok = np.isfinite(r) & (r > 0) & (r < scan.max_range)
            local = np.column_stack([r[ok] * np.cos(a[ok]), r[ok] * np.sin(a[ok])])
            local = transform_points(scan.laser_offset.as_array(), local)
            self._add(self._time, self._odom, local, r[ok])
        if not self._readings:
            return
        if self._last_step is None:
            self._last_step = self._readings[0][0]
            if self.options.update_every_s > 0:
                return
        elif self._time - self._last_step < self._interval() - 1e-9:
            return
        self._stepped = True
        self._last_step = self._time
        pts = np.vstack([p for _t, p, _r in self._readings])
        ranges = np.concatenate([r for _t, _p, r in self._readings])
        current = transform_points(inverse(self._odom), pts)
        step = match(
            self.lemset,
            current,
            ranges,
            bayes=self.options.bayes,
            use_orientation=self.options.use_orientation,
        )
        t = transition_matrix(self.lemset.distances, self._travel, self.options.bayes)
        self._travel = 0.0
        self.probability = update(predict(self.probability, t), step.likelihood)
        self.final = (
            final_probability(self.probability, step.p_dir, self.options.bayes)
            if self.options.use_orientation
            else self.probability
        )
        self._heading = step.heading
        best = int(np.argmax(self.final))
        self._stable = self._stable + 1 if best == self._best else 1
        self._best = best

    def _interval(self) -> float:
        """Seconds from the last step (or the first reading) to the next matching step."""
        first = self.options.first_step_s
        if not self._stepped and first is not None and self.options.update_every_s > 0:
            return first
        return self.options.update_every_s

    def _region(self, j: int) -> Region:
        """The located region: subdivision ``j``, with the posterior's parts when asked."""
        ids, polygons = self.lemset.ids, self.lemset.polygons
        if self.options.region == "best":
            return Region(ids[j], polygons[j])
        picked = posterior_parts(self.final, self.options.posterior_mass)
        # j is the located (stable) subdivision: first, whatever the latest posterior's order,
        # and the cap holds with it (posterior_max_parts in all).
        picked = np.concatenate([[j], picked[picked != j]])[: self.options.posterior_max_parts]
        return SubdivisionPosterior(
            ids[j],
            polygons[j],
            parts=tuple(Region(ids[i], polygons[i]) for i in picked),
            part_weights=np.asarray(self.final[picked], dtype=np.float64),
        )

    def estimate(self) -> Estimate:
        """The most probable subdivision's centroid, with the distribution's figures."""
        j = self._best if self._best >= 0 else int(np.argmax(self.final))
        cx, cy = self.lemset.centroids[j]
        cov = np.diag([self._var_xy[j, 0], self._var_xy[j, 1], math.radians(5.0) ** 2])
        p_best = float(self.final[j])
        located = (
            self._best >= 0
            and p_best >= self.options.locate_threshold
            and self._stable >= self.options.stable_cycles
        )
        return Estimate(
            pose=Pose2D(float(cx), float(cy), float(self._heading[j])),
            covariance=cov,
            figures={
                "lem_p_best": p_best,
                "lem_best": float(j),
                "lem_stable_cycles": float(self._stable),
                "lem_located": 1.0 if located else 0.0,
            },
            region=self._region(j) if located else None,
        )

    def subdivision(self) -> str:
        """Name of the currently most probable subdivision."""
        return self.lemset.ids[self._best if self._best >= 0 else int(np.argmax(self.final))]

    def set_sample_mode(self, mode: SampleMode) -> None:
        """The LEM localizer has no samples; nothing to switch."""

    def anchor(self, pose: Pose2D, covariance: FloatArray) -> None:
        """Put all the probability on the subdivision holding ``pose`` (a known fix)."""
        inside = [j for j, p in enumerate(self.lemset.polygons) if _inside(p, (pose.x, pose.y))]
        if inside:
            self.probability = np.zeros(len(self.lemset))
            self.probability[inside[0]] = 1.0
            self.final = self.probability.copy()
        del covariance


def _inside(poly: FloatArray, point: tuple[float, float]) -> bool:
    x, y = point
    x0, y0 = poly[:, 0], poly[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    crosses = (y0 > y) != (y1 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xi = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
    return bool(np.count_nonzero(crosses & (x < xi)) % 2 == 1)


def world_lemset(
    world_name: str,
    build_seed: int = 0,
    base_dir: Path | None = None,
    cache_dir: Path | None = None,
    options: LemOptions | None = None,
) -> LemSet:
    """The LEM set of a world's subdivisions, built as ``smartloc lem build`` builds it.

    Args:
        world_name: A bundled world name or a world file (relative to ``base_dir``).
        build_seed: The build's seed (``lem build --seed``).
        base_dir: Folder a relative world file resolves against (default: the current one).
        cache_dir: Read the set from this LEM set cache when it is there, else build it and
            store it there (:mod:`smartloc_lem.cache`; the key covers ``options``); ``None``
            always builds.
        options: How the set is built (e.g. the robot's sonar ring,
            :meth:`LemLocalizerOptions.world_lem_options`); ``None``: the default
            :class:`~smartloc_lem.lemset.LemOptions`, as ``lem build`` without options.

    Returns:
        The LEM set.

    Raises:
        ConfigError: The world cannot be loaded.
        PluginError: The world has no subdivisions.
    """
    from smartloc_lem.cache import cached_world_lemset

    if options is None or options == LemOptions():
        options = None  # the default set, keyed and built exactly as 'lem build' without options
    return cached_world_lemset(world_name, build_seed, base_dir, cache_dir, options).lemset


def create_localizer(options: LemLocalizerOptions, context: SetupContext) -> LemLocalizer:
    """Factory of the ``lem`` localizer.

    Loads the LEM set file ``lemset`` (relative to the config's folder), or the LEM set of
    ``world`` with the ring options (``view_mounts``, ``view_headings``): from the LEM set
    cache (``cache``, ``cache_dir``), else built at start-up.

    Raises:
        LemSetFileError: The LEM set file is missing or damaged.
        ConfigError: The world cannot be loaded.
        PluginError: The world has no subdivisions.
    """
    if options.world is not None:
        from smartloc_lem.cache import resolve_cache_dir

        cache_dir = resolve_cache_dir(options.cache, options.cache_dir, context.base_dir)
        lemset = world_lemset(
            options.world,
            options.build_seed,
            context.base_dir,
            cache_dir,
            options.world_lem_options(),
        )
        return LemLocalizer(options, lemset, context.log)
    path = Path(str(options.lemset))
    if not path.is_absolute():
        path = context.base_dir / path
    return LemLocalizer(options, load_lemset(path), context.log)


class LemMonitorOptions(BaseModel):
    """Options of ``lem_monitor``."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    localizer: str = Field("lem", description="Config name of the lem localizer to watch.")


class LemMonitor:
    """Raises ``SubdivisionLocated`` while the watched localizer reports ``lem_located = 1``."""

    def __init__(self, options: LemMonitorOptions) -> None:
        self.options = options

    def evaluate(self, view: CycleView) -> MonitorOutput:
        """The event of this cycle, and the watched figures."""
        est = view.estimates.get(self.options.localizer)
        if est is None:
            return MonitorOutput()
        figures = {k: float(v) for k, v in est.figures.items() if k.startswith("lem_")}
        events = ("SubdivisionLocated",) if figures.get("lem_located", 0.0) >= 1.0 else ()
        return MonitorOutput(events=events, figures=figures)


def create_monitor(options: LemMonitorOptions, context: SetupContext) -> LemMonitor:
    """Factory of ``lem_monitor``."""
    del context
    return LemMonitor(options)
