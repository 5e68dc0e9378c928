"""The CMU Wean Hall map format (BeeSoft ``wean.dat``, plain or gzip-compressed).

The file is a header of ``robot_specifications->key value`` lines, a line
``global_map[0]: <size_y> <size_x>`` and then ``size_x`` lines of ``size_y`` numbers each: the
line index is the cell's x, the position in the line its y (exactly how the reference reader
``bee-map.c`` reads it). A value of -1 is unknown.

What the other values mean: ``instruct.txt`` beside the data calls them P(occupied), but the
reference reader stores ``1 - value`` as the occupancy and the data agree with it (the
corridors read 1.000 and the walls 0.000), so a value is P(free) and a cell's occupancy is
``1 - value`` [R, bee-map.c]. The resolution comes from ``robot_specifications->resolution``
(centimetres); ``autoshifted_x/y`` (centimetres) become the origin [G].
"""

from __future__ import annotations

import gzip
import re
from pathlib import Path

import numpy as np

from smartloc.errors import MapFileError
from smartloc.maps.grid import UNKNOWN, OccupancyGrid
from smartloc.se2 import Pose2D

__all__ = ["read_wean_map"]

_PREFIX = "robot_specifications->"
_HINT = "a BeeSoft map has header lines, 'global_map[0]: <size_y> <size_x>', then the cells"


def _read_text(path: Path) -> str:
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise MapFileError.single("map file not found", file=str(path)) from None
    except OSError as exc:
        raise MapFileError.single(f"cannot read the file: {exc.strerror}", file=str(path)) from None
    if raw[:2] == b"\x1f\x8b":
        try:
            raw = gzip.decompress(raw)
        except (OSError, EOFError) as exc:
            raise MapFileError.single(f"broken gzip data: {exc}", file=str(path)) from None
    try:
        return raw.decode("ascii")
    except UnicodeDecodeError as exc:
        raise MapFileError.single(
            f"not a text file (byte {exc.start} is not ASCII)", file=str(path), hint=_HINT
        ) from None


def read_wean_map(path: str | Path) -> OccupancyGrid:
    """Read a BeeSoft ``.dat`` map such as ``../shared/data/laser/cmu-wean/wean.dat.gz``.

    Args:
        path: The map file (gzip-compressed or not).

    Returns:
        The grid: row ``j`` is y, column ``i`` is x; values are ``100 * (1 - file value)``
        percent occupied, -1 unknown.

    Raises:
        MapFileError: The file is missing, the header is malformed, a line has the wrong number
            of cells or a cell is not a number in [0, 1] or -1; located at the line and column.
    """
    p = Path(path)
    name = str(path)
    lines = _read_text(p).splitlines()
    header: dict[str, str] = {}
    start = None
    for n, line in enumerate(lines):
        text = line.strip()
        if text.startswith("global_map[0]"):
            start = n
            break
        if text.startswith(_PREFIX):
            key, _, value = text[len(_PREFIX) :].partition(" ")
            header[key] = value.strip()
        elif text:
            raise MapFileError.single(
                f"unexpected header line {text[:40]!r}", file=name, line=n + 1, column=1, hint=_HINT
            )
    if start is None:
        raise MapFileError.single("no 'global_map[0]:' line", file=name, hint=_HINT)
    fields = lines[start].split(":", 1)[1].split() if ":" in lines[start] else []
    try:
        size_y, size_x = (int(f) for f in fields)
    except ValueError:
        raise MapFileError.single(
            "expected 'global_map[0]: <size_y> <size_x>'",
            file=name,
            line=start + 1,
            column=1,
            hint="two positive integers",
        ) from None
    if size_x < 1 or size_y < 1:
        raise MapFileError.single("map sizes must be positive", file=name, line=start + 1, column=1)
    try:
        res_cm = float(header.get("resolution", "10"))
        off_x = float(header.get("autoshifted_x", "0"))
        off_y = float(header.get("autoshifted_y", "0"))
    except ValueError as exc:
        raise MapFileError.single(f"bad header number: {exc}", file=name, hint=_HINT) from None
    if not res_cm > 0:
        raise MapFileError.single("resolution must be positive (centimetres)", file=name)

    body = [(n, line) for n, line in enumerate(lines[start + 1 :], start=start + 1) if line.strip()]
    if len(body) != size_x:
        where = body[size_x][0] + 1 if len(body) > size_x else len(lines)
        raise MapFileError.single(
            f"expected {size_x} lines of cells, found {len(body)}",
            file=name,
            line=where,
            column=1,
            hint="the header's global_map[0] sizes must match the data",
        )
    rows = np.empty((size_x, size_y), dtype=np.float64)
    for x, (n, line) in enumerate(body):
        tokens = line.split()
        if len(tokens) != size_y:
            raise MapFileError.single(
                f"expected {size_y} cells on the line, found {len(tokens)}",
                file=name,
                line=n + 1,
                column=1,
            )
        try:
            rows[x] = np.array(tokens, dtype=np.float64)
        except ValueError:
            for k, match in enumerate(re.finditer(r"\S+", line)):
                try:
                    float(match.group())
                except ValueError:
                    raise MapFileError.single(
                        f"cell {k + 1} is not a number: {match.group()!r}",
                        file=name,
                        line=n + 1,
                        column=match.start() + 1,
                    ) from None
    bad = ~(((rows >= 0.0) & (rows <= 1.0)) | (rows == -1.0))
    if bad.any():
        x, y = (int(i) for i in np.argwhere(bad)[0])
        raise MapFileError.single(
            f"cell {y + 1} is {rows[x, y]:g}; cells must be -1 (unknown) or in [0, 1]",
            file=name,
            line=body[x][0] + 1,
            hint="values are probabilities",
        )
    values = np.where(rows < 0, UNKNOWN, np.rint(100.0 * (1.0 - rows))).astype(np.int8)
    res = res_cm / 100.0
    return OccupancyGrid(
        values=np.ascontiguousarray(values.T),
        resolution=res,
        origin=Pose2D(off_x / 100.0, off_y / 100.0, 0.0),
    )
