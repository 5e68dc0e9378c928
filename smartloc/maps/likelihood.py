"""Distance to the nearest obstacle and the likelihood field of the endpoint sensor model.

The same Euclidean distance transform (``scipy.ndimage.distance_transform_edt``) drives the
``edt`` ray caster and the likelihood field: for every cell, the distance from its centre to
the centre of the nearest obstacle cell.

The endpoint ("likelihood field") model of Thrun, Burgard and Fox, *Probabilistic Robotics*
§6.4 [R]: a beam endpoint at distance ``d`` from the nearest obstacle has likelihood
``z_hit * N(d; 0, sigma_hit) + z_rand / max_range``; endpoints outside the map get the
``z_rand`` term only. Defaults are [G] (configurable in :class:`LikelihoodFieldOptions`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field
from scipy import ndimage

from smartloc.maps.grid import OccupancyGrid

__all__ = [
    "LikelihoodField",
    "LikelihoodFieldOptions",
    "distance_transform_cells",
    "likelihood_field",
]

FloatArray = npt.NDArray[np.float64]


def distance_transform_cells(blocked: npt.ArrayLike) -> npt.NDArray[np.float32]:
    """Distance (in cells) from each cell centre to the centre of the nearest blocked cell.

    Blocked cells get 0. Without any blocked cell every distance is ``inf``.

    Args:
        blocked: ``(H, W)`` True where the cell is an obstacle.
    """
    b = np.asarray(blocked, dtype=bool)
    if not b.any():
        return np.full(b.shape, np.inf, dtype=np.float32)
    return np.asarray(ndimage.distance_transform_edt(~b), dtype=np.float32)


class LikelihoodFieldOptions(BaseModel):
    """Parameters of the likelihood-field endpoint model."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    sigma_hit: float = Field(0.1, gt=0, description="Std. dev. of the endpoint error, metres [G].")
    z_hit: float = Field(0.9, ge=0, le=1, description="Weight of the Gaussian term [G].")
    z_rand: float = Field(0.1, ge=0, le=1, description="Weight of the uniform term [G].")
    max_range: float = Field(
        30.0, gt=0, description="Sensor maximum range for the uniform term, metres [G]."
    )
    max_distance: float = Field(
        2.0, gt=0, description="Distances are clipped at this many metres (as in AMCL) [G]."
    )
    unknown_is_occupied: bool = Field(
        False, description="Whether unknown cells count as obstacles for the distance."
    )


@dataclass(frozen=True, eq=False)
class LikelihoodField:
    """The distance field of a grid and the endpoint likelihood it implies.

    Attributes:
        grid: The map.
        distance_m: ``(H, W)`` metres from each cell centre to the nearest obstacle, clipped at
            ``options.max_distance``.
        options: The model parameters.
    """

    grid: OccupancyGrid
    distance_m: npt.NDArray[np.float32]
    options: LikelihoodFieldOptions

    def distance_at(self, xy: npt.ArrayLike) -> FloatArray:
        """Distance to the nearest obstacle (metres) at world points ``(..., 2)``.

        Points outside the grid get ``options.max_distance``.
        """
        rc = self.grid.world_to_cell(xy)
        inside = self.grid.contains_cell(rc)
        out = np.full(inside.shape, self.options.max_distance, dtype=np.float64)
        r = rc[..., 0][inside]
        c = rc[..., 1][inside]
        out[inside] = self.distance_m[r, c]
        return out

    def likelihood_at(self, xy: npt.ArrayLike) -> FloatArray:
        """Endpoint likelihood ``z_hit N(d; 0, sigma) + z_rand / max_range`` at world points.

        Points outside the grid get only the uniform term.
        """
        o = self.options
        rc = self.grid.world_to_cell(xy)
        inside = self.grid.contains_cell(rc)
        d = self.distance_at(xy)
        gauss = np.exp(-0.5 * (d / o.sigma_hit) ** 2) / (o.sigma_hit * np.sqrt(2.0 * np.pi))
        return np.where(inside, o.z_hit * gauss, 0.0) + o.z_rand / o.max_range

    def log_likelihood(
        self, poses: npt.ArrayLike, ranges: npt.ArrayLike, angles: npt.ArrayLike
    ) -> FloatArray:
        """Sum over beams of the log endpoint likelihood, for each pose.

        Args:
            poses: ``(N, 3)`` sensor poses in the world, metres and radians.
            ranges: ``(B,)`` measured ranges, metres; beams at or above ``max_range`` or not
                finite are skipped.
            angles: ``(B,)`` beam angles in the sensor frame, radians.

        Returns:
            ``(N,)`` log-likelihoods.
        """
        p = np.atleast_2d(np.asarray(poses, dtype=np.float64))
        z = np.asarray(ranges, dtype=np.float64)
        a = np.asarray(angles, dtype=np.float64)
        keep = np.isfinite(z) & (z > 0) & (z < self.options.max_range)
        z, a = z[keep], a[keep]
        heading = p[:, 2:3] + a[None, :]
        ends = np.stack([p[:, 0:1] + z * np.cos(heading), p[:, 1:2] + z * np.sin(heading)], axis=-1)
        return np.asarray(np.log(self.likelihood_at(ends)).sum(axis=1), dtype=np.float64)


def likelihood_field(
    grid: OccupancyGrid, options: LikelihoodFieldOptions | None = None
) -> LikelihoodField:
    """Build the likelihood field of ``grid``.

    Args:
        grid: The map; its occupied cells (and unknown ones if the options say so) are the
            obstacles.
        options: Model parameters; the defaults when omitted.
    """
    o = options or LikelihoodFieldOptions()
    cells = distance_transform_cells(grid.blocked(unknown_is_occupied=o.unknown_is_occupied))
    dist = np.minimum(cells * np.float32(grid.resolution), np.float32(o.max_distance))
    dist.setflags(write=False)
    return LikelihoodField(grid=grid, distance_m=dist, options=o)
