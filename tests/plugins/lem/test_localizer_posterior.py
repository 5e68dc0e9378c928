"""``lem`` with ``region: posterior`` and ``first_step_s``: what a located estimate publishes."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from smartloc.io.records import LaserScan, SonarReading
from smartloc.se2 import Pose2D, between
from smartloc.sources import Frame
from smartloc_lem.localizer import (
    LemLocalizer,
    LemLocalizerOptions,
    SubdivisionPosterior,
    posterior_parts,
)
from smartloc_mcl import MclOptions
from smartloc_mcl.region import WeightedRegions, region_parts

_SCAN = LaserScan(0.0, np.full(5, 10.0), -1.0, 0.5, 10.0)


def _run(lemset: Any, world: Any, rate_hz: float = 24.0, **options: Any) -> tuple[Any, list[int]]:
    """Feed one bench trial's sonar rings at ``rate_hz``, an update per ring; step cycles."""
    from smartloc.bench.lem import TrialOptions, make_trials

    loc = LemLocalizer(LemLocalizerOptions(lemset="unused.npz", **options), lemset)
    trial = make_trials(world, 1, np.random.default_rng(4), TrialOptions())[0]
    prev = trial.readings[0][1]
    steps: list[int] = []
    for k, (ranges, odom) in enumerate(trial.readings):
        motion = Pose2D.from_array(between(prev, odom))
        prev = odom
        reading = SonarReading.even_ring(k / rate_hz, ranges, 5.0)
        frame = Frame(time=k / rate_hz, odometry=Pose2D.from_array(odom), sonar=(reading,))
        loc.predict(motion, frame)
        before = loc.final.copy()
        loc.update(_SCAN, None)
        if not np.array_equal(before, loc.final):
            steps.append(k)
    return loc, steps


def _located_posterior(lemset: Any, world: Any, **options: Any) -> Any:
    """A localizer run over a trial that locates at its first step with the posterior region."""
    loc, _ = _run(
        lemset,
        world,
        locate_threshold=1e-6,
        stable_cycles=1,
        update_every_s=0.5,
        region="posterior",
        **options,
    )
    return loc


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.floats(0.0, 1.0), min_size=1, max_size=30).filter(lambda p: sum(p) > 1e-6),
    st.floats(0.01, 1.0),
)
def test_property_posterior_parts_are_the_fewest_most_probable_holding_the_mass(
    p: list[float], mass: float
) -> None:
    final = np.asarray(p)
    picked = posterior_parts(final, mass)
    share = final[picked].sum() / final.sum()
    assert len(set(picked.tolist())) == len(picked) >= 1
    assert share >= mass - 1e-9 or len(picked) == len(final)
    # the fewest: without the last one the mass is not held
    assert final[picked[:-1]].sum() / final.sum() < mass + 1e-9
    # the most probable: nothing left out beats anything picked
    rest = np.setdiff1d(np.arange(len(final)), picked)
    assert not len(rest) or final[rest].max() <= final[picked].min()


def test_posterior_parts_of_one_sure_subdivision_is_that_one() -> None:
    assert posterior_parts(np.array([0.01, 0.97, 0.02]), 0.95).tolist() == [1]
    assert posterior_parts(np.array([0.5, 0.3, 0.2]), 0.95).tolist() == [0, 1, 2]
    assert posterior_parts(np.array([0.5, 0.3, 0.2]), 0.8).tolist() == [0, 1]


def test_posterior_region_is_the_best_subdivision_with_the_weighted_parts(
    office_world: Any, office_lemset: Any
) -> None:
    loc = _located_posterior(office_lemset, office_world, posterior_mass=0.999)
    est = loc.estimate()
    region = est.region
    assert isinstance(region, SubdivisionPosterior) and isinstance(region, WeightedRegions)
    j = int(est.figures["lem_best"])
    assert region.id == office_lemset.ids[j] and region.parts[0].id == region.id
    assert np.array_equal(region.polygon, office_lemset.polygons[j])
    ids = [part.id for part in region.parts]
    assert len(set(ids)) == len(ids)
    for part in region.parts:
        assert np.array_equal(
            part.polygon, office_lemset.polygons[office_lemset.ids.index(part.id)]
        )
    expected = loc.final[[office_lemset.ids.index(i) for i in ids]]
    assert np.array_equal(region.part_weights, expected)
    assert expected.sum() / loc.final.sum() >= 0.999 - 1e-9
    # MCL reads the same parts, weights normalised
    polygons, weights = region_parts(region)
    assert len(polygons) == len(ids) and weights.sum() == pytest.approx(1.0)


def test_best_region_stays_a_plain_region(office_world: Any, office_lemset: Any) -> None:
    loc, _ = _run(office_lemset, office_world, locate_threshold=1e-6, stable_cycles=1)
    region = loc.estimate().region
    assert region is not None and not isinstance(region, WeightedRegions)


def test_first_step_s_brings_only_the_first_step_forward(
    office_world: Any, office_lemset: Any
) -> None:
    _, plain = _run(office_lemset, office_world, update_every_s=0.5)
    _, early = _run(office_lemset, office_world, update_every_s=0.5, first_step_s=0.25)
    assert plain[0] == 12  # 0.5 s at 24 rings a second after the first ring
    assert early[0] == 6  # 0.25 s
    assert early[1] - early[0] == 12  # then every 0.5 s again
    assert np.all(np.diff(early[1:]) == 12)


def test_first_step_s_must_be_positive() -> None:
    with pytest.raises(ValidationError, match="first_step_s"):
        LemLocalizerOptions(lemset="x.npz", update_every_s=0.5, first_step_s=0.0)


def test_the_runtime_check_keeps_the_posterior_parts(office_world: Any, office_lemset: Any) -> None:
    from smartloc.runtime.faults import check_estimate

    loc = _located_posterior(office_lemset, office_world, posterior_max_parts=3)
    est = loc.estimate()
    checked = check_estimate(est, "localizer 'lem'").region
    assert isinstance(checked, SubdivisionPosterior) and est.region is not None
    assert [p.id for p in checked.parts] == [p.id for p in est.region.parts]
    assert len(checked.parts) == 3
    assert np.array_equal(
        checked.part_weights, loc.final[[office_lemset.ids.index(p.id) for p in checked.parts]]
    )


def test_the_documented_posterior_variant_is_a_valid_office_config(tmp_path: Path) -> None:
    """docs/lem.md's YAML of the posterior variant, merged into the office config, loads."""
    import re

    import yaml

    from smartloc.demo import bundled_config_path
    from smartloc.registry import build_registry
    from smartloc.runtime import load_config

    doc = (Path(__file__).resolve().parents[3] / "docs" / "lem.md").read_text(encoding="utf-8")
    section = doc[doc.index("The variant measured best") :]
    block = re.search(r"```yaml\n(.*?)```", section, re.S)
    assert block is not None
    variant = yaml.safe_load(block.group(1))
    office = bundled_config_path("office_floor")
    data = yaml.safe_load(office.read_text(encoding="utf-8"))
    for key in ("localizers", "behaviours"):
        for part in variant[key]:
            target = next(p for p in data[key] if p["plugin"] == part["plugin"])
            target.setdefault("options", {}).update(part["options"])
    path = tmp_path / "office_posterior.robot.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    loaded = load_config(path, build_registry())
    lem = next(p for p in loaded.localizers if p.name == "lem").options
    assert isinstance(lem, LemLocalizerOptions)
    assert (lem.region, lem.posterior_max_parts, lem.first_step_s) == ("posterior", 3, 0.3)
    mcl = next(p for p in loaded.localizers if p.name == "mcl").options
    assert isinstance(mcl, MclOptions) and mcl.seed_candidates == 5


def test_a_located_subdivision_not_the_latest_best_comes_first_within_the_cap(
    office_world: Any, office_lemset: Any
) -> None:
    loc = _located_posterior(office_lemset, office_world, posterior_max_parts=3)
    n = len(office_lemset.ids)
    final = np.full(n, 0.01)
    final[[4, 5, 6]] = [0.5, 0.3, 0.1]  # the latest posterior ranks 4, 5, 6 first
    loc.final = final / final.sum()
    region = loc._region(9)  # the located one (9) is none of them
    assert [p.id for p in region.parts] == [office_lemset.ids[i] for i in (9, 4, 5)]
    assert region.id == office_lemset.ids[9]
