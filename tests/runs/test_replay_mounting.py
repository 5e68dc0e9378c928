"""replay: the config's laser mounting counts like the log's own, map from the reference too."""

from __future__ import annotations

import gzip
import math
from pathlib import Path

import yaml

from smartloc.runs.replay import ReplayOptions, replay
from tests.conftest import REPO, shared_file

AHEAD = 0.2  # the laser sits this far ahead of the robot centre, m


def _logs(tmp_path: Path) -> tuple[Path, Path, Path]:
    """The first 40 Intel scans as a robot whose centre is 0.2 m behind the laser."""
    raw = shared_file("laser/intel-910-raw.clf.gz")
    reference = shared_file("laser/intel-910-gmapping.tum.gz")
    lines = []
    with gzip.open(raw, "rt", encoding="utf-8") as fh:
        for line in fh:
            if not line.startswith("FLASER"):
                continue
            f = line.split()
            n = int(f[1])
            ox, oy, th = (float(v) for v in f[2 + n + 3 : 2 + n + 6])
            cx, cy = ox - AHEAD * math.cos(th), oy - AHEAD * math.sin(th)
            tail = f[2 + n + 6 :]
            pose = f"{ox:.6f} {oy:.6f} {th:.6f} {cx:.6f} {cy:.6f} {th:.6f}"
            lines.append(" ".join([*f[: 2 + n], pose, *tail]))
            if len(lines) == 40:
                break
    bare = tmp_path / "bare.log"
    bare.write_text("\n".join(lines) + "\n", encoding="utf-8")
    declared = tmp_path / "declared.log"
    declared.write_text(f"PARAM robot_frontlaser_offset {AHEAD}\n" + bare.read_text(), "utf-8")
    ref = tmp_path / "centre.tum"
    out = []
    with gzip.open(reference, "rt", encoding="utf-8") as fh:
        for line in fh:
            if line.startswith("#") or not line.strip():
                continue
            t, x, y, z, qx, qy, qz, qw = (float(v) for v in line.split())
            th = 2 * math.atan2(qz, qw)
            out.append(
                f"{t:.6f} {x - AHEAD * math.cos(th):.6f} {y - AHEAD * math.sin(th):.6f}"
                f" {z} {qx} {qy} {qz} {qw}"
            )
    ref.write_text("\n".join(out) + "\n", encoding="utf-8")
    return bare, declared, ref


def _config(tmp_path: Path) -> Path:
    data = yaml.safe_load((REPO / "configs" / "replay_intel.yaml").read_text(encoding="utf-8"))
    data.setdefault("sensors", {}).setdefault("laser", {})["offset"] = [AHEAD, 0.0, 0.0]
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def test_the_configs_mounting_gives_the_run_the_logs_param_gives(tmp_path: Path) -> None:
    bare, declared, ref = _logs(tmp_path)
    by_param = replay(ReplayOptions(log=declared, reference=ref, max_scans=25), out=None)
    by_config = replay(
        ReplayOptions(log=bare, reference=ref, max_scans=25, config=_config(tmp_path)), out=None
    )
    for key in ("position_error_m", "heading_error_deg", "pose_source_share", "events"):
        assert by_config.summary[key] == by_param.summary[key], key
