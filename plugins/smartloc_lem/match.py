"""One LEM matching step: the current LEM against every subdivision's TLEM (ALGORITHMS.md I.3–I.6).

The CLEM is rasterised with its centre on ``P_b``; RPT and 2DSM compare it with the precomputed
TLEM profiles, orientation matching compares the EVR vectors of the current points (split about
the robot) with the TLEM walls' (split about ``P_t``), and the results combine into the current
matching probability and the direction rate used by the Bayes filter.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from smartloc_lem.bayes import BayesOptions, final_probability, likelihood
from smartloc_lem.clem import ClemOptions, build_clem
from smartloc_lem.lemset import LemSet
from smartloc_lem.orientation import direction_probability, evr_vectors
from smartloc_lem.rpt import ring_profile, rpt_probability
from smartloc_lem.template import centred_raster
from smartloc_lem.twodsm import DisagreementRule, profiles, two_dsm

__all__ = ["MatchResult", "match"]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class MatchResult:
    """The figures of one matching step, each ``(m,)`` over the subdivisions.

    Attributes:
        p_rpt: RPT matching rates.
        p_2d: 2DSM matching rates.
        p_dir: Orientation matching rates.
        likelihood: Normalised ``p_rpt·p_2d``.
        single: ``P_final`` of this step alone (uniform prior), Eq. (8).
        heading: The robot heading in the map implied by each subdivision's best 2DSM angle, rad.
        raster: The CLEM raster.
    """

    p_rpt: FloatArray
    p_2d: FloatArray
    p_dir: FloatArray
    likelihood: FloatArray
    single: FloatArray
    heading: FloatArray
    raster: npt.NDArray[np.bool_]

    @property
    def best(self) -> int:
        """Index of the most probable subdivision of this step."""
        return int(np.argmax(self.single))


def match(
    lemset: LemSet,
    points: npt.ArrayLike,
    ranges: npt.ArrayLike,
    *,
    clem: ClemOptions | None = None,
    bayes: BayesOptions | None = None,
    rule: DisagreementRule = "both_angles",
    use_orientation: bool = True,
) -> MatchResult:
    """Match the current points against every TLEM.

    Args:
        lemset: The offline LEM set.
        points: ``(P, 2)`` current points in the robot frame, metres.
        ranges: ``(P,)`` the range of each point, metres.
        clem: CLEM options.
        bayes: For ``ε`` of Eq. (8).
        rule: 2DSM disagreement rule.
        use_orientation: Multiply by ``ε + p_dir`` (Eq. 8); off gives ``P = p_mat``.

    Returns:
        The step's figures.
    """
    clem = clem or ClemOptions()
    bayes = bayes or BayesOptions()
    opts = lemset.options
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    feats = build_clem(pts, ranges, opts, clem)
    start = (float(pts[:, 0].mean()), float(pts[:, 1].mean())) if len(pts) else (0.0, 0.0)
    raster, _centre = centred_raster(feats, opts.template, start)
    p_rpt = rpt_probability(ring_profile(raster), lemset.ring)
    rows, cols = profiles(raster)
    dsm = two_dsm(rows, cols, lemset.rows, lemset.cols, rule)
    like = likelihood(p_rpt, dsm.p2d)
    if use_orientation:
        cur = evr_vectors(pts, opts.orientation)
        p_dir = direction_probability(cur, [list(v) for v in lemset.evr], opts.orientation)
    else:
        p_dir = np.ones(len(lemset))
    single = final_probability(like, p_dir, bayes) if use_orientation else like
    heading = np.asarray((-dsm.angle + np.pi) % (2 * np.pi) - np.pi, dtype=np.float64)
    return MatchResult(p_rpt, dsm.p2d, p_dir, like, single, heading, raster)
