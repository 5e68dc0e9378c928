"""The smart-localization runtime: robot config, the cycle, run records, conformance, faults.

Typical use::

    from smartloc.registry import build_registry
    from smartloc.runtime import Runtime, load_config, open_source

    registry = build_registry()
    loaded = load_config("configs/scripted_paper.yaml", registry)
    runtime = Runtime(loaded, registry)
    result = runtime.run(open_source(loaded, runtime), keep_records=True)
"""

from __future__ import annotations

from smartloc.runtime.config import LoadedConfig, RobotConfig, load_config, resolve_config
from smartloc.runtime.conform import ConformanceReport, Deviation, conform_run
from smartloc.runtime.cycle import RunResult, Runtime, RuntimeControl
from smartloc.runtime.faults import LOCALIZER_FAULT, MONITOR_FAULT, Fault
from smartloc.runtime.record import CycleRecord, RunHeader, RunWriter, read_run
from smartloc.runtime.setup import load_world_map, open_source, prepare_run

__all__ = [
    "LOCALIZER_FAULT",
    "MONITOR_FAULT",
    "ConformanceReport",
    "CycleRecord",
    "Deviation",
    "Fault",
    "LoadedConfig",
    "RobotConfig",
    "RunHeader",
    "RunResult",
    "RunWriter",
    "Runtime",
    "RuntimeControl",
    "conform_run",
    "load_config",
    "load_world_map",
    "open_source",
    "prepare_run",
    "read_run",
    "resolve_config",
]
