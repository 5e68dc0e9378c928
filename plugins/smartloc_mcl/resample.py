"""Resampling and sample-count rules: low-variance resampling, ESS, KLD-sampling bound."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from scipy import stats

__all__ = ["effective_sample_size", "kld_sample_count", "low_variance_resample"]


def effective_sample_size(weights: npt.NDArray[np.float64]) -> float:
    """``1 / Σ w²`` of normalised weights."""
    return float(1.0 / np.sum(weights**2))


def low_variance_resample(
    weights: npt.NDArray[np.float64], n: int, rng: np.random.Generator
) -> npt.NDArray[np.int64]:
    """Indices of ``n`` samples drawn by systematic (low-variance) resampling.

    One random offset, then ``n`` evenly spaced pointers into the cumulative weights
    (Thrun et al. Table 4.4): O(N), and a sample of weight ``w`` is drawn ``floor(n w)`` or
    ``ceil(n w)`` times.
    """
    cumulative = np.cumsum(weights)
    cumulative[-1] = 1.0
    pointers = (rng.random() + np.arange(n)) / n
    return np.searchsorted(cumulative, pointers, side="left").astype(np.int64)


def kld_sample_count(occupied_bins: int, error: float, z_quantile: float) -> int:
    """Samples needed so the KL divergence to the true posterior stays below ``error``.

    Fox 2003, with the Wilson-Hilferty approximation of the chi-square quantile, as nav2 AMCL.

    Args:
        occupied_bins: Histogram bins holding at least one sample (k).
        error: Allowed divergence (epsilon).
        z_quantile: Upper standard-normal quantile probability (e.g. 0.99).
    """
    k = occupied_bins
    if k <= 1:
        return 1
    z = float(stats.norm.ppf(z_quantile))
    b = 2.0 / (9.0 * (k - 1))
    return math.ceil((k - 1) / (2.0 * error) * (1.0 - b + math.sqrt(b) * z) ** 3)
