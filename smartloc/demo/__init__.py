"""``smartloc demo``: closed-loop smart localization in the simulated exhibition hall.

The demo is a robot config and a scenario, both bundled here as package data, run through the
ordinary runtime with the simulator as the closed-loop source::

    from smartloc.demo import prepare_demo, run_demo

    demo = prepare_demo(seed=1)              # bundled config and scenario
    result = run_demo(demo, out_dir="runs/demo")
    print(result.story.start.first_right_absolute, result.story.ok)

See ``docs/demo.md``.
"""

from __future__ import annotations

from smartloc.demo.run import (
    DemoResult,
    DemoRun,
    bundled_config_path,
    bundled_scenario_path,
    prepare_demo,
    run_demo,
)
from smartloc.demo.scenario import (
    CrowdSpec,
    DemoScenario,
    JudgeOptions,
    KidnapSpec,
    apply_scenario,
    load_scenario,
)
from smartloc.demo.story import (
    Check,
    CrowdChapter,
    KidnapChapter,
    StartChapter,
    Story,
    pose_error,
    tell_story,
)

__all__ = [
    "Check",
    "CrowdChapter",
    "CrowdSpec",
    "DemoResult",
    "DemoRun",
    "DemoScenario",
    "JudgeOptions",
    "KidnapChapter",
    "KidnapSpec",
    "StartChapter",
    "Story",
    "apply_scenario",
    "bundled_config_path",
    "bundled_scenario_path",
    "load_scenario",
    "pose_error",
    "prepare_demo",
    "run_demo",
    "tell_story",
]
