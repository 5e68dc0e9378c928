"""The office-floor demo in closed loop (bundled config and scenario, the config's seed).

The real run: simulator with the sonar ring, MCL, the ``lem`` localizer on the office floor's
26 subdivisions, both monitors, ``nets/lem_then_mcl.yaml`` and the behaviours. It is cut
after :data:`CYCLES` cycles, enough for the bundled seed's LEM story (the full scenario is
400 cycles); one module-scoped run serves every test here.
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
import pytest
from rich.console import Console

from smartloc.cli.demo_cmd import _story_table
from smartloc.demo import DemoResult, DemoRun, prepare_demo, run_demo
from smartloc.sim.geometry import point_in_polygon
from smartloc_mcl import MonteCarloLocalizer

#: Cycles run (the bundled seed localizes well before).
CYCLES = 60


@pytest.fixture(scope="module")
def office() -> tuple[DemoRun, DemoResult, dict[int, Any]]:
    demo = prepare_demo(world="office_floor")
    demo.cycles = CYCLES
    mcl = next(p.obj for p in demo.runtime.localizers if p.name == "mcl")
    assert isinstance(mcl, MonteCarloLocalizer)
    samples: dict[int, Any] = {}

    def keep_samples(record: Any) -> None:
        samples[record.cycle] = np.array(mcl.particles[:, :2])

    result = run_demo(demo, on_cycle=keep_samples)
    return demo, result, samples


def _stage(record: dict[str, Any]) -> str:
    return next(p for p in ("P13", "P14", "P15") if p in record["marking"])


def test_located_then_seeded_then_locsucc_in_order(
    office: tuple[DemoRun, DemoResult, dict[int, Any]],
) -> None:
    demo, result, _ = office
    lem = result.story.lem
    assert lem is not None
    assert result.story.ok, [c for c in result.story.checks if not c.ok]
    assert lem.located is not None and lem.seeded is not None
    assert lem.locsucc_after_seeding is not None
    assert lem.located <= lem.seeded < lem.locsucc_after_seeding
    assert lem.first_locsucc == lem.locsucc_after_seeding  # MCL did not converge before
    assert lem.seedings == 1
    stages = [_stage(r) for r in result.records]
    seeded, handed = lem.seeded, lem.locsucc_after_seeding
    assert set(stages[:seeded]) == {"P13"}
    assert set(stages[seeded:handed]) == {"P14"}
    assert set(stages[handed:]) == {"P15"}
    assert demo.world.name == "office_floor"


def test_no_absolute_pose_before_the_first_locsucc(
    office: tuple[DemoRun, DemoResult, dict[int, Any]],
) -> None:
    _, result, _ = office
    lem = result.story.lem
    assert lem is not None and lem.first_locsucc is not None
    before = result.records[: lem.first_locsucc]
    assert all(r["pose_source"] != "localizer" for r in before)
    assert lem.wrong_absolute_before_locsucc == 0
    for prev, r in itertools.pairwise(result.records):
        if "P7" in r["marking"]:
            assert r["pose_source"] == "localizer" and r["motion"]["mode"] == "planned"
        del prev


def test_mcl_is_seeded_inside_the_subdivision_lem_located(
    office: tuple[DemoRun, DemoResult, dict[int, Any]],
) -> None:
    demo, result, samples = office
    lem = result.story.lem
    assert lem is not None and lem.seeded is not None
    polygons = {c.id: c.polygon for c in demo.world.cells}
    seeded = samples[lem.seeded]
    assert len(seeded) == 8000  # the global regime's count, all inside the subdivision
    assert bool(point_in_polygon(seeded, polygons[str(lem.seeded_region)]).all())
    before = samples[lem.seeded - 1]
    assert not bool(point_in_polygon(before, polygons[str(lem.seeded_region)]).all())
    at = result.records[lem.seeded]
    assert "SubdivisionLocated" in at["events"]
    assert demo.world.cells[int(at["figures"]["lem_best"])].id == lem.seeded_region


def test_the_story_says_whether_lem_was_right(
    office: tuple[DemoRun, DemoResult, dict[int, Any]],
) -> None:
    demo, result, _ = office
    lem = result.story.lem
    assert lem is not None
    truth = result.records[lem.seeded or 0]["inputs"]["truth"]
    cell = next(c.id for c in demo.world.cells if point_in_polygon([truth[:2]], c.polygon)[0])
    assert lem.seeded_truth == cell
    assert lem.seeded_right == (lem.seeded_region == cell)
    summary = result.summary
    assert summary["story"]["lem"]["seeded_right"] == lem.seeded_right
    assert summary["lem_context"]["seedings"] == [[lem.seeded, lem.seeded_region]]
    assert summary["start"] == list(demo.start)
    console = Console(width=120, record=True)
    console.print(_story_table(result.story, result.records))
    text = console.export_text()
    assert "SubdivisionLocated (LEM)" in text and "MCL seeded in the subdivision" in text
    assert text.index("SubdivisionLocated") < text.index("first LocSucc")
    assert f"cycle {lem.seeded} " in text
