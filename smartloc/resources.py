"""Where the files shipped with smartloc live (bundled nets, worlds, scenarios).

In a wheel the nets are copied to ``smartloc/_bundled_nets``; in a source checkout or an
editable install they are read from the top-level ``nets/`` folder.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["bundled_nets_dir", "find_bundled_net"]

_PACKAGE_DIR = Path(__file__).resolve().parent


def bundled_nets_dir() -> Path:
    """The folder holding the shipped behaviour nets."""
    inside = _PACKAGE_DIR / "_bundled_nets"
    if inside.is_dir():
        return inside
    return _PACKAGE_DIR.parent / "nets"


def find_bundled_net(name: str) -> Path | None:
    """The shipped net called ``name`` (``smart_localization`` or ``smart_localization.yaml``).

    Returns:
        Its path, or ``None`` when no shipped net has that name.
    """
    base = bundled_nets_dir()
    for candidate in (base / name, base / f"{name}.yaml", base / f"{name}.pnml"):
        if candidate.is_file():
            return candidate
    return None
