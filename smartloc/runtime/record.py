"""The run record: one JSON line per cycle, after a header line.

``run.jsonl`` starts with a header (``"kind": "header"``: the net and its SHA-256, the config,
the seed, the start-up marking and the transitions its closure fired), followed by one line per
cycle (``"kind": "cycle"``)::

    {"kind": "cycle", "cycle": 3, "time": 12.5,
     "inputs": {"odometry": [x, y, th], "n_beams": 361, "n_valid": 355, "sonar": 2,
                "truth": null},
     "updated": true, "update_next": true,
     "figures": {"v_s_mm2": 29988312.0, "reliability": 0.74, ...},
     "events": ["LocSucc", "NotObstacles"],
     "fired": [["LocSucc", ["t1", "t5", "t8", "t9"]], ["NotObstacles", []]],
     "marking": {"P1": 1, "P4": 1, "P7": 1, "P10": 1, "P11": 1},
     "pose": [x, y, th], "pose_source": "localizer", "covariance": [[...], ...],
     "motion": {"mode": "planned", ...}, "said": [], "faults": []}

Lines are flushed as they are written, so a run that stops keeps every finished cycle.
:func:`read_run` reads a record back with located errors.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from smartloc.errors import InputFileError, OutputFileError

__all__ = [
    "RUN_FORMAT",
    "CycleRecord",
    "RunHeader",
    "RunReader",
    "RunWriter",
    "file_sha256",
    "read_run",
]

#: Version of the run-record format.
RUN_FORMAT = 1


def file_sha256(path: Path) -> str:
    """Hex SHA-256 of a file's bytes."""
    return hashlib.sha256(path.read_bytes()).hexdigest()


@dataclass(frozen=True)
class RunHeader:
    """The first line of a run record.

    Attributes:
        net: The net file the run used (as given).
        net_sha256: Its SHA-256.
        config: The robot config file, or ``None``.
        seed: The run's seed.
        start_marking: The stable marking after the start-up closure.
        start_fired: Transitions the start-up closure fired.
    """

    net: str
    net_sha256: str
    config: str | None
    seed: int
    start_marking: Mapping[str, int]
    start_fired: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready mapping."""
        return {
            "kind": "header",
            "format": RUN_FORMAT,
            "net": self.net,
            "net_sha256": self.net_sha256,
            "config": self.config,
            "seed": self.seed,
            "start_marking": dict(self.start_marking),
            "start_fired": list(self.start_fired),
        }


@dataclass(frozen=True)
class CycleRecord:
    """One cycle of a run (see the module docstring for the JSON form)."""

    cycle: int
    time: float
    inputs: Mapping[str, Any]
    updated: bool
    update_next: bool
    figures: Mapping[str, float]
    events: tuple[str, ...]
    fired: tuple[tuple[str | None, tuple[str, ...]], ...]
    marking: Mapping[str, int]
    pose: tuple[float, float, float] | None
    pose_source: str
    covariance: tuple[tuple[float, ...], ...] | None = None
    motion: Mapping[str, Any] | None = None
    said: tuple[str, ...] = ()
    faults: tuple[Mapping[str, str], ...] = ()
    extra: Mapping[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready mapping (one line of ``run.jsonl``)."""
        out: dict[str, Any] = {
            "kind": "cycle",
            "cycle": self.cycle,
            "time": self.time,
            "inputs": dict(self.inputs),
            "updated": self.updated,
            "update_next": self.update_next,
            "figures": dict(self.figures),
            "events": list(self.events),
            "fired": [[e, list(ts)] for e, ts in self.fired],
            "marking": dict(self.marking),
            "pose": None if self.pose is None else list(self.pose),
            "pose_source": self.pose_source,
            "covariance": None if self.covariance is None else [list(r) for r in self.covariance],
            "motion": None if self.motion is None else dict(self.motion),
            "said": list(self.said),
            "faults": [dict(f) for f in self.faults],
        }
        out.update(self.extra)
        return out


class RunWriter:
    """Writes ``run.jsonl`` line by line, flushing each line."""

    def __init__(self, path: Path, *, overwrite: bool = True) -> None:
        """Open ``path`` for writing.

        Args:
            path: The record file (its folder is created).
            overwrite: Replace an existing file; when False an existing file is an error and
                is left untouched.

        Raises:
            OutputFileError: The file exists (and ``overwrite`` is False) or cannot be written.
        """
        self.path = path
        if not overwrite and path.exists():
            raise OutputFileError(
                f"{path}: a run record is already there; pass --force to overwrite it or choose"
                " another --out folder"
            )
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            self._out: IO[str] = open(path, "w", encoding="utf-8")  # noqa: SIM115 - see close()
        except OSError as exc:
            raise OutputFileError(f"{path}: cannot write the run record: {exc.strerror}") from exc
        self.cycles = 0

    def header(self, header: RunHeader) -> None:
        """Write the header line."""
        self._write(header.to_json())

    def cycle(self, record: CycleRecord) -> None:
        """Write one cycle line."""
        self._write(record.to_json())
        self.cycles += 1

    def _write(self, data: Mapping[str, Any]) -> None:
        self._out.write(json.dumps(data, allow_nan=False, separators=(",", ":")) + "\n")
        self._out.flush()

    def close(self) -> None:
        """Close the file (safe to call twice)."""
        if not self._out.closed:
            self._out.close()

    def __enter__(self) -> RunWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


@dataclass(frozen=True)
class RunReader:
    """A run record read back.

    Attributes:
        path: The file.
        header: Its header line (``None`` when the file has none).
        cycles: The cycle lines as mappings, with their 1-based line numbers.
    """

    path: Path
    header: Mapping[str, Any] | None
    cycles: tuple[tuple[int, Mapping[str, Any]], ...]

    def __iter__(self) -> Iterator[Mapping[str, Any]]:
        return (c for _, c in self.cycles)


_REQUIRED = ("cycle", "events", "marking")


def read_run(path: str | Path) -> RunReader:
    """Read a run record (``run.jsonl``).

    Raises:
        InputFileError: The file is missing, a line is not JSON, or a cycle line lacks
            ``cycle``, ``events`` or ``marking`` (located by line).
    """
    p = Path(path)
    name = str(p)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputFileError.single(
            f"cannot read the run record: {exc.strerror or exc}",
            file=name,
            hint="give the run.jsonl that `smartloc run --out DIR` wrote",
        ) from exc
    except UnicodeDecodeError as exc:
        raise InputFileError.single(
            f"not UTF-8 text (byte {exc.start} cannot be decoded), so not a run record",
            file=name,
            hint="give the run.jsonl that `smartloc run --out DIR` wrote",
        ) from None
    header: Mapping[str, Any] | None = None
    cycles: list[tuple[int, Mapping[str, Any]]] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            data = json.loads(line)
        except json.JSONDecodeError as exc:
            raise InputFileError.single(
                f"not valid JSON: {exc.msg}", file=name, line=lineno, column=exc.colno
            ) from exc
        if not isinstance(data, dict):
            raise InputFileError.single(
                "expected one JSON object per line", file=name, line=lineno, column=1
            )
        kind = data.get("kind", "cycle")
        if kind == "header":
            header = data
            continue
        for key in _REQUIRED:
            if key not in data:
                raise InputFileError.single(
                    f"cycle line has no {key!r}", file=name, line=lineno, path=(key,)
                )
        if not isinstance(data["events"], list) or not all(
            isinstance(e, str) for e in data["events"]
        ):
            raise InputFileError.single(
                "events must be a list of event names", file=name, line=lineno, path=("events",)
            )
        marking = data["marking"]
        if not isinstance(marking, dict) or not all(
            isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in marking.values()
        ):
            raise InputFileError.single(
                "marking must map place ids to token counts",
                file=name,
                line=lineno,
                path=("marking",),
            )
        cycles.append((lineno, data))
    if header is None and not cycles:
        raise InputFileError.single(
            "the run record is empty: no header line and no cycle line",
            file=name,
            hint="give the run.jsonl that `smartloc run --out DIR` wrote",
        )
    return RunReader(path=p, header=header, cycles=tuple(cycles))
