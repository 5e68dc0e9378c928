"""The ``lem`` localizer's ``world:`` set drawn with the robot's own sonar ring.

``view_mounts`` / ``view_headings`` are passed to the world build, as
``smartloc lem build WORLD --sonar-mounts SIM.yaml --view-headings N`` passes them; the set
then carries that ring, so the ring check accepts the robot's readings and flags the centre
ring's. A 3 m x 2 m room in two subdivisions keeps the build to about a second.
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from smartloc.errors import PluginError
from smartloc.hookspecs import SetupContext
from smartloc.io.records import SonarReading
from smartloc.se2 import Pose2D
from smartloc.sim.sensors import SonarMount
from smartloc.sources import Frame
from smartloc_lem.lemset import LemOptions
from smartloc_lem.localizer import LemLocalizerOptions, create_localizer
from tests.plugins.lem.tiny_world import TWO_CELLS

_ROOM = TWO_CELLS

#: Four sonars 0.2 m ahead of the centre and at the sides: not the even ring at the centre.
_RING = (
    {"x_m": 0.2, "y_m": 0.0, "theta_deg": 0.0},
    {"x_m": 0.0, "y_m": 0.15, "theta_deg": 90.0},
    {"x_m": -0.1, "y_m": 0.0, "theta_deg": 180.0},
    {"x_m": 0.0, "y_m": -0.15, "theta_deg": -90.0},
)


def _world(tmp_path: Path) -> Path:
    (tmp_path / "room.yaml").write_text(_ROOM, encoding="utf-8")
    return tmp_path / "room.yaml"


def _ctx(tmp_path: Path) -> SetupContext:
    return SetupContext(
        rng=np.random.default_rng(0), base_dir=tmp_path, log=logging.getLogger("lem.test")
    )


def _options(**extra: object) -> LemLocalizerOptions:
    return LemLocalizerOptions.model_validate({"world": "room.yaml", "cache": False, **extra})


def test_ring_options_become_the_world_builds_lem_options() -> None:
    options = _options(view_mounts=list(_RING), view_headings=6)
    built = options.world_lem_options()
    assert built == LemOptions(view_mounts=tuple(SonarMount(**m) for m in _RING), view_headings=6)
    assert _options().world_lem_options() == LemOptions()  # the default build, unchanged
    assert _options(view_mounts=list(_RING)).world_lem_options().view_headings == 24


def test_ring_options_are_refused_where_they_cannot_apply() -> None:
    with pytest.raises(ValidationError, match="a 'lemset' file keeps the ring"):
        LemLocalizerOptions(lemset="office.npz", view_mounts=tuple(SonarMount(**m) for m in _RING))
    with pytest.raises(ValidationError, match="view_headings needs view_mounts"):
        _options(view_headings=6)
    with pytest.raises(ValidationError, match="view_mounts"):
        _options(view_mounts=[])


def _reading(t: float, mounts: np.ndarray) -> Frame:
    ranges = np.full(len(mounts), 1.0)
    return Frame(time=t, odometry=Pose2D(0.7, 1.0, 0.0),
                 sonar=(SonarReading(t, ranges, mounts, 5.0),))  # fmt: skip


def test_world_set_is_drawn_with_the_ring_and_cached_under_it(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    world = _world(tmp_path)
    assert world.is_file()
    cache = tmp_path / "cache"
    ring = _options(view_mounts=list(_RING), view_headings=6, cache=True, cache_dir="cache")
    loc = create_localizer(ring, _ctx(tmp_path))
    assert len(loc.lemset) == 2
    opts = loc.lemset.options
    assert opts.view_mounts is not None and len(opts.view_mounts) == 4
    assert opts.view_headings == 6
    expected = np.array([(m["x_m"], m["y_m"], math.radians(m["theta_deg"])) for m in _RING])
    np.testing.assert_allclose(opts.view_mount_poses(), expected)
    cached = sorted(cache.iterdir())
    assert len(cached) == 1

    # the robot's own ring passes the ring check without a warning ...
    with caplog.at_level(logging.WARNING, logger="lem.test"):
        loc.predict(Pose2D(0.0, 0.0, 0.0), _reading(0.0, expected))
    assert not [r for r in caplog.records if "not the ring" in r.getMessage()]
    # ... and the even centre ring is another ring (ring_mismatch: error refuses it)
    strict = create_localizer(ring.model_copy(update={"ring_mismatch": "error"}), _ctx(tmp_path))
    assert sorted(cache.iterdir()) == cached  # the same set, read from the cache
    even = np.array([(0.0, 0.0, k * math.pi / 2) for k in range(4)])
    with pytest.raises(PluginError, match="not the ring the LEM set"):
        strict.predict(Pose2D(0.0, 0.0, 0.0), _reading(0.0, even))

    # the default ring is another set: another cache file
    plain = create_localizer(_options(cache=True, cache_dir="cache"), _ctx(tmp_path))
    assert plain.lemset.options.view_mounts is None
    assert len(list(cache.iterdir())) == 2


def test_both_builds_go_through_the_shared_world_builder_the_default_without_options(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import smartloc_lem.cache as cache_module

    calls: list[tuple[str, object]] = []
    real = cache_module.cached_world_lemset

    def spy(world_name: str, *args: object, **kwargs: object) -> object:
        calls.append((world_name, args[3] if len(args) > 3 else kwargs.get("options")))
        return real(world_name, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(cache_module, "cached_world_lemset", spy)
    _world(tmp_path)
    create_localizer(_options(), _ctx(tmp_path))
    assert calls == [("room.yaml", None)]  # keyed and built exactly as 'lem build' without options
    create_localizer(_options(view_mounts=list(_RING), view_headings=2), _ctx(tmp_path))
    assert len(calls) == 2
    ring = calls[1][1]
    assert isinstance(ring, LemOptions) and ring.view_headings == 2 and ring.view_mounts


def test_the_docs_example_is_valid_localizer_options() -> None:
    import re

    import yaml

    from tests.conftest import REPO

    text = (REPO / "docs" / "lem.md").read_text(encoding="utf-8")
    (block,) = [b for b in re.findall(r"```yaml\n(.*?)```", text, re.S) if "view_mounts" in b]
    (part,) = yaml.safe_load(block)["localizers"]
    assert part["plugin"] == "lem"
    options = LemLocalizerOptions.model_validate(part["options"])
    built = options.world_lem_options()
    assert built.view_mounts is not None and built.view_headings == 24
