"""The relation-based SLAM accuracy metric of Kümmerle et al. 2009.

"On measuring the accuracy of SLAM algorithms" (Autonomous Robots 27(4)): for every relation
``(t1, t2, δ*)`` — a manually verified relative pose between the robot at two times — take the
estimated relative pose ``δ = x(t1)⁻¹ ⊕ x(t2)`` and the error ``ε = δ*⁻¹ ⊕ δ``; report mean ±
standard deviation and maximum of ``|translation(ε)|`` and ``|rotation(ε)|`` and of their
squares, over the relations whose two stamps are both in the trajectory.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from smartloc.eval._stats import mean_std_max
from smartloc.io._text import read_number_rows
from smartloc.io.tum import Trajectory
from smartloc.se2 import between, compose, inverse, wrap_angle

__all__ = ["Relations", "RelationsResult", "read_relations", "relation_errors"]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Relations:
    """Reference relative poses.

    Attributes:
        t1: ``(K,)`` first stamps, seconds.
        t2: ``(K,)`` second stamps, seconds.
        delta: ``(K, 3)`` relative poses ``(x, y, yaw)`` of the robot at t2 seen from t1.
    """

    t1: FloatArray
    t2: FloatArray
    delta: FloatArray

    def __len__(self) -> int:
        return int(self.t1.shape[0])

    def shorter_than(self, seconds: float) -> Relations:
        """The relations whose time span ``|t2 - t1|`` is below ``seconds``."""
        keep = np.abs(self.t2 - self.t1) < seconds
        return Relations(self.t1[keep], self.t2[keep], self.delta[keep])


def read_relations(path: str | Path) -> Relations:
    """Read a relations file: ``t1 t2 x y z roll pitch yaw`` per line (plain or gzip).

    Raises:
        InputFileError: Missing file or a malformed line (names the line).
    """
    a = read_number_rows(path, "t1 t2 x y z roll pitch yaw", "relation")
    return Relations(a[:, 0], a[:, 1], np.stack([a[:, 2], a[:, 3], a[:, 7]], axis=-1))


@dataclass(frozen=True)
class RelationsResult:
    """Errors of a trajectory on a set of relations.

    Attributes:
        relations_used: How many relations had both stamps in the trajectory.
        relations_total: How many relations were given.
        translation_m: mean/std/max of ``|translation error|``, metres.
        rotation_deg: mean/std/max of ``|rotation error|``, degrees.
        translation_sq_m2: mean/std/max of the squared translation errors, m².
        rotation_sq_deg2: mean/std/max of the squared rotation errors, deg².
    """

    relations_used: int
    relations_total: int
    translation_m: dict[str, float]
    rotation_deg: dict[str, float]
    translation_sq_m2: dict[str, float]
    rotation_sq_deg2: dict[str, float]

    def to_dict(self) -> dict[str, Any]:
        """The JSON shape of ``smartloc eval relations --format json``."""
        return {
            "relations_used": self.relations_used,
            "relations_total": self.relations_total,
            "translation_m": self.translation_m,
            "rotation_deg": self.rotation_deg,
            "translation_sq_m2": self.translation_sq_m2,
            "rotation_sq_deg2": self.rotation_sq_deg2,
        }


def relation_errors(
    trajectory: Trajectory,
    relations: Relations,
    *,
    tolerance: float = 1e-3,
    max_span: float | None = None,
) -> RelationsResult:
    """Evaluate a trajectory with the relation metric.

    Args:
        trajectory: The estimated trajectory.
        relations: The reference relations.
        tolerance: How close (seconds) a trajectory stamp must be to a relation stamp.
        max_span: Keep only relations spanning less than this many seconds.

    Returns:
        The error statistics.
    """
    rel = relations.shorter_than(max_span) if max_span is not None else relations
    i = trajectory.index_of(rel.t1, tolerance)
    j = trajectory.index_of(rel.t2, tolerance)
    ok = (i >= 0) & (j >= 0)
    estimated = between(trajectory.poses[i[ok]], trajectory.poses[j[ok]])
    error = compose(inverse(rel.delta[ok]), estimated)
    trans = np.hypot(error[:, 0], error[:, 1])
    rot = np.degrees(np.abs(wrap_angle(error[:, 2])))
    return RelationsResult(
        relations_used=int(ok.sum()),
        relations_total=len(rel),
        translation_m=mean_std_max(trans),
        rotation_deg=mean_std_max(rot),
        translation_sq_m2=mean_std_max(trans**2),
        rotation_sq_deg2=mean_std_max(rot**2),
    )
