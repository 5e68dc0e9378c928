"""Summary statistics shared by the metrics."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

__all__ = ["mean_std_max"]


def mean_std_max(values: npt.ArrayLike) -> dict[str, float]:
    """``{"mean", "std", "max"}`` of the values (population std, as Kümmerle et al.)."""
    v = np.asarray(values, dtype=np.float64)
    if v.size == 0:
        return {"mean": float("nan"), "std": float("nan"), "max": float("nan")}
    return {"mean": float(v.mean()), "std": float(v.std()), "max": float(v.max())}
