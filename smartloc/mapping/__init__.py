"""Map building: 27-candidate scan registration and the net-driven HIMM map builder."""

from __future__ import annotations

from smartloc.mapping.builder import MapBuilder, MapBuilderOptions, ScanOutcome
from smartloc.mapping.registration import (
    RegistrationOptions,
    RegistrationResult,
    register_scan,
)

__all__ = [
    "MapBuilder",
    "MapBuilderOptions",
    "RegistrationOptions",
    "RegistrationResult",
    "ScanOutcome",
    "register_scan",
]
