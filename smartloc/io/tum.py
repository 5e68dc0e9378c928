"""Planar trajectories in the TUM format (``t x y z qx qy qz qw`` per line, readable by evo)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import IO

import numpy as np
import numpy.typing as npt

from smartloc.errors import InputFileError
from smartloc.io._text import read_number_rows
from smartloc.se2 import wrap_angle

__all__ = ["Trajectory", "read_tum", "write_tum"]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Trajectory:
    """Time-stamped planar poses.

    Attributes:
        timestamps: ``(N,)`` seconds, non-decreasing.
        poses: ``(N, 3)`` poses ``(x, y, theta)``, metres and radians.
    """

    timestamps: FloatArray
    poses: FloatArray

    def __len__(self) -> int:
        return int(self.timestamps.shape[0])

    def index_of(self, stamps: npt.ArrayLike, tolerance: float = 1e-3) -> npt.NDArray[np.int64]:
        """Index of the pose whose stamp matches each given stamp within ``tolerance`` s.

        Returns:
            ``(K,)`` indices, ``-1`` where no pose is that close.
        """
        t = np.asarray(stamps, dtype=np.float64)
        order = np.argsort(self.timestamps, kind="stable")
        sorted_t = self.timestamps[order]
        pos = np.clip(np.searchsorted(sorted_t, t), 1, max(len(sorted_t) - 1, 1))
        left = np.clip(pos - 1, 0, len(sorted_t) - 1)
        right = np.clip(pos, 0, len(sorted_t) - 1)
        pick = np.where(np.abs(sorted_t[left] - t) <= np.abs(sorted_t[right] - t), left, right)
        found = np.abs(sorted_t[pick] - t) <= tolerance
        return np.where(found, order[pick], -1).astype(np.int64)

    def interpolate(self, stamps: npt.ArrayLike) -> FloatArray:
        """Poses at the given stamps, linearly interpolated (heading along the shorter arc).

        Stamps outside the trajectory's time span get the first or last pose.
        """
        t = np.asarray(stamps, dtype=np.float64)
        x = np.interp(t, self.timestamps, self.poses[:, 0])
        y = np.interp(t, self.timestamps, self.poses[:, 1])
        unwrapped = np.unwrap(self.poses[:, 2])
        theta = wrap_angle(np.interp(t, self.timestamps, unwrapped))
        return np.stack([x, y, theta], axis=-1)


def _yaw(qx: FloatArray, qy: FloatArray, qz: FloatArray, qw: FloatArray) -> FloatArray:
    return np.arctan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))


def read_tum(path: str | Path) -> Trajectory:
    """Read a TUM trajectory (plain or gzip); comment lines start with ``#``.

    Raises:
        InputFileError: Missing file, or a line without 8 numbers (names the line).
    """
    a = read_number_rows(path, "t x y z qx qy qz qw", "pose")
    if np.any(np.diff(a[:, 0]) < 0):
        bad = int(np.argmax(np.diff(a[:, 0]) < 0)) + 1
        raise InputFileError.single(
            f"timestamps go backwards at pose {bad + 1}",
            file=str(path),
            hint="sort the file by its first column",
        )
    poses = np.stack([a[:, 1], a[:, 2], _yaw(a[:, 4], a[:, 5], a[:, 6], a[:, 7])], axis=-1)
    return Trajectory(timestamps=a[:, 0], poses=poses)


def write_tum(
    out: str | Path | IO[str],
    timestamps: npt.ArrayLike,
    poses: npt.ArrayLike,
    *,
    comment: str | None = None,
) -> None:
    """Write planar poses as a TUM trajectory (z = 0, rotation about z), deterministically."""
    if isinstance(out, str | Path):
        with Path(out).open("w", encoding="utf-8", newline="\n") as fh:
            write_tum(fh, timestamps, poses, comment=comment)
        return
    t = np.asarray(timestamps, dtype=np.float64).reshape(-1)
    p = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
    if len(t) != len(p):
        raise ValueError(f"{len(t)} timestamps for {len(p)} poses")
    if comment:
        for line in comment.splitlines():
            out.write(f"# {line}\n")
    out.write("# timestamp x y z qx qy qz qw\n")
    half = p[:, 2] / 2.0
    qz, qw = np.sin(half), np.cos(half)
    for i in range(len(t)):
        out.write(f"{t[i]:.6f} {p[i, 0]:.6f} {p[i, 1]:.6f} 0 0 0 {qz[i]:.9f} {qw[i]:.9f}\n")
