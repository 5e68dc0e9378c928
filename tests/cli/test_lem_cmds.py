from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from click.testing import CliRunner, Result

from smartloc.cli import main
from smartloc_lem.lemset import load_lemset


def _run(*args: str) -> Result:
    return CliRunner().invoke(main, list(args))


def test_build_then_render(tmp_path: Path) -> None:
    out = tmp_path / "office.npz"
    # a coarse viewpoint grid keeps the test fast; the default is 0.3 m
    res = _run("lem", "build", "office_floor", "--out", str(out), "--spacing", "2",
               "--format", "json")  # fmt: skip
    assert res.exit_code == 0, res.output
    info = json.loads(res.stdout)
    assert info["subdivisions"] == 26 and info["world"] == "office_floor"
    assert info["source"] == "viewpoints" and info["templates"] >= 26
    ls = load_lemset(out)
    assert len(ls) == 26 and len(ls.views) == info["templates"]
    assert ls.options.viewpoint_spacing_m == 2.0
    assert info["occupied_cells"] == [int(n) for n in np.count_nonzero(ls.rasters, axis=(1, 2))]
    png = tmp_path / "office.png"
    res = _run("lem", "render", str(out), "--out", str(png), "--template", "E19")
    assert res.exit_code == 0, res.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    before = png.read_bytes()
    res = _run("lem", "render", str(out), "--out", str(png))
    assert res.exit_code == 2 and "--overwrite" in res.output
    assert png.read_bytes() == before
    assert _run("lem", "render", str(out), "--out", str(png), "--overwrite").exit_code == 0


def test_build_never_overwrites_silently(tmp_path: Path) -> None:
    out = tmp_path / "c.npz"
    out.write_bytes(b"precious")
    res = _run("lem", "build", "corridor", "--out", str(out))
    assert res.exit_code == 2
    assert "--overwrite" in res.output
    assert out.read_bytes() == b"precious"
    res = _run("lem", "build", "corridor", "--out", str(out), "--overwrite", "--cell", "0.2",
               "--size", "64", "--spacing", "1")  # fmt: skip
    assert res.exit_code == 0, res.output
    assert load_lemset(out).options.template.size == 64


def test_bad_inputs_exit_2_without_traceback(tmp_path: Path) -> None:
    res = _run("lem", "build", "exhibition_hall", "--out", str(tmp_path / "h.npz"))
    assert res.exit_code == 2
    assert "no convex subdivisions" in res.output
    assert "Traceback" not in res.output
    res = _run("lem", "build", "office_floor", "--out", str(tmp_path / "x.bin"))
    assert res.exit_code == 2 and ".npz" in res.output
    res = _run("lem", "build", "office_floor", "--out", str(tmp_path / "o.npz"), "--size", "63")
    assert res.exit_code == 2 and "even" in res.output
    bad = tmp_path / "bad.npz"
    bad.write_text("nope")
    res = _run("lem", "render", str(bad), "--out", str(tmp_path / "b.png"))
    assert res.exit_code == 2
    assert "smartloc lem build" in res.output
    empty = tmp_path / "empty.npz"
    empty.write_bytes(b"")
    for given, says in ((empty, "cannot read it as .npz"), (tmp_path, "a folder")):
        res = _run("lem", "render", str(given), "--out", str(tmp_path / "e.png"))
        assert res.exit_code == 2, res.output
        assert says in res.output and "Traceback" not in res.output


def test_render_unknown_subdivision(tmp_path: Path) -> None:
    out = tmp_path / "c.npz"
    assert _run("lem", "build", "corridor", "--out", str(out), "--source", "walls").exit_code == 0
    res = _run("lem", "render", str(out), "--out", str(tmp_path / "c.png"), "--template", "E99")
    assert res.exit_code == 2 and "E99" in res.output


def test_help_has_examples() -> None:
    for sub in ("build", "render"):
        res = _run("lem", sub, "--help")
        assert res.exit_code == 0 and "Example" in res.output
