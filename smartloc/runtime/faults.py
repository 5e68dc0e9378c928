"""Fault isolation: checking plugin output and turning plugin failures into fault records.

A plugin that raises, or returns malformed output (a NaN pose, a covariance of the wrong shape,
an event that is not a string), must not stop the robot. The runtime calls every plugin part
through :func:`guarded`, checks what it returned with :func:`check_estimate` and
:func:`check_monitor_output`, and records a :class:`Fault` naming the part, its plugin, the
stage and the reason. A localizer fault raises the ``LocalizerFault`` event, a monitor fault
``MonitorFault`` (after the other monitors' events); the net can route them (the shipped nets
send both to dead reckoning, like ``NotLocSucc``: t13 and t13m).
"""

from __future__ import annotations

import logging
import math
import traceback
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from typing import Any, Literal, TypeVar

import numpy as np

from smartloc.errors import PluginOutputError
from smartloc.hookspecs import Estimate, MonitorOutput, Region
from smartloc.se2 import Pose2D

__all__ = [
    "LOCALIZER_FAULT",
    "MONITOR_FAULT",
    "Fault",
    "FaultKind",
    "check_estimate",
    "check_figures",
    "check_monitor_output",
    "guarded",
    "log_fault",
    "raised_at",
]

#: The event raised when a localizer fails (the shipped net routes it to dead reckoning).
LOCALIZER_FAULT = "LocalizerFault"
#: The event raised when a monitor fails (the shipped nets route it like ``NotLocSucc``).
MONITOR_FAULT = "MonitorFault"

FaultKind = Literal["localizer", "monitor", "behaviour", "observer", "source"]

T = TypeVar("T")

_LOG = logging.getLogger("smartloc.runtime")


@dataclass(frozen=True)
class Fault:
    """One isolated plugin failure.

    Attributes:
        kind: Which kind of part failed.
        part: The part's name in the robot config (e.g. ``mcl``).
        plugin: The plugin that provides it (its entry-point name).
        stage: What it was doing (``predict``, ``update``, ``estimate``, ``evaluate``, ...).
        error: The reason: exception type and message, or what was malformed.
        where: For an exception, the line that raised it (``file:line in function``, the
            innermost frame of the traceback); empty for malformed output.
    """

    kind: FaultKind
    part: str
    plugin: str
    stage: str
    error: str
    where: str = ""

    def to_json(self) -> dict[str, str]:
        """A JSON-ready mapping (``where`` only when known)."""
        out = {
            "kind": self.kind,
            "part": self.part,
            "plugin": self.plugin,
            "stage": self.stage,
            "error": self.error,
        }
        if self.where:
            out["where"] = self.where
        return out

    def describe(self) -> str:
        """``localizer mcl (plugin mcl) failed in update: ValueError: ... (at file:line in f)``."""
        at = f" (at {self.where})" if self.where else ""
        return (
            f"{self.kind} {self.part} (plugin {self.plugin}) failed in {self.stage}:"
            f" {self.error}{at}"
        )


def raised_at(exc: BaseException) -> str:
    """Where an exception was raised: ``file:line in function`` of its innermost frame.

    Args:
        exc: A caught exception.

    Returns:
        The location, or ``""`` when the exception has no traceback.
    """
    frames = traceback.extract_tb(exc.__traceback__)
    if not frames:
        return ""
    last = frames[-1]
    return f"{last.filename}:{last.lineno} in {last.name}"


def guarded(
    call: Callable[[], T],
    *,
    kind: FaultKind,
    part: str,
    plugin: str,
    stage: str,
    faults: list[Fault],
    logged: set[str] | None = None,
) -> T | None:
    """Call a plugin part; on any exception log and record a fault and return ``None``.

    Args:
        call: The call to make (a closure over the part and its arguments).
        kind: The part's kind.
        part: Its config name.
        plugin: Its plugin.
        stage: What is being called.
        faults: The list the fault is appended to.
        logged: Faults already warned about (see :func:`log_fault`); a fault seen
            before is recorded but logged at debug level only, so a part failing every cycle
            does not flood standard error. ``None``: warn every time.

    Returns:
        What ``call`` returned, or ``None`` when it raised.
    """
    try:
        return call()
    except Exception as exc:  # isolation is the point: any plugin error is a fault
        where = "" if isinstance(exc, PluginOutputError) else raised_at(exc)
        fault = Fault(kind, part, plugin, stage, f"{type(exc).__name__}: {exc}", where)
        faults.append(fault)
        log_fault(fault, logged)
        return None


def _same_way(fault: Fault) -> str:
    """What makes two faults the same: the part and stage, and where and what it raised.

    An exception's message often carries the values of the cycle (``index 412 is out of
    bounds``); the same exception type raised at the same line counts as the same fault.
    Malformed output (no ``where``) is told apart by its whole description.
    """
    if not fault.where:
        return fault.describe()
    kind = fault.error.split(":", 1)[0]
    return f"{fault.kind}|{fault.part}|{fault.plugin}|{fault.stage}|{kind}|{fault.where}"


def log_fault(fault: Fault, logged: set[str] | None = None) -> None:
    """Warn about a fault the first time it happens (see :func:`guarded`'s ``logged``).

    Args:
        fault: The fault.
        logged: Faults already warned about (:func:`_same_way` keys); updated.
    """
    text = fault.describe()
    key = _same_way(fault)
    if logged is None:
        _LOG.warning("%s", text)
    elif key in logged:
        _LOG.debug("%s", text)
    else:
        logged.add(key)
        _LOG.warning("%s (the same fault again is recorded, not logged)", text)


def _finite_number(value: Any) -> bool:
    return (
        isinstance(value, int | float | np.integer | np.floating)
        and not isinstance(value, bool)
        and math.isfinite(float(value))
    )


def check_figures(figures: Any, who: str) -> dict[str, float]:
    """A mapping of figure names to finite numbers, or :class:`PluginOutputError`."""
    if not isinstance(figures, Mapping):
        raise PluginOutputError(f"{who}: figures must be a mapping, got {type(figures).__name__}")
    out: dict[str, float] = {}
    for key, value in figures.items():
        if not isinstance(key, str):
            raise PluginOutputError(f"{who}: figure names must be text, got {key!r}")
        if not _finite_number(value):
            raise PluginOutputError(f"{who}: figure {key!r} must be a finite number, got {value!r}")
        out[key] = float(value)
    return out


def check_estimate(value: Any, who: str) -> Estimate:
    """Check a localizer's estimate and return it with clean types.

    Args:
        value: What ``estimate()`` returned.
        who: Names the part in messages.

    Returns:
        The estimate, with ``pose`` a :class:`Pose2D`, float arrays and float figures.

    Raises:
        PluginOutputError: Not an :class:`Estimate`; non-finite pose; covariance not a finite
            symmetric ``(3, 3)`` array with a non-negative diagonal; samples not ``(N, 3)``
            finite; weights not ``(N,)`` finite and non-negative; figures not finite numbers;
            a region that is not a :class:`Region` with an id and a finite ``(K >= 3, 2)``
            polygon.
    """
    if not isinstance(value, Estimate):
        raise PluginOutputError(f"{who}: estimate() returned {type(value).__name__}, not Estimate")
    try:
        pose = [float(v) for v in value.pose]
    except (TypeError, ValueError) as exc:
        raise PluginOutputError(f"{who}: pose is not numeric: {value.pose!r}") from exc
    if len(pose) != 3:
        raise PluginOutputError(f"{who}: pose must have 3 values (x, y, theta), got {len(pose)}")
    if not all(math.isfinite(v) for v in pose):
        raise PluginOutputError(f"{who}: pose is not finite: {pose}")
    cov = np.asarray(value.covariance, dtype=np.float64)
    if cov.shape != (3, 3):
        raise PluginOutputError(f"{who}: covariance must be 3x3, got shape {cov.shape}")
    c = cov.tolist()  # nine Python floats: cheaper to check than numpy calls on a 3x3
    if not all(math.isfinite(v) for row in c for v in row):
        raise PluginOutputError(f"{who}: covariance is not finite")
    scale = max(1.0, max(abs(v) for row in c for v in row))
    asym = max(abs(c[0][1] - c[1][0]), abs(c[0][2] - c[2][0]), abs(c[1][2] - c[2][1]))
    if c[0][0] < 0 or c[1][1] < 0 or c[2][2] < 0 or asym > 1e-6 * scale:
        raise PluginOutputError(f"{who}: covariance must be symmetric with a non-negative diagonal")
    samples = None
    if value.samples is not None:
        samples = np.asarray(value.samples, dtype=np.float64)
        if samples.ndim != 2 or samples.shape[1] != 3 or not np.all(np.isfinite(samples)):
            raise PluginOutputError(f"{who}: samples must be a finite (N, 3) array")
    weights = None
    if value.weights is not None:
        weights = np.asarray(value.weights, dtype=np.float64)
        n = None if samples is None else samples.shape[0]
        if weights.ndim != 1 or (n is not None and weights.shape[0] != n):
            raise PluginOutputError(f"{who}: weights must be (N,) matching the samples")
        if not np.all(np.isfinite(weights)) or np.any(weights < 0):
            raise PluginOutputError(f"{who}: weights must be finite and non-negative")
    region = None
    if value.region is not None:
        region = _check_region(value.region, who)
    return Estimate(
        pose=Pose2D(pose[0], pose[1], pose[2]),
        covariance=cov,
        samples=samples,
        weights=weights,
        figures=check_figures(value.figures, who),
        region=region,
    )


def _check_region(value: Any, who: str) -> Region:
    if not isinstance(value, Region) or not isinstance(value.id, str) or not value.id:
        raise PluginOutputError(f"{who}: region must be a Region with a non-empty id")
    poly = np.asarray(value.polygon, dtype=np.float64)
    if poly.ndim != 2 or poly.shape[1] != 2 or len(poly) < 3 or not np.all(np.isfinite(poly)):
        raise PluginOutputError(f"{who}: region polygon must be a finite (K >= 3, 2) array")
    return replace(value, polygon=poly)  # a Region subclass keeps its extra fields (LEM's parts)


def check_monitor_output(value: Any, who: str) -> MonitorOutput:
    """Check a monitor's output.

    Raises:
        PluginOutputError: Not a :class:`MonitorOutput`, events not a sequence of non-empty
            strings, or figures not finite numbers.
    """
    if not isinstance(value, MonitorOutput):
        raise PluginOutputError(
            f"{who}: evaluate() returned {type(value).__name__}, not MonitorOutput"
        )
    events: Any = value.events
    if isinstance(events, str) or not all(isinstance(e, str) and e for e in events):
        raise PluginOutputError(f"{who}: events must be a sequence of event names, got {events!r}")
    return MonitorOutput(events=tuple(events), figures=check_figures(value.figures, who))
