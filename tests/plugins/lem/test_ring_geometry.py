"""The sonar ring the viewpoint templates are drawn with (``LemOptions.view_mounts``).

The ring reaches the sweep (hand-checked from an off-centre mount), the default templates and
cache key are those of the build before the ring existed, a different ring is a different
cache entry, and the ``lem`` localizer refuses readings of another ring than its set's.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from click.testing import CliRunner
from pydantic import ValidationError

from smartloc.errors import ConfigError, PluginError
from smartloc.io.records import LaserScan, SonarReading, even_sonar_ring
from smartloc.se2 import Pose2D
from smartloc.sim.geometry import segments_from_polyline
from smartloc.sim.sensors import SonarMount
from smartloc.sources import Frame
from smartloc_lem.cache import lemset_key
from smartloc_lem.lemset import LemOptions, LemSet, MapGeometry, _disc_segments, build_lemset
from smartloc_lem.localizer import LemLocalizer, LemLocalizerOptions
from smartloc_lem.template import TemplateOptions
from smartloc_lem.views import (
    describe_ring,
    grid_viewpoints,
    ring_mismatch,
    sonar_view,
    view_templates,
)
from tests.io.test_records import PIONEER_MM_DEG, pioneer_mounts

SQUARE = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]])
SQUARE_WALLS = np.column_stack([SQUARE, np.roll(SQUARE, -1, axis=0)])
EXACT = {"cone_deg": 0.0, "rays_per_cone": 1, "specular_deg": 89.0, "max_range": 5.0}
NO_SCAN = LaserScan(0.0, np.zeros(0), 0.0, 0.0, 1.0)


PIONEER = tuple(SonarMount(x_m=x / 1000, y_m=y / 1000, theta_deg=d) for x, y, d in PIONEER_MM_DEG)


# ----------------------------------------------------------------------------- the sweep


def test_an_off_centre_mount_is_cast_from_its_point_at_every_heading() -> None:
    """Hand-computed in the 4 m square, robot at (2, 2), one sonar at (0.5, 0.2) facing ahead.

    Heading 0: the sonar sits at (2.5, 2.2) and reads 1.5 m to x = 4, the return (4, 2.2) is
    (2.0, 0.2) from the robot. Heading 90°: R(90°)·(0.5, 0.2) = (-0.2, 0.5), so it sits at
    (1.8, 2.5), faces +y, reads 1.5 m, return (1.8, 4) = (-0.2, 2.0). Headings 180° and 270°
    likewise: (-2.0, -0.2) and (0.2, -2.0), each 1.5 m.
    """
    mount = np.array([[0.5, 0.2, 0.0]])
    pts, rr = sonar_view(SQUARE_WALLS, (2.0, 2.0), beams=8, mounts=mount, headings=4, **EXACT)
    np.testing.assert_allclose(rr, [1.5, 1.5, 1.5, 1.5], atol=1e-12)
    np.testing.assert_allclose(
        pts, [[2.0, 0.2], [-0.2, 2.0], [-2.0, -0.2], [0.2, -2.0]], atol=1e-12
    )


def test_a_turned_mount_measures_from_its_point_along_its_own_heading() -> None:
    """Robot at (1, 1), heading 0 only; a sonar at (-0.3, 0.4) facing 135° (up-left).

    It sits at (0.7, 1.4); along (cos 135°, sin 135°) it meets x = 0 after 0.7/cos 45° =
    0.98995 m, at (0, 2.1): (-1.0, 1.1) from the robot. The centre ring would read 1.41421 m.
    """
    mount = np.array([[-0.3, 0.4, math.radians(135.0)]])
    pts, rr = sonar_view(SQUARE_WALLS, (1.0, 1.0), beams=8, mounts=mount, headings=1, **EXACT)
    np.testing.assert_allclose(rr, [0.7 * math.sqrt(2)], atol=1e-12)
    np.testing.assert_allclose(pts, [[-1.0, 1.1]], atol=1e-12)


def _room() -> tuple[np.ndarray, np.ndarray]:
    walls = segments_from_polyline(
        [(0, 0), (6, 0), (6, 4), (3.5, 4), (3.5, 3), (3.5, 4), (0, 4)], True
    )
    segs = np.vstack([walls, _disc_segments(np.array([[1.5, 2.0, 0.3]]))])
    vps = grid_viewpoints(np.array([[0, 0], [6, 0], [6, 4], [0, 4.0]]), segs, 0.7, 0.3)
    return vps, segs


def test_the_centred_even_ring_through_the_mounted_path_is_the_default_sweep() -> None:
    """360 sonars at the centre, one heading: bit-identical to the default ``view_beams`` sweep."""
    walls = segments_from_polyline(
        [(0, 0), (6, 0), (6, 4), (3.5, 4), (3.5, 3), (3.5, 4), (0, 4)], True
    )
    segs = np.vstack([walls, _disc_segments(np.array([[1.5, 2.0, 0.3]]))])
    kw = {"cone_deg": 15.0, "rays_per_cone": 5, "specular_deg": 60.0, "max_range": 5.0}
    for origin in ((1.0, 1.0), (3.0, 2.5), (5.2, 3.4)):
        a = sonar_view(segs, origin, beams=360, **kw)
        b = sonar_view(segs, origin, beams=360, mounts=even_sonar_ring(360), headings=1, **kw)
        assert len(a[0]) > 100
        np.testing.assert_array_equal(a[0], b[0])
        np.testing.assert_array_equal(a[1], b[1])


def _digest(arrays: tuple[np.ndarray, ...]) -> str:
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


def test_default_templates_are_those_built_before_the_ring_existed() -> None:
    """The counts of 37 views of a room with a pillar, digest taken with the builder of commit
    f596223 (before ``view_mounts``): the default options build exactly the same arrays."""
    vps, segs = _room()
    assert len(vps) == 37
    counts = view_templates(vps, segs, LemOptions(rotations=8))
    assert [c.shape for c in counts] == [(37, 65), (37, 4, 128), (37, 4, 128)]
    assert _digest(counts) == "7b61e6a2ced8393f655f78901379fd8d2c0806b8218803e5dd355262d6a56755"


def test_the_options_ring_reaches_the_templates(monkeypatch: pytest.MonkeyPatch) -> None:
    import smartloc_lem.views as views

    seen: list[tuple[Any, int]] = []
    real = views.sonar_view

    def spy(*args: Any, **kwargs: Any) -> Any:
        seen.append((kwargs.get("mounts"), kwargs.get("headings", 1)))
        return real(*args, **kwargs)

    monkeypatch.setattr(views, "sonar_view", spy)
    vps, segs = _room()
    opts = LemOptions(rotations=8, view_mounts=PIONEER, view_headings=6)
    pioneer = view_templates(vps[:3], segs, opts)
    assert len(seen) == 3
    for mounts, headings in seen:
        np.testing.assert_allclose(mounts, pioneer_mounts(), atol=1e-12)
        assert headings == 6
    default = view_templates(vps[:3], segs, LemOptions(rotations=8))
    assert seen[-1][0] is None
    assert not np.array_equal(pioneer[1], default[1])  # another ring, other templates


def test_more_headings_pool_a_wider_sweep_of_an_uneven_ring() -> None:
    """One heading of the Pioneer ring sees 16 beams; 24 headings pool 384."""
    vps, segs = _room()
    kw = {"cone_deg": 15.0, "rays_per_cone": 5, "specular_deg": 60.0, "max_range": 5.0}
    one = sonar_view(segs, tuple(vps[5]), beams=360, mounts=pioneer_mounts(), headings=1, **kw)
    many = sonar_view(segs, tuple(vps[5]), beams=360, mounts=pioneer_mounts(), headings=24, **kw)
    assert len(one[0]) <= 16 < len(many[0]) <= 384
    # heading 0 of the pooled sweep is the single sweep
    np.testing.assert_array_equal(many[1][: len(one[1])], one[1])


def test_separate_headings_give_one_template_per_heading() -> None:
    """``separate``: heading ``h``'s template is the one-heading sweep of the ring turned by
    ``ψ_h``; heading 0's is the one-heading union template."""
    vps, segs = _room()
    base = {"rotations": 8, "view_mounts": PIONEER}
    sep = LemOptions(**base, view_headings=3, view_heading_pooling="separate")
    counts = view_templates(vps[:2], segs, sep)
    assert counts[0].shape[0] == 6
    one = view_templates(vps[:2], segs, LemOptions(**base, view_headings=1))
    for c, o in zip(counts, one, strict=True):
        np.testing.assert_array_equal(c[::3], o)
    # the union of 3 headings is the three turned rings' one-heading sweeps, in turn
    kw = {"cone_deg": 15.0, "rays_per_cone": 5, "specular_deg": 60.0, "max_range": 5.0}
    parts = []
    for h in range(3):
        psi = 2 * math.pi * h / 3
        c, s = math.cos(psi), math.sin(psi)
        m = pioneer_mounts()
        turned = np.column_stack(
            [c * m[:, 0] - s * m[:, 1], s * m[:, 0] + c * m[:, 1], m[:, 2] + psi]
        )
        parts.append(sonar_view(segs, tuple(vps[0]), beams=360, mounts=turned, **kw))
    union = sonar_view(segs, tuple(vps[0]), beams=360, mounts=pioneer_mounts(), headings=3, **kw)
    np.testing.assert_allclose(union[0], np.vstack([q[0] for q in parts]), atol=1e-9)
    np.testing.assert_allclose(union[1], np.concatenate([q[1] for q in parts]), atol=1e-9)
    geometry = MapGeometry("box", SQUARE_WALLS, (("A", SQUARE),))
    built = build_lemset(
        geometry, sep.model_copy(update={"viewpoint_spacing_m": 1.5}), np.random.default_rng(0)
    )
    n = len(grid_viewpoints(SQUARE, SQUARE_WALLS, 1.5, 0.3))
    assert len(built.views) == 3 * n
    np.testing.assert_array_equal(built.views.points[::3], built.views.points[1::3])


def test_viewpoints_keep_the_ring_s_reach_from_the_walls() -> None:
    """Grid 0.2, 0.6, ..., 3.8 m: 0.3 m clearance keeps 0.6..3.4 (8 x 8); sonars 0.7 m from
    the centre keep 1.0..3.0 (6 x 6)."""
    ahead, behind = (0.7, 0.0, 0.0), (-0.7, 0.0, 180.0)
    wide = tuple(SonarMount(x_m=x, y_m=y, theta_deg=t) for x, y, t in (ahead, behind))
    opts = LemOptions(
        rotations=8, samples=5, viewpoint_spacing_m=0.4, template=TemplateOptions(size=64),
        view_mounts=wide, view_headings=2,
    )  # fmt: skip
    geometry = MapGeometry("box", SQUARE_WALLS, (("A", SQUARE),))
    assert len(grid_viewpoints(SQUARE, SQUARE_WALLS, 0.4, 0.3)) == 8 * 8
    pts = build_lemset(geometry, opts, np.random.default_rng(0)).views.points
    assert len(pts) == 6 * 6
    assert pts.min() == pytest.approx(1.0) and pts.max() == pytest.approx(3.0)


def test_view_mounts_must_list_sonars() -> None:
    with pytest.raises(ValidationError, match="view_mounts lists no sonars"):
        LemOptions(view_mounts=())


# ----------------------------------------------------------------------------- the cache key


def test_the_default_cache_key_is_unchanged() -> None:
    """Keys of the default sets, computed before the ring options existed (commit f596223)."""
    from smartloc.bench.lem import world_geometry
    from smartloc.sim.world import load_world

    office = world_geometry(load_world("office_floor"))
    assert (
        lemset_key(office, LemOptions(), 0)
        == "12a784b2969981f7130a093fec05a56958bd5f7a14a50c044a3d8b2d8276576f"
    )
    corridor = world_geometry(load_world("corridor"))
    assert (
        lemset_key(corridor, LemOptions(), 0)
        == "831f4ce2a0542ef17bf10a8a96b8ad4e310ea9efeb41fa4d54ceec279ce7f00f"
    )


def test_another_ring_or_heading_count_is_another_cache_entry() -> None:
    geometry = MapGeometry("box", SQUARE_WALLS, (("A", SQUARE),))
    default = lemset_key(geometry, LemOptions(), 0)
    pioneer = lemset_key(geometry, LemOptions(view_mounts=PIONEER), 0)
    assert len({default, pioneer}) == 2
    assert lemset_key(geometry, LemOptions(view_mounts=PIONEER, view_headings=8), 0) != pioneer
    moved = (SonarMount(x_m=0.07, y_m=0.136, theta_deg=90), *PIONEER[1:])
    assert lemset_key(geometry, LemOptions(view_mounts=moved), 0) != pioneer


# ----------------------------------------------------------------------------- the localizer


def _box_viewpoint_set(view_mounts: tuple[SonarMount, ...] | None) -> LemSet:
    """A 4 m room in two subdivisions, coarse viewpoint templates (cheap)."""
    cells = (
        ("A", np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 4.0], [0.0, 4.0]])),
        ("B", np.array([[2.0, 0.0], [4.0, 0.0], [4.0, 4.0], [2.0, 4.0]])),
    )
    options = LemOptions(
        rotations=8, samples=5, viewpoint_spacing_m=1.0, template=TemplateOptions(size=64),
        view_mounts=view_mounts, view_headings=4,
    )  # fmt: skip
    return build_lemset(MapGeometry("box", SQUARE_WALLS, cells), options, np.random.default_rng(0))


@pytest.fixture(scope="module")
def even_set() -> LemSet:
    return _box_viewpoint_set(None)


@pytest.fixture(scope="module")
def pioneer_set() -> LemSet:
    return _box_viewpoint_set(PIONEER)


def _frame(mounts: np.ndarray, t: float = 0.0) -> Frame:
    ranges = np.full(len(mounts), 1.5)
    reading = SonarReading(t, ranges, mounts, 5.0, odometry=Pose2D(0.0, 0.0, 0.0))
    return Frame(time=t, odometry=Pose2D(0.0, 0.0, 0.0), sonar=(reading,))


def _held(loc: LemLocalizer) -> int:
    return len(loc._readings)


def test_pioneer_readings_against_the_centre_ring_set_are_refused_once(even_set: LemSet) -> None:
    loc = LemLocalizer(LemLocalizerOptions(lemset="box.npz", ring_mismatch="error"), even_set)
    with pytest.raises(PluginError) as err:
        loc.predict(Pose2D(0.0, 0.0, 0.0), _frame(pioneer_mounts()))
    text = str(err.value)
    assert "16 sonars at (x m, y m, θ°): (0.069, 0.136, 90)" in text  # the readings' ring
    assert "an even ring at the robot's centre" in text  # the set's ring
    assert "0.256 m from the centre" in text  # the farthest: (-255, ±27) mm
    assert "smartloc lem build WORLD" in text and "--sonar-mounts" in text
    # later readings of that ring are ignored without another error
    loc.predict(Pose2D(0.0, 0.0, 0.0), _frame(pioneer_mounts(), 0.1))
    assert _held(loc) == 0
    # an even ring at the centre (another count, sonar 0 not forward) is the set's ring
    turned = even_sonar_ring(8).copy()
    turned[:, 2] = (turned[:, 2] + 0.3) % (2 * np.pi)
    loc.predict(Pose2D(0.0, 0.0, 0.0), _frame(turned[::-1], 0.2))
    assert _held(loc) == 1


def test_the_set_s_own_ring_is_matched_and_a_moved_sonar_is_named(pioneer_set: LemSet) -> None:
    loc = LemLocalizer(LemLocalizerOptions(lemset="p.npz", ring_mismatch="error"), pioneer_set)
    loc.predict(Pose2D(0.0, 0.0, 0.0), _frame(pioneer_mounts()))
    assert _held(loc) == 1
    loc.update(NO_SCAN, None)
    assert loc.estimate().figures["lem_p_best"] > 0
    moved = pioneer_mounts()
    moved[3, 0] += 0.05
    with pytest.raises(PluginError, match=r"1 of the 16 sonars differ, first sonar 3: 0\.050 m"):
        loc.predict(Pose2D(0.0, 0.0, 0.0), _frame(moved, 0.1))
    with pytest.raises(PluginError, match="the readings have 16 sonars, the set's ring 8"):
        LemLocalizer(
            LemLocalizerOptions(lemset="p.npz", ring_mismatch="error"),
            _box_viewpoint_set(PIONEER[:8]),
        ).predict(Pose2D(0.0, 0.0, 0.0), _frame(pioneer_mounts()))
    with pytest.raises(PluginError, match="an even ring of 16 at the robot's centre"):
        loc.predict(Pose2D(0.0, 0.0, 0.0), _frame(even_sonar_ring(16), 0.2))


def test_by_default_the_mismatch_is_warned_about_once_and_matched_anyway(
    even_set: LemSet, caplog: pytest.LogCaptureFixture
) -> None:
    log = logging.getLogger("test.lem.ring")
    loc = LemLocalizer(LemLocalizerOptions(lemset="b.npz"), even_set, log)
    with caplog.at_level(logging.WARNING, logger="test.lem.ring"):
        for k in range(3):
            loc.predict(Pose2D(0.0, 0.0, 0.0), _frame(pioneer_mounts(), 0.1 * k))
    warnings = [r for r in caplog.records if r.name == "test.lem.ring"]
    assert len(warnings) == 1
    message = warnings[0].getMessage()
    assert "ring_mismatch: warn" in message and "an even ring at the robot's centre" in message
    assert "smartloc lem build WORLD" in message
    assert _held(loc) == 3


def test_the_tolerances_are_options() -> None:
    ring = pioneer_mounts()
    near = ring.copy()
    near[:, 0] += 0.015
    near[:, 2] += math.radians(1.5)
    assert ring_mismatch(ring, near) is None
    assert ring_mismatch(ring, near, tolerance_m=0.01) is not None
    assert ring_mismatch(ring, near, tolerance_deg=1.0) is not None
    assert ring_mismatch(None, even_sonar_ring(16, radius=0.015)) is None
    assert "0.200 m from the centre" in str(ring_mismatch(None, even_sonar_ring(16, 0.2)))
    skewed = even_sonar_ring(4).copy()
    skewed[1, 2] += 0.2
    assert "not evenly spread" in str(ring_mismatch(None, skewed))


def test_paper_tlems_do_not_depend_on_the_ring() -> None:
    walls_set = build_lemset(
        MapGeometry("box", SQUARE_WALLS, (("A", SQUARE),)),
        LemOptions(tlem_source="walls", rotations=8, samples=5),
        np.random.default_rng(0),
    )
    loc = LemLocalizer(LemLocalizerOptions(lemset="w.npz"), walls_set)
    loc.predict(Pose2D(0.0, 0.0, 0.0), _frame(pioneer_mounts()))
    assert _held(loc) == 1


def test_describe_ring() -> None:
    assert describe_ring(None).startswith("an even ring at the robot's centre")
    assert describe_ring(even_sonar_ring(16)) == "an even ring of 16 at the robot's centre"
    assert describe_ring(pioneer_mounts()).endswith("(0.166, 0.027, 10), ...")


# ----------------------------------------------------------------------------- bench and CLI


def test_trial_points_of_the_default_ring_are_the_even_accumulation(office_world: Any) -> None:
    from smartloc.bench.lem import TrialOptions, make_trials, trial_points
    from smartloc_lem.clem import accumulate

    trial = make_trials(office_world, 1, np.random.default_rng(3), TrialOptions())[0]
    angles = 2 * np.pi * np.arange(16) / 16
    for k in (1, 7, 48):
        pts, rr = trial_points(trial, k)
        n = len(trial.readings)
        pick = sorted(np.unique(np.round(np.linspace(n - 1, 0, k)).astype(int)))
        ref_pts, ref_rr = accumulate([trial.readings[i] for i in pick], angles, 5.0)
        np.testing.assert_allclose(pts, ref_pts, atol=1e-12)
        np.testing.assert_array_equal(rr, ref_rr)


def test_pioneer_trials_carry_their_ring_and_place_returns_by_it(office_world: Any) -> None:
    from smartloc.bench.lem import TrialOptions, make_trials, trial_points

    trial = make_trials(
        office_world, 1, np.random.default_rng(3), TrialOptions(sonar_mounts=PIONEER)
    )[0]
    np.testing.assert_allclose(trial.mounts, pioneer_mounts(), atol=1e-12)
    pts, rr = trial_points(trial, 1)  # the last reading, in its own frame
    ranges = trial.readings[-1][0]
    ok = ranges < 5.0
    m = pioneer_mounts()[ok]
    expected = m[:, :2] + ranges[ok, None] * np.column_stack([np.cos(m[:, 2]), np.sin(m[:, 2])])
    np.testing.assert_allclose(pts, expected, atol=1e-12)
    np.testing.assert_array_equal(rr, ranges[ok])


def _sim_file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "sim.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def _pioneer_yaml() -> str:
    rows = "".join(
        f"    - {{x_m: {x / 1000}, y_m: {y / 1000}, theta_deg: {d}}}\n"
        for x, y, d in PIONEER_MM_DEG
    )
    return "sonar:\n  mounts:\n" + rows


def test_read_sonar_ring_from_a_simulator_options_file(tmp_path: Path) -> None:
    from smartloc.bench.lem import read_sonar_ring

    assert read_sonar_ring(_sim_file(tmp_path, _pioneer_yaml())) == PIONEER
    assert read_sonar_ring(_sim_file(tmp_path, "sonar: {count: 24}\n")) is None
    wide = read_sonar_ring(_sim_file(tmp_path, "sonar: {count: 4, ring_radius_m: 0.2}\n"))
    assert wide is not None and len(wide) == 4
    assert wide[1].y_m == pytest.approx(0.2) and wide[1].theta_deg == pytest.approx(90.0)
    with pytest.raises(ConfigError, match=r"sim\.yaml:2:12: sonar\.mounts\[0\]\.theta_deg"):
        read_sonar_ring(_sim_file(tmp_path, "sonar:\n  mounts: [{x_m: 0.1, y_m: 0}]\n"))


def test_lem_build_draws_the_templates_with_the_given_ring(tmp_path: Path) -> None:
    from smartloc.cli import main
    from smartloc_lem.lemset import load_lemset

    ring = _sim_file(tmp_path, _pioneer_yaml())
    out = tmp_path / "p.npz"
    args = ["lem", "build", "corridor", "--out", str(out), "--spacing", "2", "--size", "64",
            "--cell", "0.2", "--no-cache", "--format", "json"]  # fmt: skip
    res = CliRunner().invoke(main, [*args, "--sonar-mounts", str(ring), "--view-headings", "6"])
    assert res.exit_code == 0, res.output
    info = json.loads(res.stdout)
    assert info["sonar_ring"].startswith("16 sonars at") and info["view_headings"] == 6
    built = load_lemset(out)
    assert built.options.view_mounts == PIONEER and built.options.view_headings == 6
    res = CliRunner().invoke(main, [*args, "--overwrite", "--view-headings", "6"])
    assert res.exit_code == 2 and "--sonar-mounts" in res.output
    assert "Traceback" not in res.output
    res = CliRunner().invoke(
        main, [*args, "--overwrite", "--sonar-mounts", str(ring), "--source", "walls"]
    )
    assert res.exit_code == 2 and "--source walls does not use it" in res.output
    bad = _sim_file(tmp_path, "sonar: {mounts: []}\n")
    res = CliRunner().invoke(main, [*args, "--overwrite", "--sonar-mounts", str(bad)])
    assert res.exit_code == 2 and "Traceback" not in res.output
    assert json.loads(res.stdout)["error"].endswith("sim.yaml: 1 problem found")
    assert "mounts lists no sonars" in res.stdout


def test_bench_lem_takes_the_ring_for_trials_and_templates(tmp_path: Path) -> None:
    from smartloc.cli import main

    ring = _sim_file(tmp_path, _pioneer_yaml())
    args = ["bench", "lem", "--world", "corridor", "--trials", "2", "--bar-trials", "2",
            "--readings", "1,3", "--filter-trials", "1", "--filter-updates", "1",
            "--spacing", "3", "--view-headings", "4", "--no-icp", "--sonar-mounts", str(ring),
            "--format", "json"]  # fmt: skip
    res = CliRunner().invoke(main, args)
    assert res.exit_code in (0, 1), res.output
    data = json.loads(res.stdout)
    params = data["params"]
    assert params["trial_ring"] == params["template_ring"] and params["view_headings"] == 4
    assert params["ring_mismatch"] is None and params["icp"] is False
    (sweep,) = data["results"]["sweeps"]
    assert [row["measurements"] for row in sweep["sweep"]] == [16, 48]
    assert all(row["icp_success"] is None for row in sweep["sweep"])
    assert len(data["results"]["filter"]["top1_by_update"]) == 1
    # the templates of the even centre ring against the Pioneer trials: a stated mismatch
    res = CliRunner().invoke(main, [*args[:-2], "--view-ring", "even", "--format", "json"])
    assert res.exit_code in (0, 1), res.output
    data = json.loads(res.stdout)
    assert data["params"]["template_ring"].startswith("an even ring at the robot's centre")
    assert "from the centre" in data["params"]["ring_mismatch"]


def test_the_warning_shown_in_the_docs_is_the_real_one(
    even_set: LemSet, caplog: pytest.LogCaptureFixture
) -> None:
    import dataclasses
    import re

    doc = (Path(__file__).resolve().parents[3] / "docs" / "lem.md").read_text(encoding="utf-8")
    (shown,) = re.findall(r"```\n(lem: the sonar readings' ring .*?)\n```", doc, re.S)
    office = dataclasses.replace(even_set, name="office_floor")
    log = logging.getLogger("test.lem.ring.docs")
    loc = LemLocalizer(LemLocalizerOptions(lemset="office.npz"), office, log)
    with caplog.at_level(logging.WARNING, logger="test.lem.ring.docs"):
        loc.predict(Pose2D(0.0, 0.0, 0.0), _frame(pioneer_mounts()))
    (record,) = [r for r in caplog.records if r.name == "test.lem.ring.docs"]
    assert record.getMessage() == shown
