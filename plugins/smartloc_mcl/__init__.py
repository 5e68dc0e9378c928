"""``mcl``: Monte Carlo localization with the RISF/ASF similarity of seed 001.

A particle filter over (x, y, theta) on an occupancy grid: odometry motion sampling, weights
from RISF (range-image similarity against ray-cast expected ranges), times ASF (Hough line
angle similarity) where the scan is polygonal, or the nav2 AMCL likelihood field; low-variance
resampling, global initialisation over the map's free space, tracking with fewer samples,
optional KLD-sampling and augmented-MCL injection. See ``docs/mcl.md``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from smartloc.hookspecs import LocalizerSpec, SetupContext, hookimpl
from smartloc_mcl.filter import MonteCarloLocalizer, beam_subset
from smartloc_mcl.options import KldOptions, MclOptions, MotionNoise, RisfOptions

__all__ = [
    "KldOptions",
    "MclOptions",
    "MonteCarloLocalizer",
    "MotionNoise",
    "RisfOptions",
    "beam_subset",
    "smartloc_localizers",
]


def _create(options: MclOptions, context: SetupContext) -> MonteCarloLocalizer:
    return MonteCarloLocalizer(options, context)


@hookimpl
def smartloc_localizers() -> Sequence[LocalizerSpec[Any]]:
    """Provide the ``mcl`` localizer."""
    return [
        LocalizerSpec(
            name="mcl",
            options_model=MclOptions,
            create=_create,
            description="Monte Carlo localization (RISF, RISF x ASF, or likelihood field)",
        )
    ]
