"""Replays: a recorded log as the input source, and scripted figures as a localizer.

- Source ``recorded``: the frames of a recorded file (JSON lines of frames, or a CARMEN log),
  see :class:`smartloc.sources.RecordedSource`.
- Localizer ``replay_figures``: reports, cycle after cycle, the quality figures of a figures
  file instead of computing them. It reproduces published runs (the v(s) / reliability /
  corruption sequences of seed 001's Fig. 8 and Fig. 9) end to end through the monitors, the
  net and the behaviours, and lets a net be exercised without a map. Its pose is the row's
  ``pose`` when given, otherwise the odometry chained from the previous one; its covariance is
  ``diag(v/2, v/2, sigma_theta²)`` with v = v(s) in m².

The figures file (YAML, validated with file/line/column errors)::

    format: 1
    description: Seed 001, Fig. 8
    cycles:
      - figures: {v_s_mm2: 91494439, reliability: 0.12}
      - figures: {v_s_mm2: 29988312, reliability: 0.74}
        pose: [1.0, 2.0, 0.0]
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field

from smartloc.errors import ConfigError, Diagnostic, PluginError
from smartloc.filekinds import other_kind
from smartloc.hookspecs import (
    Estimate,
    LocalizerSpec,
    SampleMode,
    SetupContext,
    SourceSpec,
    hookimpl,
)
from smartloc.io.records import LaserScan
from smartloc.se2 import Pose2D, compose
from smartloc.sources import Frame, InputSource, RecordedSource
from smartloc.yamlfile import load_yaml, validate_located

__all__ = [
    "FiguresFile",
    "FiguresRow",
    "RecordedOptions",
    "ReplayFigures",
    "ReplayFiguresOptions",
    "load_figures",
    "smartloc_localizers",
    "smartloc_sources",
]

FloatArray = npt.NDArray[np.float64]


class FiguresRow(BaseModel):
    """The figures of one cycle."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    figures: dict[str, float] = Field(
        description="Figures by name: v_s_mm2 (mm²), reliability, corruption (fractions), ..."
    )
    pose: tuple[float, float, float] | None = Field(
        None, description="Estimated pose [x m, y m, theta rad]; omit to chain the odometry."
    )


class FiguresFile(BaseModel):
    """A figures file: one row per cycle."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    format: Literal[1] = Field(description="File format version; must be 1.")
    description: str = Field("", description="Where the figures come from.")
    cycles: tuple[FiguresRow, ...] = Field(min_length=1, description="One row per cycle.")


def load_figures(path: Path) -> FiguresFile:
    """Load and validate a figures file.

    Raises:
        ConfigError: The file is missing or invalid (located).
    """
    doc = load_yaml(path, error_cls=ConfigError, defer_duplicates=True)
    try:
        return validate_located(FiguresFile, doc, error_cls=ConfigError)
    except ConfigError as exc:  # a net, a config, a scenario: the first problem says so
        wrong_kind = other_kind(doc.data, "figures file", file=str(path))
        if wrong_kind is None:
            raise
        raise ConfigError([wrong_kind, *exc.diagnostics]) from None


class ReplayFiguresOptions(BaseModel):
    """Options of the ``replay_figures`` localizer."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    path: str = Field(description="Figures file (YAML), relative to the robot config file.")
    on_end: Literal["fail", "repeat_last"] = Field(
        "fail", description="After the last row: fail (a LocalizerFault) or repeat it."
    )
    sigma_theta: float = Field(0.1, gt=0, description="Heading standard deviation, rad [G].")
    initial_pose: tuple[float, float, float] = Field(
        (0.0, 0.0, 0.0), description="Pose before the first row [x m, y m, theta rad]."
    )


class ReplayFigures:
    """A localizer that replays scripted figures."""

    def __init__(self, options: ReplayFiguresOptions, rows: tuple[FiguresRow, ...]) -> None:
        self.options = options
        self._rows = rows
        self._next = 0
        self._row: FiguresRow | None = None
        self._pose = Pose2D(*options.initial_pose)
        self._mode: SampleMode = "global"

    @property
    def sample_mode(self) -> SampleMode:
        """The sample regime last asked for (recorded in the figures as ``tracking``)."""
        return self._mode

    def predict(self, motion: Pose2D, frame: Frame) -> None:
        """Advance to the next row; chain the odometry for the pose."""
        if self._next >= len(self._rows):
            if self.options.on_end == "fail":
                raise PluginError(
                    f"replay_figures: the figures file has {len(self._rows)} rows and the run"
                    " asked for more; add rows or set on_end: repeat_last"
                )
        else:
            self._row = self._rows[self._next]
            self._next += 1
        self._pose = Pose2D.from_array(compose(self._pose.as_array(), motion.as_array()))
        if self._row is not None and self._row.pose is not None:
            self._pose = Pose2D(*self._row.pose)

    def update(self, scan: LaserScan, world_map: Any) -> None:
        """The figures are scripted: the scan changes nothing."""

    def estimate(self) -> Estimate:
        """The row's figures, the pose and a covariance from v(s)."""
        figures = dict(self._row.figures) if self._row is not None else {}
        v_m2 = figures.get("v_s_mm2", math.nan) / 1e6
        var_xy = v_m2 / 2.0 if math.isfinite(v_m2) else 1.0
        cov = np.diag([var_xy, var_xy, self.options.sigma_theta**2])
        figures["tracking"] = 1.0 if self._mode == "tracking" else 0.0
        return Estimate(pose=self._pose, covariance=cov, figures=figures)

    def set_sample_mode(self, mode: SampleMode) -> None:
        """Remember the regime (there are no samples to resize)."""
        self._mode = mode

    def anchor(self, pose: Pose2D, covariance: FloatArray) -> None:
        """Continue from the given pose."""
        self._pose = Pose2D(*pose)


def _resolve(base: Path, path: str) -> Path:
    p = Path(path)
    return p if p.is_absolute() else base / p


def _create_replay(options: ReplayFiguresOptions, context: SetupContext) -> ReplayFigures:
    path = _resolve(context.base_dir, options.path)
    if not path.exists():
        raise ConfigError.single(
            f"figures file not found (options.path {options.path!r})",
            file=str(path),
            hint="a relative path is read from the robot config's folder,"
            f" {context.base_dir.resolve()}",
        )
    figures = load_figures(path)
    return ReplayFigures(options, figures.cycles)


class RecordedOptions(BaseModel):
    """Options of the ``recorded`` source."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    path: str = Field(
        description="Recorded file: frames as .jsonl, or a CARMEN log (.log, .clf, .gz);"
        " relative to the robot config file."
    )
    start: int = Field(0, ge=0, description="Index of the first frame replayed.")
    limit: int | None = Field(None, ge=1, description="Replay at most this many frames.")


def _create_recorded(options: RecordedOptions, context: SetupContext) -> InputSource:
    path = _resolve(context.base_dir, options.path)
    missing = Diagnostic(
        message=f"recorded file not found (source options.path {options.path!r})",
        file=str(path),
        hint=(
            "check the path in the config's source block"
            if Path(options.path).is_absolute()
            else "a relative path is read from the robot config's folder,"
            f" {context.base_dir.resolve()}, not from where you run"
        ),
    )
    return RecordedSource(path, start=options.start, limit=options.limit, missing=missing)


@hookimpl
def smartloc_localizers() -> list[LocalizerSpec[Any]]:
    """The ``replay_figures`` localizer."""
    return [
        LocalizerSpec(
            name="replay_figures",
            options_model=ReplayFiguresOptions,
            create=_create_replay,
            description="scripted figures from a file (reproduces published runs)",
        )
    ]


@hookimpl
def smartloc_sources() -> list[SourceSpec[Any]]:
    """The ``recorded`` input source."""
    return [
        SourceSpec(
            name="recorded",
            options_model=RecordedOptions,
            create=_create_recorded,
            description="frames from a recorded JSONL or CARMEN log",
        )
    ]
