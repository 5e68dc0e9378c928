"""LEM global localization over convex subdivisions (seed 000, ALGORITHMS.md Part I).

Modules: :mod:`~smartloc_lem.template` (the D×D background template), :mod:`~smartloc_lem.lemset`
(offline target LEMs), :mod:`~smartloc_lem.corners` (EVR), :mod:`~smartloc_lem.clem` (the
current LEM), :mod:`~smartloc_lem.rpt`, :mod:`~smartloc_lem.twodsm`,
:mod:`~smartloc_lem.orientation`, :mod:`~smartloc_lem.bayes`, :mod:`~smartloc_lem.match` (one
matching step), :mod:`~smartloc_lem.icp` (the paper's ICP comparison) and
:mod:`~smartloc_lem.localizer` (the ``lem`` localizer and ``lem_monitor``). See ``docs/lem.md``.
"""

from __future__ import annotations

from typing import Any

from smartloc.hookspecs import LocalizerSpec, MonitorSpec, hookimpl
from smartloc_lem.localizer import (
    LemLocalizerOptions,
    LemMonitorOptions,
    create_localizer,
    create_monitor,
)

__all__ = ["smartloc_localizers", "smartloc_monitors"]


@hookimpl
def smartloc_localizers() -> list[LocalizerSpec[Any]]:
    """The ``lem`` localizer."""
    return [
        LocalizerSpec(
            name="lem",
            options_model=LemLocalizerOptions,
            create=create_localizer,
            description="seed 000 LEM global localization: a distribution over subdivisions",
        )
    ]


@hookimpl
def smartloc_monitors() -> list[MonitorSpec[Any]]:
    """The ``lem_monitor`` monitor."""
    return [
        MonitorSpec(
            name="lem_monitor",
            options_model=LemMonitorOptions,
            create=create_monitor,
            events=("SubdivisionLocated",),
            description="SubdivisionLocated while the lem localizer is stable above threshold",
        )
    ]
