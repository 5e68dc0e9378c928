from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from click.testing import CliRunner
from PIL import Image

from smartloc.bench.raycast import RaycastBenchOptions, command, run_raycast_bench


def _map(tmp_path: Path) -> Path:
    img = np.full((60, 80), 254, dtype=np.uint8)
    img[0, :] = img[-1, :] = 0
    img[:, 0] = img[:, -1] = 0
    img[20:40, 30:34] = 0
    path = tmp_path / "box.png"
    Image.fromarray(img, mode="L").save(path)
    return path


def test_bench_reports_every_method_on_the_same_queries(tmp_path: Path) -> None:
    opts = RaycastBenchOptions(
        resolution=0.1, particles=50, uniform_poses=200, beams=12, repeat=1, theta_bins=64
    )
    result = run_raycast_bench(_map(tmp_path), opts)
    assert result["name"] == "raycast" and result["params"]["threads"] == 1
    methods = result["results"]["methods"]
    assert set(methods) == {"exact", "edt", "lut"}
    assert methods["edt"]["error_vs_exact_cells"]["max"] < 1e-3
    lut = methods["lut"]
    assert lut["theta_bins"] == 64 and lut["table_mb"] > 0
    assert lut["particle"]["queries"] == 50 * 12 and lut["uniform"]["queries"] == 200 * 12
    assert set(result["results"]["bars"]) >= {"lut_particle_ok", "lut_uniform_ok", "lut_build_ok"}
    assert lut["uniform"]["queries_per_cpu_s"] > 0 and lut["build_cpu_s"] >= 0


def test_cli_json_is_pure_and_bad_options_exit_2(tmp_path: Path) -> None:
    path = _map(tmp_path)
    runner = CliRunner()
    res = runner.invoke(
        command,
        [
            "--map",
            str(path),
            "--resolution",
            "0.1",
            "--particles",
            "20",
            "--uniform-poses",
            "50",
            "--beams",
            "8",
            "--repeat",
            "1",
            "--format",
            "json",
        ],
    )
    assert res.exit_code in (0, 1), res.output  # 1 only if a speed bar is missed under load
    data = json.loads(res.stdout)
    assert data["results"]["methods"]["lut"]["uniform"]["queries_per_s"] > 0
    from smartloc.cli import main

    res = runner.invoke(main, ["bench", "raycast", "--map", str(tmp_path / "absent.png")])
    assert res.exit_code == 2 and "not found" in res.output
    res = runner.invoke(main, ["bench", "raycast", "--map", str(path), "--beams", "0"])
    assert res.exit_code == 2 and "--beams" in res.output
