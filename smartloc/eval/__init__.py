"""Accuracy metrics: SLAM relations (Kümmerle et al. 2009) and absolute trajectory error."""

from __future__ import annotations

from smartloc.eval.ate import AteResult, absolute_trajectory_error, align_se2
from smartloc.eval.relations import (
    Relations,
    RelationsResult,
    read_relations,
    relation_errors,
)

__all__ = [
    "AteResult",
    "Relations",
    "RelationsResult",
    "absolute_trajectory_error",
    "align_se2",
    "read_relations",
    "relation_errors",
]
