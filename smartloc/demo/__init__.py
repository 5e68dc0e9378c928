"""``smartloc demo``: closed-loop smart localization in a simulated world.

The demo is a robot config and a scenario, both bundled here as package data per world
(:data:`DEMO_WORLDS`: the exhibition hall by default, the office floor with LEM seeding MCL),
run through the ordinary runtime with the simulator as the closed-loop source::

    from smartloc.demo import prepare_demo, run_demo

    demo = prepare_demo(seed=1)              # bundled config and scenario of the hall
    result = run_demo(demo, out_dir="runs/demo")
    print(result.story.start.first_right_absolute, result.story.ok)

    office = run_demo(prepare_demo(world="office_floor", seed=1))
    print(office.story.lem)                  # SubdivisionLocated, seeding, LocSucc

See ``docs/demo.md``.
"""

from __future__ import annotations

from smartloc.demo.run import (
    DEFAULT_WORLD,
    DEMO_WORLDS,
    DemoResult,
    DemoRun,
    bundled_config_path,
    bundled_scenario_path,
    lem_context,
    prepare_demo,
    run_demo,
    start_pose,
)
from smartloc.demo.scenario import (
    CrowdSpec,
    DemoScenario,
    JudgeOptions,
    KidnapSpec,
    apply_scenario,
    draw_start,
    load_scenario,
)
from smartloc.demo.story import (
    Check,
    CrowdChapter,
    KidnapChapter,
    LemChapter,
    LemContext,
    StartChapter,
    Story,
    pose_error,
    tell_story,
)

__all__ = [
    "DEFAULT_WORLD",
    "DEMO_WORLDS",
    "Check",
    "CrowdChapter",
    "CrowdSpec",
    "DemoResult",
    "DemoRun",
    "DemoScenario",
    "JudgeOptions",
    "KidnapChapter",
    "KidnapSpec",
    "LemChapter",
    "LemContext",
    "StartChapter",
    "Story",
    "apply_scenario",
    "bundled_config_path",
    "bundled_scenario_path",
    "draw_start",
    "lem_context",
    "load_scenario",
    "pose_error",
    "prepare_demo",
    "run_demo",
    "start_pose",
    "tell_story",
]
