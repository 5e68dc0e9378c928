"""One LEM matching step: the current LEM against every subdivision's TLEM (ALGORITHMS.md I.3–I.6).

The CLEM is rasterised with its centre on ``P_b``; RPT and 2DSM compare it with the precomputed
profiles of every template in ``lemset.views`` (one per viewpoint, or the subdivisions' TLEMs),
a subdivision's matching rate ``p_rpt·p_2d`` is that of its best template (or their mean,
``view_pooling``) [G], orientation matching compares the EVR vectors of the current points
(split about the robot) with the TLEM walls' (split about ``P_t``), and the results combine
into the current matching probability and the direction rate used by the Bayes filter.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from smartloc_lem.bayes import BayesOptions, final_probability, likelihood
from smartloc_lem.clem import ClemOptions, build_clem
from smartloc_lem.lemset import LemSet
from smartloc_lem.orientation import direction_probability, evr_vectors
from smartloc_lem.rpt import ring_profile
from smartloc_lem.template import centred_raster
from smartloc_lem.twodsm import DisagreementRule, profiles, two_dsm_normalised
from smartloc_lem.views import normalise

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
        view: Index (into ``lemset.views``) of each subdivision's best-matching template.
    """

    p_rpt: FloatArray
    p_2d: FloatArray
    p_dir: FloatArray
    likelihood: FloatArray
    single: FloatArray
    heading: FloatArray
    raster: npt.NDArray[np.bool_]
    view: npt.NDArray[np.intp]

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
    views = lemset.views
    v_rpt = np.maximum(views.ring @ normalise(ring_profile(raster)), 0.0).astype(np.float64)
    rows, cols = profiles(raster)
    dsm = two_dsm_normalised(rows, cols, views.rows, views.cols, rule)
    v_mat = v_rpt * dsm.p2d
    m = len(lemset)
    best = _best_view(v_mat, views.owner, m)
    if opts.view_pooling == "mean":
        pooled = np.bincount(views.owner, weights=v_mat, minlength=m) / np.bincount(
            views.owner, minlength=m
        )
    else:
        pooled = v_mat[best]
    p_rpt, p_2d = v_rpt[best], dsm.p2d[best]
    like = likelihood(pooled, np.ones(m))
    if use_orientation:
        cur = evr_vectors(pts, opts.orientation)
        p_dir = direction_probability(cur, [list(v) for v in lemset.evr], opts.orientation)
    else:
        p_dir = np.ones(len(lemset))
    single = final_probability(like, p_dir, bayes) if use_orientation else like
    heading = np.asarray((-dsm.angle[best] + np.pi) % (2 * np.pi) - np.pi, dtype=np.float64)
    return MatchResult(p_rpt, p_2d, p_dir, like, single, heading, raster, best)


def _best_view(scores: FloatArray, owner: npt.NDArray[np.intp], m: int) -> npt.NDArray[np.intp]:
    """Index of the highest-scoring view of each subdivision (``owner`` non-decreasing)."""
    starts = np.searchsorted(owner, np.arange(m))
    seg_max = np.maximum.reduceat(scores, starts)
    hit = scores >= seg_max[owner]
    # first view of each subdivision reaching its maximum
    first = np.flatnonzero(hit)
    _subdivisions, at = np.unique(owner[first], return_index=True)
    return np.asarray(first[at], dtype=np.intp)
