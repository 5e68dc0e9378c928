"""Options of the Monte Carlo localizer (the ``mcl`` block of a robot config).

Defaults marked [S] are stated in seed 001, [R] rebuilt from Probabilistic Robotics / nav2
AMCL, [G] reasoned defaults (see docs/mcl.md).
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from smartloc.maps.likelihood import LikelihoodFieldOptions
from smartloc_mcl.refine import RefineOptions

__all__ = ["KldOptions", "MclOptions", "MotionNoise", "RefineOptions", "RisfOptions"]


class MotionNoise(BaseModel):
    """The standard odometry noise model (Thrun et al., sample_motion_model_odometry) [R]."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    alpha1: float = Field(0.05, ge=0, description="Rotation noise from rotation (rad²/rad²).")
    alpha2: float = Field(0.05, ge=0, description="Rotation noise from translation (rad²/m²).")
    alpha3: float = Field(0.05, ge=0, description="Translation noise from translation (m²/m²).")
    alpha4: float = Field(0.05, ge=0, description="Translation noise from rotation (m²/rad²).")
    min_translation_std: float = Field(
        0.005, ge=0, description="Floor of the translation noise std per cycle, metres [G]."
    )
    min_rotation_std: float = Field(
        0.005, ge=0, description="Floor of the rotation noise std per cycle, radians [G]."
    )


class RisfOptions(BaseModel):
    """Range-image similarity function (ALGORITHMS II.2) [G]."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    sigma0: float = Field(0.03, gt=0, description="Base range tolerance sigma_0, metres [G].")
    sigma_per_metre: float = Field(
        0.05, ge=0, description="Tolerance growth with the expected range (m per m) [G]."
    )
    exponent: float | None = Field(
        None,
        gt=0,
        description="Tracking mode: weight = RISF ** exponent; None uses the number of beams "
        "compared, so the weight sharpens like a product of per-beam terms [G].",
    )
    global_exponent: float = Field(
        5.0,
        gt=0,
        description="Global mode: the exponent while the robot is not localized; lower keeps "
        "sparse samples from collapsing onto a look-alike place [G].",
    )


class KldOptions(BaseModel):
    """KLD-sampling (Fox 2003), as nav2 AMCL: the sample count adapts to the belief's spread."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    enabled: bool = Field(False, description="Adapt the sample count by KLD-sampling.")
    error: float = Field(0.05, gt=0, description="Allowed KL divergence (nav2 pf_err).")
    z: float = Field(0.99, gt=0, lt=1, description="Quantile of the bound (nav2 pf_z).")
    bin_xy: float = Field(0.5, gt=0, description="Histogram bin size in x and y, metres.")
    bin_theta_deg: float = Field(10.0, gt=0, description="Histogram bin size in heading, deg.")
    min_samples: int = Field(200, ge=10, description="Fewest samples.")


class MclOptions(BaseModel):
    """Monte Carlo localization with the paper's RISF/ASF weights or a likelihood field."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    global_samples: int = Field(1000, ge=10, description="Samples for global localization [S].")
    tracking_samples: int = Field(300, ge=10, description="Samples while tracking [G].")
    sensor_model: Literal["risf", "risf_asf", "likelihood_field"] = Field(
        "risf_asf",
        description="risf: RISF alone; risf_asf: RISF x ASF where the Hough gate says the "
        "scan is polygonal, RISF elsewhere [S]; likelihood_field: the nav2 AMCL endpoint model.",
    )
    beams: int = Field(60, ge=4, description="Beams used per update (evenly subsampled) [G].")
    skip_max_range: bool = Field(
        True, description="RISF: skip beams at max range in both scan and expectation [G]."
    )
    risf: RisfOptions = Field(default_factory=RisfOptions)
    asf_sigma_deg: float = Field(2.0, gt=0, description="ASF angle tolerance sigma_theta [G].")
    asf_top_k: int = Field(
        50, ge=1, description="ASF is evaluated on the best K samples by RISF (speed) [G]."
    )
    likelihood_field: LikelihoodFieldOptions = Field(default_factory=LikelihoodFieldOptions)
    global_tempering: float = Field(
        1.0,
        gt=0,
        le=1,
        description="Likelihood field, global mode: log weights are multiplied by this factor "
        "(1 = off), so one scan cannot collapse the samples onto a look-alike place; the "
        "belief narrows only as consecutive scans agree [G].",
    )
    seed_keep: float = Field(
        0.0,
        ge=0,
        lt=1,
        description="At a region seeding, the share of the samples drawn from the belief "
        "before it (by weight) instead of inside the region, so a belief converging on its "
        "own competes with a wrongly located region instead of being replaced; 0 = all "
        "samples inside the region [G].",
    )
    seed_candidates: int = Field(
        1,
        ge=1,
        le=100,
        description="Likelihood field: at a region seeding, uniform candidates drawn inside "
        "the region per seeded sample; the seeded ones are drawn among them in proportion to "
        "their score against the latest scan (tempered by seeded_tempering, else "
        "global_tempering), sensor resetting with the region as the proposal; 1 = uniform "
        "inside the region [G].",
    )
    seeded_tempering: float | None = Field(
        None,
        gt=0,
        le=1,
        description="Likelihood field, global mode while a seeded region is held (see "
        "seeded_injection_share): the tempering factor instead of global_tempering, since a "
        "subdivision holds fewer look-alike places than the whole map; None = "
        "global_tempering [G].",
    )
    motion: MotionNoise = Field(default_factory=MotionNoise)
    resample_threshold: float = Field(
        0.5, gt=0, le=1, description="Resample when ESS < threshold x N (fraction) [R]."
    )
    global_injection: float = Field(
        0.05,
        ge=0,
        le=1,
        description="In global mode, fraction of samples redrawn over free space at each "
        "resampling, so a kidnapped robot can be found again [G].",
    )
    global_switch_keep: float | None = Field(
        None,
        gt=0,
        lt=1,
        description="On a switch from tracking to global mode, the share of the probability "
        "mass the tracked belief keeps (the added uniform samples share the rest); None: its "
        "share of the sample count, tracking_samples / global_samples [G].",
    )
    doubt_injection: float = Field(
        0.0,
        ge=0,
        le=1,
        description="Global mode: while the belief has converged (v(s) below "
        "doubt_spread_m2) on a pose whose reliability is below doubt_reliability - a fit the "
        "smart monitors refuse - resample at every update and redraw this fraction of the "
        "samples uniformly (instead of global_injection); 0 disables [G].",
    )
    doubt_reliability: float = Field(
        0.5,
        ge=0,
        le=1,
        description="Reliability (fraction of beams agreeing) below which a converged global "
        "belief is doubted; set it to the monitors' reliability_min [G].",
    )
    doubt_at: Literal["estimate", "best"] = Field(
        "estimate",
        description="Where doubt measures the reliability: at the published estimate (the "
        "monitors' figure), or at the maximum-weight sample, so a belief whose best hypothesis "
        "already fits is left to converge even while its mean lies between modes [G].",
    )
    doubt_spread_m2: float = Field(
        3.0,
        gt=0,
        description="v(s) in m² below which a global belief that fails the reliability test "
        "is doubted: the monitors' v threshold doubts only converged beliefs, a value above the "
        "map's uniform spread every belief that fails the test (sensor resetting) [G].",
    )
    seeded_injection_share: float = Field(
        0.0,
        ge=0,
        le=1,
        description="After a region seeding (the net's seed action), the share of the samples "
        "injected in global mode that are drawn inside the seeded region instead of over the "
        "whole map, until the filter next switches to tracking; the rest keeps searching the "
        "whole map, so a wrong region costs time, not the robot; 0 = the whole map (seeding "
        "only places the samples once) [G].",
    )
    injection_candidates: int = Field(
        1,
        ge=1,
        le=100,
        description="Likelihood field: uniform candidates drawn per injected sample; the "
        "injected ones are drawn among them in proportion to their (tempered) score against the "
        "latest scan, like sensor-resetting localization; 1 = plain uniform injection [G].",
    )
    alpha_slow: float = Field(
        0.0, ge=0, le=1, description="Augmented MCL long-term average rate; 0 disables [R]."
    )
    alpha_fast: float = Field(
        0.0, ge=0, le=1, description="Augmented MCL short-term average rate; 0 disables [R]."
    )
    kld: KldOptions = Field(default_factory=KldOptions)
    estimate: Literal["max_weight", "mean"] = Field(
        "mean",
        description="Published pose: the weighted mean of the samples (default; measured more "
        "accurate on the Intel log, see docs/mcl.md) or the maximum-probability sample [S].",
    )
    refine_steps: tuple[float, float] | None = Field(
        None,
        description="Refine the published pose by the 27-candidate search on the likelihood "
        "field with all beams, starting steps [metres, degrees]; None: no refinement [G].",
    )
    refine_min_steps: tuple[float, float] = Field(
        (0.005, 0.1), description="Refinement stops below these steps [metres, degrees] [G]."
    )
    refine_iterations: int = Field(30, ge=1, description="Most refinement rounds [G].")
    refine: RefineOptions = Field(
        default_factory=RefineOptions,
        description="Estimate refinement by beam agreement, after refine_steps: the published "
        "pose moved to the nearby pose where most beams agree within reliability_tolerance "
        "(method: agreement); off by default [G].",
    )
    reliability_tolerance: float = Field(
        0.10, gt=0, description="A beam agrees when |z - ẑ| < tolerance x ẑ (fraction) [S]."
    )
    raycast_method: Literal["auto", "exact", "edt", "lut"] = Field(
        "edt",
        description="Ray casting method for expected ranges: edt (distance-transform "
        "marching, nothing to precompute), lut (fastest per query, a table built at start-up), "
        "auto (lut when it fits the memory budget), exact [G].",
    )
    raycast_memory_mb: float = Field(
        512.0, gt=0, description="Memory budget of a ray-casting lookup table, MiB."
    )
    raycast_theta_bins: int | None = Field(
        None,
        ge=8,
        le=8192,
        description="Lookup table headings per turn (None: the most that fit the budget); "
        "fewer build faster (90 bins: about 9 s on the 5 cm Intel map, 720: minutes) [G].",
    )
    raycast_lut_max_range: float | None = Field(
        None, gt=0, description="Longest range the lookup table stores, metres (None: any)."
    )
    initial_pose: tuple[float, float, float] | None = Field(
        None, description="Start tracking at this pose (x m, y m, theta rad) instead of globally."
    )
    initial_std: tuple[float, float, float] = Field(
        (0.1, 0.1, 0.05), description="Spread around initial_pose (m, m, rad)."
    )
