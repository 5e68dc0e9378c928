"""Private: import SNAKES quietly and portably; every SNAKES shim of smartloc lives here.

- SNAKES 0.9 imports the deprecated ``imp`` module (a ``DeprecationWarning`` on Python 3.11,
  gone in 3.12, where SNAKES falls back to :class:`types.ModuleType` by itself); the import
  is wrapped so the warning does not reach users.
- ``snakes.pnml`` walks SNAKES's modules with ``pkgutil.ImpImporter``, removed in Python 3.12.
  It is only reached when SNAKES *loads* PNML, which smartloc never does (``snakes.pnml``
  unpickles objects embedded in files, so it must never see user files); to keep any other
  SNAKES code path working, :func:`snakes_nets` replaces that walker with one built on
  :func:`pkgutil.iter_modules` when ``ImpImporter`` is missing.
- Transition events, priorities and place labels need SNAKES's ``labels`` plugin, which
  builds an extended copy of ``snakes.nets``; :func:`snakes_nets` loads it once.
"""

from __future__ import annotations

import functools
import pkgutil
import warnings
from collections.abc import Iterator
from types import ModuleType
from typing import Any

__all__ = ["snakes_nets"]


def _iter_snakes_modules() -> Iterator[tuple[str, Any]]:
    """Replacement of ``snakes.pnml._snk_modules`` without ``pkgutil.ImpImporter``."""
    import snakes.pnml as pnml

    def load(name: str) -> Any:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            return pnml._snk_import(name)

    queue = ["snakes"]
    while queue:
        modname = queue.pop(0)
        try:
            mod = load(modname)
        except Exception:  # same tolerance as the SNAKES original
            continue
        yield modname, mod
        for info in pkgutil.iter_modules(mod.__path__, prefix=mod.__name__ + "."):
            if info.ispkg:
                queue.append(info.name)
            else:
                try:
                    yield info.name, load(info.name)
                except Exception:  # same tolerance as the SNAKES original
                    continue


@functools.cache
def snakes_nets() -> ModuleType:
    """SNAKES's ``snakes.nets`` extended with the ``labels`` plugin (loaded once).

    Returns:
        The module; use its ``PetriNet``, ``Place``, ``Transition``; arc annotations
        (``Value``, ``MultiArc``, ``Test``, ``Inhibitor``), ``dot`` and ``Substitution`` come
        from it as well.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        import snakes.plugins
        import snakes.pnml

        if not hasattr(pkgutil, "ImpImporter"):  # Python >= 3.12
            snakes.pnml._snk_modules = _iter_snakes_modules
        module: ModuleType = snakes.plugins.load("labels", "snakes.nets", "smartloc_snakes")
    return module
