"""smartloc: indoor mobile-robot localization whose behaviour logic is a Petri net in a file.

The net model, file formats and token engine live in :mod:`smartloc.net` (usable alone as a
Petri-net library); the plugin hooks in :mod:`smartloc.hookspecs`; the command line in
:mod:`smartloc.cli`.
"""

from __future__ import annotations

__all__ = ["__version__"]

__version__ = "0.1.0"
