"""Opening text files that may be gzip-compressed, and the skip/error bookkeeping of readers."""

from __future__ import annotations

import gzip
import io
import math
import re
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO

import numpy as np
import numpy.typing as npt

from smartloc.errors import InputFileError

__all__ = ["LineIssues", "open_text", "read_lines", "read_number_rows"]

_GZIP_MAGIC = b"\x1f\x8b"


def open_text(path: str | Path) -> IO[str]:
    """Open a text file for reading, transparently decompressing gzip (by content, not name).

    Raises:
        InputFileError: The file does not exist or cannot be read.
    """
    p = Path(path)
    try:
        raw = p.open("rb")
        # Peek, not read: the file is opened once, so a pipe or FIFO (``<(zcat log.gz)``) loses
        # nothing to the probe.
        magic = raw.peek(2)[:2]
    except FileNotFoundError:
        raise InputFileError.single(
            "file not found", file=str(path), hint="check the path (relative to where you run)"
        ) from None
    except IsADirectoryError:
        raise InputFileError.single("is a directory, expected a log file", file=str(path)) from None
    except OSError as exc:
        raise InputFileError.single(f"cannot read: {exc.strerror}", file=str(path)) from None
    if magic == _GZIP_MAGIC:
        return io.TextIOWrapper(_GzipOwningFile(raw), encoding="utf-8", errors="replace")
    return io.TextIOWrapper(raw, encoding="utf-8", errors="replace")


class _GzipOwningFile(gzip.GzipFile):
    """A gzip reader over an open binary file that it closes with itself."""

    def __init__(self, raw: IO[bytes]) -> None:
        super().__init__(fileobj=raw, mode="rb")
        self._raw = raw

    def close(self) -> None:
        try:
            super().close()
        finally:
            self._raw.close()


def read_lines(path: str | Path) -> Iterator[tuple[int, str]]:
    """Yield ``(line_number, line)`` with 1-based numbers, streaming.

    Raises:
        InputFileError: The file cannot be opened, or the gzip stream is corrupt.
    """
    with open_text(path) as fh:
        try:
            yield from enumerate(fh, start=1)
        except (OSError, EOFError) as exc:  # truncated or corrupt gzip stream
            raise InputFileError.single(
                f"the compressed stream is corrupt or truncated ({exc})",
                file=str(path),
                hint="re-download or re-compress the file",
            ) from None


@dataclass
class LineIssues:
    """Skipped lines and repaired readings of one log, counted by reason.

    Attributes:
        skipped: Reason -> number of lines skipped for it.
        first_line: Reason -> the first line number where it happened.
        repaired: Reason -> number of individual readings marked invalid (e.g. NaN ranges).
    """

    skipped: Counter[str] = field(default_factory=Counter)
    first_line: dict[str, int] = field(default_factory=dict)
    repaired: Counter[str] = field(default_factory=Counter)

    def skip(self, reason: str, line: int) -> None:
        """Count one skipped line."""
        self.skipped[reason] += 1
        self.first_line.setdefault(reason, line)

    def repair(self, reason: str, count: int, line: int) -> None:
        """Count ``count`` readings of a line marked invalid."""
        if count:
            self.repaired[reason] += count
            self.first_line.setdefault(reason, line)

    @property
    def total_skipped(self) -> int:
        """Number of lines skipped for any reason."""
        return sum(self.skipped.values())

    def to_dict(self) -> dict[str, object]:
        """A JSON-ready summary."""
        return {
            "skipped_lines": dict(self.skipped),
            "repaired_readings": dict(self.repaired),
            "first_line": dict(self.first_line),
        }


def _is_number(word: str) -> bool:
    try:
        float(word)
    except ValueError:
        return False
    return True


def read_number_rows(path: str | Path, columns: str, what: str) -> npt.NDArray[np.float64]:
    """Read a whitespace table of numbers, one row a line; ``#`` starts a comment.

    Args:
        path: The file (plain or gzip).
        columns: The column names, e.g. ``"t x y z qx qy qz qw"``; every row must have as many.
        what: What a row is, for the empty-file message (``"pose"``, ``"relation"``).

    Returns:
        ``(rows, len(columns.split()))`` float array.

    Raises:
        InputFileError: Missing file, a row of the wrong width or with a non-number (names
            the line), or no row at all.
    """
    names = columns.split()
    width = len(names)
    rows: list[list[float]] = []
    for number, raw in read_lines(path):
        text = raw.split("#", 1)[0]
        matches = list(re.finditer(r"\S+", text))
        if not matches:
            continue
        if len(matches) != width:
            first = matches[0].group()
            hint = f"each line holds one {what}: '{columns}'"
            if not _is_number(first):
                hint += f"; this line starts with {first[:40]!r}, not a number"
            raise InputFileError.single(
                f"expected {width} numbers '{columns}', found {len(matches)} fields",
                file=str(path),
                line=number,
                hint=hint,
            )
        row: list[float] = []
        for name, match in zip(names, matches, strict=True):
            try:
                value = float(match.group())
            except ValueError:
                value = math.nan
                problem = f"{name} is not a number: {match.group()!r}"
            else:
                problem = f"{name} is {value} (not a finite number)"
            if not math.isfinite(value):
                raise InputFileError.single(
                    problem,
                    file=str(path),
                    line=number,
                    column=match.start() + 1,
                    hint=f"every field of '{columns}' must be a finite number",
                )
            row.append(value)
        rows.append(row)
    if not rows:
        raise InputFileError.single(f"no {what} in the file", file=str(path))
    return np.array(rows, dtype=np.float64)
