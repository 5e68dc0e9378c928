"""The property language: marking predicates and CTL, its parser and an explicit model checker.

See ``docs/verification.md`` for the language. Typical use::

    from smartloc.net.ctl import Checker, parse_formula
    verdict = Checker(space).explain(parse_formula("AG (P12 -> P9)"))
"""

from __future__ import annotations

from smartloc.net.ctl.ast import Formula, names_in, to_text
from smartloc.net.ctl.checker import Checker, Explanation, Path, StateSpace
from smartloc.net.ctl.grammar import FormulaLocation, formula_error, parse_formula
from smartloc.net.ctl.shortcuts import expand

__all__ = [
    "Checker",
    "Explanation",
    "Formula",
    "FormulaLocation",
    "Path",
    "StateSpace",
    "expand",
    "formula_error",
    "names_in",
    "parse_formula",
    "to_text",
]
