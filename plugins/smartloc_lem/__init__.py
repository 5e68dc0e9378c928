"""LEM global localization over convex subdivisions (seed 000, ALGORITHMS.md Part I).

Modules: :mod:`~smartloc_lem.template` (the D×D background template), :mod:`~smartloc_lem.lemset`
(offline target LEMs), :mod:`~smartloc_lem.corners` (EVR), :mod:`~smartloc_lem.clem` (the
current LEM), :mod:`~smartloc_lem.rpt`, :mod:`~smartloc_lem.twodsm`,
:mod:`~smartloc_lem.orientation`, :mod:`~smartloc_lem.bayes`, :mod:`~smartloc_lem.match` (one
matching step) and :mod:`~smartloc_lem.icp` (the paper's ICP comparison). See ``docs/lem.md``.
"""

from __future__ import annotations

__all__: list[str] = []
