"""The Bayes filter over subdivisions (ALGORITHMS.md I.6).

- Current matching [S]: ``p_mat(E_j) = p_rpt(E_j)·p_2d(E_j)``, normalised into the likelihood.
- Prediction, Eq. (5) [S/R]: ``p̄_t(E_j) = Σ_h T[h, j]·p_{t−1}(E_h)``.
- Transition [S skeleton, R/G fill]: the odometer's travel ``d̄`` with spread ``σ`` between two
  updates; the distances ``d_hj`` from ``E_h`` to every ``E_j`` (centroid distance [G]) are
  binned into ``2k+1`` intervals centred on ``d̄`` (centre bin ``[d̄ − σ, d̄ + σ)``, inner bins
  ``2σ`` wide, the outer two reaching ``d_min``/``d_max``); ``P_l`` is the Gaussian mass
  ``N(d̄, σ²)`` on bin ``l`` (outer bins to ±∞) [G], ``N_l`` the number of subdivisions in it,
  ``s(h, j) = P_l/N_l`` (Eq. 6 [G]), and each row of ``T`` is normalised.
- Update, Eq. (7) [S]: ``p ∝ p(z|E_j)·p̄_t(E_j)``.
- Eq. (8) [G]: ``P_final ∝ p·(ε + p_dir)``.
Defaults [G]: ``k = 3``, ``σ = 0.05·d̄ + 0.1 m``, ``ε = 0.05``.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field
from scipy.special import ndtr

__all__ = [
    "BayesOptions",
    "final_probability",
    "likelihood",
    "predict",
    "transition_matrix",
    "update",
]

FloatArray = npt.NDArray[np.float64]


class BayesOptions(BaseModel):
    """Filter defaults [G]."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    k: int = Field(3, ge=1, description="2k+1 subintervals of the travelled distance [G].")
    sigma_fraction: float = Field(0.05, ge=0, description="σ per metre travelled [G].")
    sigma_floor_m: float = Field(0.1, gt=0, description="σ at zero travel, metres [G].")
    epsilon: float = Field(0.05, ge=0, description="ε of Eq. (8) [G].")


def _normalise(p: FloatArray) -> FloatArray:
    total = float(p.sum())
    if not math.isfinite(total) or total <= 0.0:
        return np.full(p.shape, 1.0 / len(p))
    return np.asarray(p / total, dtype=np.float64)


def likelihood(p_rpt: npt.ArrayLike, p_2d: npt.ArrayLike) -> FloatArray:
    """Normalised current matching ``p(z_t | E_j)`` (uniform when nothing matches)."""
    return _normalise(np.asarray(p_rpt, dtype=np.float64) * np.asarray(p_2d, dtype=np.float64))


def transition_matrix(
    distances: npt.ArrayLike, travel_m: float, options: BayesOptions
) -> FloatArray:
    """Row-stochastic ``T[h, j]`` from the odometer travel (see the module text).

    Args:
        distances: ``(m, m)`` distances between subdivisions, metres (zero diagonal).
        travel_m: Odometer travel ``d̄`` since the last update, metres.
        options: ``k`` and the spread model.

    Returns:
        ``(m, m)`` transition probabilities, each row summing to 1.
    """
    d = np.asarray(distances, dtype=np.float64)
    mean = abs(float(travel_m))
    sigma = options.sigma_fraction * mean + options.sigma_floor_m
    k = options.k
    # inner edges d̄ ± (2l − 1)σ, l = 1..k  -> 2k edges, 2k+1 bins
    offsets = (2.0 * np.arange(-k, k) + 1.0) * sigma
    edges = mean + offsets
    bounds = np.concatenate([[-np.inf], edges, [np.inf]])
    mass = np.diff(ndtr((bounds - mean) / sigma))  # (2k+1,)
    bins = np.searchsorted(edges, d, side="right")  # (m, m) bin index 0..2k
    out = np.empty_like(d)
    for h in range(d.shape[0]):
        counts = np.bincount(bins[h], minlength=2 * k + 1).astype(np.float64)
        s = mass[bins[h]] / counts[bins[h]]
        out[h] = _normalise(s)
    return out


def predict(prior: npt.ArrayLike, transition: npt.ArrayLike) -> FloatArray:
    """Eq. (5): ``p̄ = prior @ T``."""
    return _normalise(np.asarray(prior, dtype=np.float64) @ np.asarray(transition))


def update(predicted: npt.ArrayLike, like: npt.ArrayLike) -> FloatArray:
    """Eq. (7): ``κ·p(z|E)·p̄`` (the prediction survives a likelihood of all zeros)."""
    p = np.asarray(predicted, dtype=np.float64) * np.asarray(like, dtype=np.float64)
    if float(p.sum()) <= 0.0:
        return _normalise(np.asarray(predicted, dtype=np.float64))
    return _normalise(p)


def final_probability(
    posterior: npt.ArrayLike, p_dir: npt.ArrayLike, options: BayesOptions
) -> FloatArray:
    """Eq. (8): ``P_final ∝ p·(ε + p_dir)``."""
    return _normalise(
        np.asarray(posterior, dtype=np.float64) * (options.epsilon + np.asarray(p_dir))
    )
