"""The Monte Carlo localizer: a particle filter over (x, y, theta) on an occupancy grid.

Cycle: :meth:`MonteCarloLocalizer.predict` samples the odometry motion model for every
particle; :meth:`~MonteCarloLocalizer.update` weights them by the sensor model (RISF, RISF x
ASF on polygonal scans, or the likelihood field), and resamples (low variance) when the
effective sample size drops; :meth:`~MonteCarloLocalizer.estimate` reports the
maximum-probability sample (the paper's estimate) or the weighted mean, the covariance, and
the figures the smart-localization monitors read: v(s) in mm² and m², the reliability at the
estimate, the number of samples.

Sample regimes (the net's ``samples:`` action): *global* keeps ``global_samples`` and, at every
resampling, redraws ``global_injection`` of them uniformly over the map's free space, so a lost
or kidnapped robot is found again; *tracking* shrinks to ``tracking_samples`` and injects
nothing (unless augmented MCL's ``alpha_slow``/``alpha_fast`` ask for it). Every random draw
comes from the generator the runtime gives.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

from smartloc.errors import PluginError
from smartloc.hookspecs import Estimate, Region, SampleMode, SetupContext
from smartloc.io.records import LaserScan
from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.likelihood import LikelihoodField, likelihood_field
from smartloc.maps.raycast import RayCastOptions, make_raycaster
from smartloc.se2 import Pose2D, compose, inverse, wrap_angle
from smartloc.similarity import ASF_FLOOR, agreement_ratio, angle_similarity
from smartloc.sources import Frame
from smartloc_hough_gate.hough import HoughOptions, detect_lines
from smartloc_mcl.kernels import endpoint_log_table, endpoint_log_weights, risf_kernel
from smartloc_mcl.motion import sample_odometry_motion
from smartloc_mcl.options import MclOptions
from smartloc_mcl.refine import AgreementRefiner
from smartloc_mcl.region import RegionParts, region_parts, uniform_in_parts
from smartloc_mcl.resample import (
    effective_sample_size,
    kld_sample_count,
    low_variance_resample,
)

__all__ = ["MonteCarloLocalizer", "beam_subset"]

FloatArray = npt.NDArray[np.float64]


def beam_subset(n_beams: int, wanted: int) -> npt.NDArray[np.int64]:
    """Indices of ``wanted`` beams spread evenly over ``n_beams`` (all when fewer)."""
    if wanted >= n_beams:
        return np.arange(n_beams, dtype=np.int64)
    return np.unique(np.round(np.linspace(0, n_beams - 1, wanted)).astype(np.int64))


class MonteCarloLocalizer:
    """Particle filter localizer (implements :class:`smartloc.hookspecs.Localizer`).

    Args:
        options: Filter options.
        context: The runtime's setup context; ``context.world_map`` must be an occupancy grid.

    Raises:
        PluginError: No map, or a map without free space.
    """

    def __init__(self, options: MclOptions, context: SetupContext) -> None:
        grid = context.world_map
        if not isinstance(grid, OccupancyGrid):
            raise PluginError(
                "plugin 'mcl': the localizer needs a map; give the robot config a `map:` "
                "(ROS map yaml, PNG or wean.dat)"
            )
        self.options = options
        self.grid = grid
        self.rng = context.rng
        self.laser_offset = np.asarray(context.laser_offset, dtype=np.float64)
        self.raycaster = make_raycaster(
            grid,
            options.raycast_method,
            RayCastOptions(
                max_memory_mb=options.raycast_memory_mb,
                theta_bins=options.raycast_theta_bins,
                lut_max_range=options.raycast_lut_max_range,
            ),
        )
        self.field: LikelihoodField | None = None
        self._log_table: npt.NDArray[np.float32] | None = None
        self._log_outside = 0.0
        if options.sensor_model == "likelihood_field":
            self.field = likelihood_field(grid, options.likelihood_field)
            self._log_table, self._log_outside = endpoint_log_table(self.field)
        free = np.argwhere(grid.free)
        if len(free) == 0:
            raise PluginError("plugin 'mcl': the map has no free cell to place samples in")
        self._free_cells = free
        self._hough = HoughOptions()
        if options.injection_candidates > 1 and options.sensor_model != "likelihood_field":
            raise PluginError(
                "plugin 'mcl': injection_candidates > 1 scores the candidates on the likelihood "
                "field; set sensor_model: likelihood_field or injection_candidates: 1"
            )
        if options.seed_candidates > 1 and options.sensor_model != "likelihood_field":
            raise PluginError(
                "plugin 'mcl': seed_candidates > 1 scores the candidates on the likelihood "
                "field; set sensor_model: likelihood_field or seed_candidates: 1"
            )
        self._last_scan: tuple[FloatArray, FloatArray, FloatArray] | None = None
        self._augmented = options.alpha_slow > 0 and options.alpha_fast > 0
        self._w_started = False
        self._w_slow = 0.0
        self._w_fast = 0.0
        self._figures: dict[str, float] = {}
        self._best_zhat: tuple[FloatArray, FloatArray, FloatArray, float] | None = None
        self._posterior: tuple[FloatArray, FloatArray] | None = None
        self._refined: FloatArray | None = None
        # Estimate refinement by beam agreement (refine: method: agreement), see refine.py.
        self._agreement = (
            AgreementRefiner(grid, self.raycaster, options.refine)
            if options.refine.enabled
            else None
        )
        if options.refine_steps is not None and self._log_table is None:
            self._log_table, self._log_outside = endpoint_log_table(
                likelihood_field(grid, options.likelihood_field)
            )
        # A filter started at a known pose keeps tracking through the net's first
        # ``samples: global`` request (the start marking is "not yet localized" before any scan
        # was judged); from its first update on, every request is followed.
        self._hold_global = options.initial_pose is not None
        # The seeded region (its weighted polygons) global-mode injection favours, see
        # seed_in_region.
        self._region: RegionParts | None = None
        if options.initial_pose is not None:
            self.mode: SampleMode = "tracking"
            self.particles = self._around(
                np.asarray(options.initial_pose),
                np.asarray(options.initial_std),
                options.tracking_samples,
            )
        else:
            self.mode = "global"
            self.particles = self.uniform_samples(options.global_samples)
        self.weights = np.full(len(self.particles), 1.0 / len(self.particles))

    # ------------------------------------------------------------------ sampling helpers
    def uniform_samples(self, n: int) -> FloatArray:
        """``n`` poses uniform over the map's (observed) free cells, uniform heading."""
        pick = self._free_cells[self.rng.integers(0, len(self._free_cells), n)]
        jitter = self.rng.random((n, 2))
        uv = np.stack([pick[:, 1] + jitter[:, 0], pick[:, 0] + jitter[:, 1]], axis=-1)
        xy = self.grid.grid_to_world(uv)
        theta = self.rng.uniform(-math.pi, math.pi, n)
        return np.column_stack([xy, theta])

    def injected_samples(self, n: int) -> FloatArray:
        """``n`` new samples for injection: uniform, or the best-matching of more candidates.

        With ``injection_candidates`` k > 1 (likelihood field), ``k n`` uniform candidates are
        scored against the latest scan, tempered by ``global_tempering``, and ``n`` of them
        drawn by low-variance resampling in proportion to that score - the sensor-resetting
        idea (Lenser & Veloso 2000; Mixture-MCL, Thrun et al. 2001) on a uniform proposal, so
        a fresh sample lands where the scan fits instead of anywhere [G]. Before any scan, or
        with k = 1, the samples are plainly uniform.
        """
        k = self.options.injection_candidates
        if k == 1 or self._last_scan is None or n == 0:
            return self._injection_pool(n)
        candidates = self._injection_pool(k * n)
        z, angles, offset = self._last_scan
        log_w = self._tempering() * self._field_log_weights(compose(candidates, offset), z, angles)
        w = np.exp(log_w - log_w.max())
        picked = low_variance_resample(w / w.sum(), n, self.rng)
        return np.asarray(candidates[picked], dtype=np.float64)

    def _tempering(self) -> float:
        """Global-mode tempering factor: the seeded one while a seeded region is held."""
        o = self.options
        if self._region is not None and o.seeded_tempering is not None:
            return o.seeded_tempering
        return o.global_tempering

    def _injection_pool(self, n: int) -> FloatArray:
        """``n`` uniform poses: over the map, or the seeded share inside the seeded region."""
        share = self.options.seeded_injection_share
        if self._region is None or n == 0 or share == 0.0:
            return self.uniform_samples(n)
        inside = round(share * n)
        parts = [self.uniform_samples(n - inside)] if inside < n else []
        if inside:
            parts.append(uniform_in_parts(self._region, inside, self.rng, self.grid))
        return np.vstack(parts)

    def _around(self, pose: FloatArray, std: FloatArray, n: int) -> FloatArray:
        out = pose[None, :] + self.rng.normal(0.0, 1.0, (n, 3)) * std[None, :]
        out[:, 2] = wrap_angle(out[:, 2])
        return out

    def _max_range(self, scan: LaserScan) -> float:
        """Range at which a beam counts as no return (the sensor's, or a shorter table cap)."""
        cap = self.options.raycast_lut_max_range
        return float(scan.max_range) if cap is None else min(float(scan.max_range), cap)

    def _laser_offset_for(self, scan: LaserScan) -> FloatArray:
        own = np.asarray(scan.laser_offset, dtype=np.float64)
        return own if np.any(own != 0.0) else self.laser_offset

    # ------------------------------------------------------------------ Localizer protocol
    def predict(self, motion: Pose2D, frame: Frame) -> None:
        """Move every sample by a noisy copy of the odometry motion."""
        del frame
        self._posterior = None
        self._refined = None
        self.particles = sample_odometry_motion(
            self.particles, np.asarray(motion), self.options.motion, self.rng
        )

    def update(self, scan: LaserScan, world_map: Any) -> None:
        """Weight the samples by the scan, resample when needed, refresh the figures."""
        del world_map  # the grid given at set-up is the one ray casting was prepared for
        o = self.options
        idx = beam_subset(scan.n_beams, o.beams)
        z = np.asarray(scan.ranges[idx], dtype=np.float64)
        angles = scan.angles[idx]
        max_range = self._max_range(scan)
        offset = self._laser_offset_for(scan)
        laser_poses = compose(self.particles, offset)
        polygonal = False
        self._hold_global = False
        if self.field is not None:
            log_w = self._field_log_weights(laser_poses, z, angles)
            self._last_scan = (z, angles, offset)
            keep = np.isfinite(z) & (z > 0) & (z < o.likelihood_field.max_range)
            mean_lik = float(np.mean(np.exp(log_w / max(1, int(keep.sum())))))
            if self.mode == "global":
                log_w = self._tempering() * log_w
            zhat = None
        else:
            zhat = self.raycaster.ranges(laser_poses, angles, max_range)
            sim, count = risf_kernel(
                np.ascontiguousarray(z),
                np.ascontiguousarray(zhat),
                max_range,
                o.risf.sigma0,
                o.risf.sigma_per_metre,
                o.skip_max_range,
            )
            if self.mode == "global":
                exponent: float | FloatArray = o.risf.global_exponent
            else:
                exponent = o.risf.exponent if o.risf.exponent is not None else count
            log_w = exponent * np.log(sim + 1e-12)
            mean_lik = float(np.mean(sim))
            if o.sensor_model == "risf_asf":
                lines = detect_lines(scan, self._hough).lines
                polygonal = bool(lines)
                if polygonal:
                    log_w = log_w + self._log_asf(scan, laser_poses, log_w, lines)
        if self._augmented:
            if self._w_started:
                self._w_slow += o.alpha_slow * (mean_lik - self._w_slow)
                self._w_fast += o.alpha_fast * (mean_lik - self._w_fast)
            else:
                # Both averages start at the first match, not at 0: from 0 the slow average
                # needs hundreds of updates to reach the match level, and until then
                # ``w_fast > w_slow`` switches injection off exactly while the robot is lost.
                self._w_slow = self._w_fast = mean_lik
                self._w_started = True
        log_total = np.log(self.weights + 1e-300) + log_w
        w = np.exp(log_total - log_total.max())
        self.weights = w / w.sum()
        best = int(np.argmax(self.weights))
        ess = effective_sample_size(self.weights)
        self._figures = {"ess": ess, "polygonal": float(polygonal), "mean_similarity": mean_lik}
        if zhat is not None:
            self._best_zhat = (z, angles, np.asarray(zhat[best], dtype=np.float64), max_range)
        else:
            self._best_zhat = None
        self._refined = None
        if o.refine_steps is not None:
            self._refined = self._refine(self._estimate_pose(), scan, offset)
        if self.options.estimate == "mean" or self._best_zhat is None or self._refined is not None:
            pose = self._estimate_pose()
            zh = self.raycaster.ranges(compose(pose, offset)[None, :], angles, max_range)[0]
            self._best_zhat = (z, angles, np.asarray(zh, dtype=np.float64), max_range)
        # Reliability over the beams that returned: a no-return beam says nothing about the
        # pose (and reads as a disagreement wherever the map is closed by unknown cells) [G].
        returned = np.isfinite(z) & (z > 0) & (z < max_range)
        self._figures["reliability"] = (
            agreement_ratio(
                z[returned], self._best_zhat[2][returned], max_range, o.reliability_tolerance
            )
            if returned.any()
            else 0.0
        )
        if self._agreement is not None and (o.refine.modes == "all" or self.mode == "tracking"):
            self._publish_agreement_refined(scan, z, angles, max_range, offset, returned)
        # The belief after the measurement is the weighted set; resampling and injection only
        # prepare the next cycle, so the estimate and v(s) are taken before them.
        # Without injection (tracking, no augmented MCL) the resampled set describes the same
        # belief; with it (global mode, or augmented MCL in any mode) the uniform samples of
        # the next cycle must not count in the estimate, v(s) or a regime switch.
        if self.mode == "global" or self._augmented:
            self._posterior = (self.particles.copy(), self.weights.copy())
        doubted = self._doubted(z, angles, max_range, offset, returned)
        self._figures["doubted"] = float(doubted)
        if doubted or ess < o.resample_threshold * len(self.particles):
            self._resample(doubted)

    def _doubted(
        self,
        z: FloatArray,
        angles: FloatArray,
        max_range: float,
        offset: FloatArray,
        returned: npt.NDArray[np.bool_],
    ) -> bool:
        """Global mode: the belief is one the reliability test refuses (see ``doubt_at``)."""
        o = self.options
        if self.mode != "global" or o.doubt_injection == 0.0:
            return False
        if o.doubt_at == "estimate":
            reliability = self._figures["reliability"]
        else:
            best = self.particles[int(np.argmax(self.weights))]
            zh = self.raycaster.ranges(compose(best, offset)[None, :], angles, max_range)[0]
            zh = np.asarray(zh, dtype=np.float64)
            reliability = (
                agreement_ratio(z[returned], zh[returned], max_range, o.reliability_tolerance)
                if returned.any()
                else 0.0
            )
        if reliability >= o.doubt_reliability:
            return False
        cov = self.covariance()
        return float(cov[0, 0] + cov[1, 1]) < o.doubt_spread_m2

    def _refine(self, pose: FloatArray, scan: LaserScan, offset: FloatArray) -> FloatArray:
        """The estimate moved to the best likelihood-field score of all beams nearby.

        The paper's 27-candidate search (ALGORITHMS II.3) on the likelihood field: the
        3 x 3 x 3 grid of poses around the current one with steps ``refine_steps``; move to
        the best and repeat, halving the steps when the centre wins, until they fall below
        ``refine_min_steps`` or after ``refine_iterations`` rounds [G].
        """
        o = self.options
        assert o.refine_steps is not None
        z = np.asarray(scan.ranges, dtype=np.float64)
        angles = np.asarray(scan.angles, dtype=np.float64)
        steps = np.array([o.refine_steps[0], o.refine_steps[0], math.radians(o.refine_steps[1])])
        floor = np.array(
            [o.refine_min_steps[0], o.refine_min_steps[0], math.radians(o.refine_min_steps[1])]
        )
        grid = np.stack(np.meshgrid([-1, 0, 1], [-1, 0, 1], [-1, 0, 1], indexing="ij"), -1)
        grid = grid.reshape(-1, 3).astype(np.float64)
        centre = 13  # index of (0, 0, 0)
        best = np.asarray(pose, dtype=np.float64).copy()
        for _ in range(o.refine_iterations):
            candidates = best[None, :] + grid * steps[None, :]
            score = self._field_log_weights(compose(candidates, offset), z, angles)
            k = int(np.argmax(score))
            if k == centre or score[k] <= score[centre]:
                steps = steps / 2.0
                if np.all(steps < floor):
                    break
            else:
                best = candidates[k]
        best[2] = float(wrap_angle(best[2]))
        return best

    def _publish_agreement_refined(
        self,
        scan: LaserScan,
        z: FloatArray,
        angles: FloatArray,
        max_range: float,
        offset: FloatArray,
        returned: npt.NDArray[np.bool_],
    ) -> None:
        """Publish the estimate moved to the nearby pose where most beams agree (refine.py).

        ``reliability_published`` is the reliability at the published (refined) pose;
        ``reliability`` stays the filter's, at the estimate before this refinement, unless
        ``refine.reliability_at`` is ``published``: a refined wrong fix on a look-alike place
        agrees about as well as a right one, so the monitors judge the belief itself [G].
        With ``refine.shift_samples`` the samples follow by the same rigid correction.
        """
        assert self._agreement is not None
        o = self.options
        pose = self._estimate_pose()
        result = self._agreement.refine(
            pose, scan.ranges, scan.angles, offset, max_range, o.reliability_tolerance
        )
        zh = self.raycaster.ranges(compose(result.pose, offset)[None, :], angles, max_range)[0]
        zh = np.asarray(zh, dtype=np.float64)
        published = (
            agreement_ratio(z[returned], zh[returned], max_range, o.reliability_tolerance)
            if returned.any()
            else 0.0
        )
        self._figures["reliability_published"] = published
        self._figures["refine_shift_m"] = float(np.hypot(*(result.pose[:2] - pose[:2])))
        if o.refine.reliability_at == "published":
            self._figures["reliability"] = published
            self._best_zhat = (z, angles, zh, max_range)
        if o.refine.shift_samples:
            correction = compose(result.pose, inverse(pose))
            self.particles = compose(correction, self.particles)
            self.particles[:, 2] = wrap_angle(self.particles[:, 2])
        self._refined = result.pose

    def _field_log_weights(
        self, laser_poses: FloatArray, z: FloatArray, angles: FloatArray
    ) -> FloatArray:
        """Likelihood-field log weights of every laser pose (fused numba kernel)."""
        assert self._log_table is not None
        keep = np.isfinite(z) & (z > 0) & (z < self.options.likelihood_field.max_range)
        a = np.asarray(angles, dtype=np.float64)[keep]
        g = np.ascontiguousarray(self.grid.world_poses_to_grid(laser_poses))
        return np.asarray(
            endpoint_log_weights(
                g,
                np.ascontiguousarray(z[keep] / self.grid.resolution),
                np.cos(a),
                np.sin(a),
                self._log_table,
                self._log_outside,
            ),
            dtype=np.float64,
        )

    def _log_asf(
        self,
        scan: LaserScan,
        laser_poses: FloatArray,
        log_w: FloatArray,
        lines: tuple[Any, ...],
    ) -> FloatArray:
        """The log ASF of the best ``asf_top_k`` samples; the rest get the lowest of those."""
        o = self.options
        k = min(o.asf_top_k, len(laser_poses))
        top = np.argpartition(-log_w, k - 1)[:k]
        full = beam_subset(scan.n_beams, 181)
        angles = scan.angles[full]
        zhat = self.raycaster.ranges(laser_poses[top], angles, self._max_range(scan))
        sigma = math.radians(o.asf_sigma_deg)
        asf = np.empty(k)
        for i in range(k):
            simulated = LaserScan(
                timestamp=scan.timestamp,
                ranges=np.asarray(zhat[i], dtype=np.float64),
                angle_min=float(angles[0]),
                angle_increment=float(scan.angle_increment * (full[1] - full[0]))
                if len(full) > 1
                else scan.angle_increment,
                max_range=self._max_range(scan),
            )
            asf[i] = angle_similarity(lines, detect_lines(simulated, self._hough).lines, sigma)
        out = np.full(len(laser_poses), math.log(max(ASF_FLOOR, float(asf.min()))))
        out[top] = np.log(asf)
        return out

    def _resample(self, doubted: bool = False) -> None:
        o = self.options
        n_target = o.global_samples if self.mode == "global" else o.tracking_samples
        if o.kld.enabled:
            n_target = self._kld_count(n_target)
        idx = low_variance_resample(self.weights, n_target, self.rng)
        particles = self.particles[idx]
        inject = 0.0
        if self.mode == "global":
            inject = o.doubt_injection if doubted else o.global_injection
        if self._augmented and self._w_slow > 0:
            inject = max(inject, 1.0 - self._w_fast / self._w_slow)
        n_new = round(inject * n_target)
        if n_new:
            replace = self.rng.choice(n_target, n_new, replace=False)
            particles[replace] = self.injected_samples(n_new)
        self.particles = particles
        self.weights = np.full(n_target, 1.0 / n_target)

    def _kld_count(self, n_max: int) -> int:
        """Samples KLD-sampling asks for, from the bins the current belief occupies."""
        k = self.options.kld
        probe = self.particles[low_variance_resample(self.weights, n_max, self.rng)]
        bins = np.column_stack(
            [
                np.floor(probe[:, 0] / k.bin_xy),
                np.floor(probe[:, 1] / k.bin_xy),
                np.floor(probe[:, 2] / math.radians(k.bin_theta_deg)),
            ]
        ).astype(np.int64)
        _, first = np.unique(bins, axis=0, return_index=True)
        occupied = np.zeros(n_max, dtype=np.int64)
        occupied[np.sort(first)] = 1
        k_at = np.cumsum(occupied)
        for n in range(k.min_samples, n_max + 1):
            if n >= kld_sample_count(int(k_at[n - 1]), k.error, k.z):
                return n
        return n_max

    def _belief(self) -> tuple[FloatArray, FloatArray]:
        """The weighted samples of the current belief (before resampling after an update)."""
        if self._posterior is not None:
            return self._posterior
        return self.particles, self.weights

    def _estimate_pose(self) -> FloatArray:
        if self._refined is not None:
            return self._refined
        particles, w = self._belief()
        if self.options.estimate == "max_weight":
            return np.asarray(particles[int(np.argmax(w))], dtype=np.float64)
        return self._mean()

    def covariance(self) -> FloatArray:
        """``(3, 3)`` weighted covariance of the samples (heading deviations wrapped)."""
        particles, w = self._belief()
        d = particles - self._mean()[None, :]
        d[:, 2] = wrap_angle(d[:, 2])
        return np.asarray((d * w[:, None]).T @ d, dtype=np.float64)

    def _mean(self) -> FloatArray:
        particles, w = self._belief()
        xy = (particles[:, :2] * w[:, None]).sum(axis=0)
        theta = math.atan2(
            float((np.sin(particles[:, 2]) * w).sum()),
            float((np.cos(particles[:, 2]) * w).sum()),
        )
        return np.array([xy[0], xy[1], theta])

    def estimate(self) -> Estimate:
        """Pose (mean or max-probability sample), covariance, samples and figures.

        In global mode, after an update, these describe the weighted samples before
        resampling (the posterior): samples injected for the next cycle do not count in v(s).
        """
        cov = self.covariance()
        spread_m2 = float(cov[0, 0] + cov[1, 1])
        figures = dict(self._figures)
        figures.update(
            v_s_m2=spread_m2,
            v_s_mm2=spread_m2 * 1e6,
            n_samples=float(len(self.particles)),
            global_mode=float(self.mode == "global"),
        )
        particles, w = self._belief()
        return Estimate(
            pose=Pose2D.from_array(self._estimate_pose()),
            covariance=cov,
            samples=particles.copy(),
            weights=w.copy(),
            figures=figures,
        )

    def set_sample_mode(self, mode: SampleMode) -> None:
        """Switch regime: global grows the set with uniform samples; tracking shrinks it."""
        if mode == self.mode:
            return
        if mode == "global" and self._hold_global:
            return
        # continue from the belief after the last measurement (not the injected set)
        self.particles, self.weights = self._belief()
        self._posterior = None
        self._refined = None
        o = self.options
        self.mode = mode
        if mode == "tracking":
            self._region = None  # a later global regime searches the whole map again
        n = len(self.particles)
        if mode == "global" and n < o.global_samples:
            extra = self.injected_samples(o.global_samples - n)
            keep_mass = (
                n / o.global_samples if o.global_switch_keep is None else o.global_switch_keep
            )
            self.particles = np.vstack([self.particles, extra])
            self.weights = np.concatenate(
                [self.weights * keep_mass, np.full(len(extra), (1 - keep_mass) / len(extra))]
            )
        elif mode == "tracking" and n > o.tracking_samples:
            idx = low_variance_resample(self.weights, o.tracking_samples, self.rng)
            self.particles = self.particles[idx]
            self.weights = np.full(o.tracking_samples, 1.0 / o.tracking_samples)

    def anchor(self, pose: Pose2D, covariance: FloatArray) -> None:
        """Restart tracking around a known pose with the given covariance."""
        std = np.sqrt(np.clip(np.diag(np.asarray(covariance, dtype=np.float64)), 1e-8, None))
        self.mode = "tracking"
        self._region = None
        self._posterior = None
        self._refined = None
        self.particles = self._around(
            np.asarray(pose, dtype=np.float64), std, self.options.tracking_samples
        )
        self.weights = np.full(len(self.particles), 1.0 / len(self.particles))

    def _seeded_samples(self, parts: RegionParts, n: int) -> FloatArray:
        """``n`` samples of a seeding: uniform in the parts, or the best-fitting candidates.

        With ``seed_candidates`` k > 1 (likelihood field, after a scan), ``k n`` candidates
        are drawn uniformly in the parts, scored against the latest scan (tempered as in
        global mode) and ``n`` of them drawn by low-variance resampling in proportion to
        that score: sensor resetting (Lenser & Veloso 2000) with the region as its proposal.
        """
        k = self.options.seed_candidates
        if k == 1 or self._last_scan is None or self._log_table is None:
            return uniform_in_parts(parts, n, self.rng, self.grid)
        candidates = uniform_in_parts(parts, k * n, self.rng, self.grid)
        z, angles, offset = self._last_scan
        tempering = self.options.seeded_tempering or self.options.global_tempering
        log_w = tempering * self._field_log_weights(compose(candidates, offset), z, angles)
        w = np.exp(log_w - log_w.max())
        picked = low_variance_resample(w / w.sum(), n, self.rng)
        return np.asarray(candidates[picked], dtype=np.float64)

    def seed_in_region(self, region: Region) -> int:
        """Restart the belief uniformly inside ``region`` (free cells), uniform heading.

        A region with weighted parts (:class:`~smartloc.hookspecs.WeightedRegions`, e.g.
        LEM's posterior over several subdivisions) shares the samples among its parts in
        proportion to their weights, uniform inside each; injection then draws the same way.

        The sample count is that of the current regime (``global_samples`` or
        ``tracking_samples``); the regime itself is kept, and so is a start at a known pose
        no longer held (the net asked for this belief explicitly). With
        ``seeded_injection_share`` > 0 the region also stays the favoured search space of
        global-mode injection until the filter next switches to tracking. With
        ``seed_keep`` > 0 that share of the samples is drawn from the belief before the
        seeding (by weight), so a belief that was converging on its own competes with the
        region instead of being replaced by it. With ``seed_candidates`` > 1 the seeded
        samples are the best-fitting of more candidates (:meth:`_seeded_samples`).
        """
        o = self.options
        n = o.global_samples if self.mode == "global" else o.tracking_samples
        keep = min(round(o.seed_keep * n), n - 1)  # seed_keep < 1: at least one seeded
        parts = region_parts(region)
        fresh = self._seeded_samples(parts, n - keep)
        if keep:
            particles, w = self._belief()
            kept = particles[low_variance_resample(w, keep, self.rng)]
            fresh = np.vstack([kept, fresh])
        self.particles = fresh
        self.weights = np.full(n, 1.0 / n)
        if o.seeded_injection_share > 0.0:
            self._region = parts
        self._posterior = None
        self._refined = None
        self._hold_global = False
        return n

    # ------------------------------------------------------------------ monitor support
    def agreement_at(self, pose: Pose2D, scan: LaserScan) -> float:
        """Share of the scan's beams agreeing with the map seen from ``pose`` (robot pose).

        The smart-localization monitors use it for the corruption ratio at the
        odometry-predicted pose (corruption = 1 - agreement).
        """
        idx = beam_subset(scan.n_beams, self.options.beams)
        z = np.asarray(scan.ranges[idx], dtype=np.float64)
        laser = compose(np.asarray(pose, dtype=np.float64), self._laser_offset_for(scan))
        max_range = self._max_range(scan)
        zhat = self.raycaster.ranges(laser[None, :], scan.angles[idx], max_range)[0]
        return agreement_ratio(
            z,
            np.asarray(zhat, dtype=np.float64),
            max_range,
            self.options.reliability_tolerance,
        )
