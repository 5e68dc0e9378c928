"""Map building over a laser log: registration, the mapping net, and the HIMM grid.

For every scan (seed 001, section 2.1):

1. predict the pose: the last registered pose composed with the odometry motion since;
2. the Hough gate looks at the scan and raises ``Polygonal`` or ``NotPolygonal``; the mapping
   net (``nets/map_building.yaml``) dispatches it, and its marking says whether feature
   matching is used (``feature_matching`` action);
3. the scan is registered against the local reference (the HIMM map of every earlier accepted
   scan around the prediction) by the 27-candidate search, which raises ``Registered`` or
   ``RegistrationFailed``; the net dispatches it and its marking says ``scan: accept`` or
   ``scan: discard``;
4. an accepted scan is integrated into the HIMM grid at its registered pose; a discarded one is
   not, and the pose carries on by odometry.

With registration switched off, every scan is integrated at its odometry pose (the raw map).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field

from smartloc.io.records import LaserScan
from smartloc.mapping.registration import LineExtractor, RegistrationOptions, register_scan
from smartloc.maps.himm import HimmGrid, HimmOptions
from smartloc.net.compiled import compile_net
from smartloc.net.engine import Marking, marking_to_dict, run_cycle, start
from smartloc.net.io import load_net
from smartloc.resources import find_bundled_net
from smartloc.se2 import between, compose, wrap_angle
from smartloc.similarity import LineFeature

__all__ = ["MapBuilder", "MapBuilderOptions", "ScanOutcome"]

FloatArray = npt.NDArray[np.float64]

#: Finds the line features of a scan and says whether the scan is polygonal.
LineDetector = Callable[[LaserScan], Sequence[LineFeature]]


class MapBuilderOptions(BaseModel):
    """Options of map building (the ``smartloc map build`` flags map onto these)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    himm: HimmOptions = Field(default_factory=HimmOptions)
    registration: RegistrationOptions = Field(default_factory=RegistrationOptions)
    register_scans: bool = Field(True, description="Register scans (False: raw odometry map).")
    reference_radius: float = Field(
        20.0, gt=0, description="Local reference: accepted scans' cells within this, metres [G]."
    )
    accept_unmapped: bool = Field(
        True,
        description="Accept a scan at its prediction when fewer than the registration's "
        "min_beams beams meet the reference map: there is nothing to register against yet "
        "(a new region, or an original-HIMM map whose cells have not reached the occupied "
        "value); False discards it [G].",
    )
    max_correction_xy: float | None = Field(
        0.25,
        gt=0,
        description="Discard a registration that moves the pose farther than this from the "
        "odometry prediction, metres per scan; the limit grows by the same amount with each "
        "scan discarded in a row (the drift since the last accepted scan). None: no limit [G].",
    )
    max_correction_theta_deg: float | None = Field(
        12.0,
        gt=0,
        description="Likewise for the heading, degrees per scan; None: no limit [G].",
    )
    net: Path | None = Field(
        None, description="The mapping net; None uses the bundled nets/map_building.yaml."
    )


@dataclass(frozen=True)
class ScanOutcome:
    """What happened to one scan (one line of ``registration.jsonl``).

    Attributes:
        index: 0-based scan number.
        timestamp: Scan time, seconds.
        pose: The pose the scan is placed at (registered, or predicted when discarded).
        predicted: The odometry-predicted pose.
        iterations: Candidate rounds of the registration (0 when not registered).
        certainty: Registration certainty (NaN when not registered).
        polygonal: Whether the Hough gate found a line feature in the scan.
        feature_matching: Whether feature matching (ASF) was used.
        accepted: Whether the scan entered the map.
        events: The events dispatched to the mapping net.
        marking: The mapping net's stable marking after the scan.
    """

    index: int
    timestamp: float
    pose: tuple[float, float, float]
    predicted: tuple[float, float, float]
    iterations: int
    certainty: float
    polygonal: bool
    feature_matching: bool
    accepted: bool
    events: tuple[str, ...]
    marking: dict[str, int]

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready mapping (NaN certainty becomes null)."""
        return {
            "scan": self.index,
            "time": self.timestamp,
            "pose": list(self.pose),
            "predicted": list(self.predicted),
            "iterations": self.iterations,
            "certainty": None if np.isnan(self.certainty) else self.certainty,
            "polygonal": self.polygonal,
            "feature_matching": self.feature_matching,
            "accepted": self.accepted,
            "events": list(self.events),
            "marking": self.marking,
        }


@dataclass
class MapBuilder:
    """Builds a HIMM map from scans, deciding through the mapping net.

    Args:
        options: Builder options.
        line_detector: Hough line features of a scan (polygonal iff non-empty); ``None``
            treats every scan as non-polygonal.
        simulated_lines: Line features of an expected range image ``(ranges, angles,
            max_range)``, for ASF during registration; ``None`` never matches features, even
            where the net's marking asks for it.
    """

    options: MapBuilderOptions = field(default_factory=MapBuilderOptions)
    line_detector: LineDetector | None = None
    simulated_lines: LineExtractor | None = None
    grid: HimmGrid = field(init=False)
    outcomes: list[ScanOutcome] = field(init=False, default_factory=list)

    def __post_init__(self) -> None:
        self.grid = HimmGrid(self.options.himm)
        path = self.options.net or find_bundled_net("map_building")
        if path is None:  # pragma: no cover - the net ships with the package
            raise FileNotFoundError("the bundled nets/map_building.yaml is missing")
        net = load_net(path)
        self._cnet = compile_net(net)
        self._actions = net.actions
        self._marking: Marking = start(self._cnet).marking
        self._pose: FloatArray | None = None
        self._odometry: FloatArray | None = None
        self._discarded_in_a_row = 0

    def _dispatch(self, event: str) -> dict[str, Any]:
        self._marking = run_cycle(self._cnet, self._marking, [event]).marking
        actions: dict[str, Any] = {}
        for place, tokens in marking_to_dict(self._cnet, self._marking).items():
            if tokens:
                actions.update(self._actions.get(place, {}))
        return actions

    def _plausible(self, correction: FloatArray) -> bool:
        """Whether a registration's correction of the prediction is within the limits."""
        o = self.options
        scale = 1 + self._discarded_in_a_row
        shift = float(np.hypot(correction[0], correction[1]))
        turn = abs(float(np.degrees(wrap_angle(correction[2]))))
        if o.max_correction_xy is not None and shift > o.max_correction_xy * scale:
            return False
        return o.max_correction_theta_deg is None or turn <= o.max_correction_theta_deg * scale

    def add(self, scan: LaserScan) -> ScanOutcome:
        """Register (or place) one scan and integrate it when the net accepts it."""
        odometry = np.asarray(scan.odometry or (0.0, 0.0, 0.0), dtype=np.float64)
        if self._pose is None or self._odometry is None:
            predicted = odometry.copy()
        else:
            predicted = compose(self._pose, between(self._odometry, odometry))
        self._odometry = odometry
        offset = np.asarray(scan.laser_offset, dtype=np.float64)
        events: list[str] = []
        lines: Sequence[LineFeature] = ()
        if self.line_detector is not None:
            lines = self.line_detector(scan)
        event = "Polygonal" if lines else "NotPolygonal"
        events.append(event)
        actions = self._dispatch(event)
        use_features = bool(actions.get("feature_matching")) and self.simulated_lines is not None
        first = not self.outcomes
        iterations, certainty = 0, float("nan")
        pose = predicted
        if self.options.register_scans and not first:
            reference = self.grid.window(predicted, self.options.reference_radius)
            result = register_scan(
                scan,
                predicted,
                reference,
                self.options.registration,
                laser_offset=offset,
                scan_lines=lines if use_features else (),
                line_extractor=self.simulated_lines if use_features else None,
            )
            iterations, certainty = result.iterations, result.certainty
            unmapped = result.beams_compared < self.options.registration.min_beams
            ok = result.accepted and self._plausible(np.asarray(result.pose) - predicted)
            if unmapped and self.options.accept_unmapped:
                ok, result_pose = True, predicted
            else:
                result_pose = np.asarray(result.pose)
            event = "Registered" if ok else "RegistrationFailed"
            pose = result_pose if ok else predicted
        else:
            event = "Registered"
        events.append(event)
        actions = self._dispatch(event)
        accepted = actions.get("scan") == "accept"
        if not accepted:
            pose = predicted
        else:
            self.grid.integrate(compose(pose, offset), scan.ranges, scan.angles, scan.max_range)
        self._pose = np.asarray(pose, dtype=np.float64)
        self._discarded_in_a_row = 0 if accepted else self._discarded_in_a_row + 1
        outcome = ScanOutcome(
            index=len(self.outcomes),
            timestamp=scan.timestamp,
            pose=(float(pose[0]), float(pose[1]), float(pose[2])),
            predicted=(float(predicted[0]), float(predicted[1]), float(predicted[2])),
            iterations=iterations,
            certainty=certainty,
            polygonal=bool(lines),
            feature_matching=use_features,
            accepted=accepted,
            events=tuple(events),
            marking=marking_to_dict(self._cnet, self._marking),
        )
        self.outcomes.append(outcome)
        return outcome

    def add_all(self, scans: Iterable[LaserScan]) -> list[ScanOutcome]:
        """Add every scan; returns their outcomes."""
        return [self.add(s) for s in scans]

    def trajectory(self) -> tuple[FloatArray, FloatArray]:
        """``(timestamps (N,), poses (N, 3))`` of every scan so far."""
        t = np.array([o.timestamp for o in self.outcomes], dtype=np.float64)
        p = np.array([o.pose for o in self.outcomes], dtype=np.float64).reshape(-1, 3)
        return t, p

    def summary(self) -> dict[str, Any]:
        """Counts of accepted and discarded scans, feature-matching use and iterations."""
        n = len(self.outcomes)
        accepted = sum(o.accepted for o in self.outcomes)
        registered = [o for o in self.outcomes if o.iterations]
        return {
            "scans": n,
            "accepted": accepted,
            "discarded": n - accepted,
            "polygonal_scans": sum(o.polygonal for o in self.outcomes),
            "feature_matching_scans": sum(o.feature_matching for o in self.outcomes),
            "mean_iterations": float(np.mean([o.iterations for o in registered]))
            if registered
            else 0.0,
            "himm": self.options.himm.method,
            "registered": self.options.register_scans,
        }
