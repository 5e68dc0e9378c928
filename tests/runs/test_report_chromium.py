"""The report page renders its images in a real browser (headless Debian Chromium)."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from smartloc.maps.grid import OccupancyGrid
from smartloc.runs import ParticleSnapshot, RunDirectory, summarize_cycles

# A script in the page the test writes (not in the report itself): it counts the images the
# browser decoded and writes the count into the document title, which --dump-dom prints.
_PROBE = """<script>
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  var ok = imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length;
  document.title = 'decoded ' + ok + ' of ' + imgs.length;
});
</script>"""


def _browser() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name)
        if found:
            return found
    pytest.skip("Chromium is not installed (Debian: apt-get install chromium)")


def _run(tmp_path: Path) -> Path:
    cycles = []
    for i in range(20):
        source = "none" if i < 4 else "localizer"
        truth = [1.0 + 0.1 * i, 2.0, 0.0]
        cycles.append(
            {
                "cycle": i,
                "time": float(i),
                "pose": None if source == "none" else [truth[0] + 0.02, 2.0, 0.0],
                "pose_source": source,
                "inputs": {"truth": truth},
                "events": ["LocSucc" if source == "localizer" else "NotLocSucc"],
                "fired": [],
                "marking": {"P1": 1} if source == "localizer" else {"P2": 1},
            }
        )
    occ = np.zeros((60, 80), dtype=bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    grid = OccupancyGrid.from_masks(occ, 0.05)
    snap = ParticleSnapshot(4, "first absolute pose", np.array([[1.4, 2.0, 0.0]]))
    files = RunDirectory(tmp_path / "run").finish(
        cycles, summarize_cycles(cycles), grid=grid, snapshots=[snap], places=["P1", "P2"]
    )
    return Path(files["report"])


def test_report_images_render_in_headless_chromium(tmp_path: Path) -> None:
    browser = _browser()
    report = _run(tmp_path)
    page = report.read_text(encoding="utf-8").replace("</body>", _PROBE + "</body>")
    probe = tmp_path / "probe.html"
    probe.write_text(page, encoding="utf-8")
    out = subprocess.run(
        [
            browser,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--allow-file-access-from-files",
            f"--user-data-dir={tmp_path / 'profile'}",
            "--virtual-time-budget=5000",
            "--dump-dom",
            probe.as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    assert "<title>decoded 5 of 5</title>" in out.stdout, out.stdout[:500]
