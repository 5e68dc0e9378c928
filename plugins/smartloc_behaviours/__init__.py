"""Behaviours that carry out the place actions of the behaviour net.

Five behaviours, one per action name of ``nets/smart_localization.yaml``:

- ``motion`` (action ``motion: random | planned | stop``): asks the robot for random
  exploration or the planned path through ``goals``; a closed-loop source (the simulator, a
  robot) moves accordingly, a recorded log just records the request;
- ``pose_source`` (``pose_source: localizer | odometry | none``): where the published pose
  comes from;
- ``update_gate`` (``update: normal | skip``): whether the localizers' sensor update runs from
  the next cycle;
- ``speech`` (``say: "text"``): says the text once each time it appears in the marking; always
  logged and recorded, spoken through ``espeak-ng`` when ``speak: true`` and the program is
  installed;
- ``samples`` (``samples: global | tracking``): switches the localizers' sample count;
- ``seed`` (``seed: located_subdivision``): once each time the action appears in the marking,
  seeds the sample-based localizers (MCL) uniformly inside the region a region localizer
  (``lem``) has located, through the runtime's optional ``RegionControl``.
"""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Mapping
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from smartloc.errors import PluginError
from smartloc.hookspecs import (
    BehaviourSpec,
    Control,
    NoOptions,
    Region,
    RegionControl,
    SetupContext,
    WeightedRegions,
    hookimpl,
)
from smartloc.net.model import ActionValue
from smartloc.se2 import Pose2D
from smartloc.sources import MotionCommand

__all__ = [
    "MOTION_MODES",
    "POSE_SOURCES",
    "SAMPLE_MODES",
    "SEED_MODES",
    "UPDATE_MODES",
    "MotionBehaviour",
    "MotionOptions",
    "PoseSourceBehaviour",
    "SampleBehaviour",
    "SeedBehaviour",
    "SeedOptions",
    "SpeechBehaviour",
    "SpeechOptions",
    "UpdateGateBehaviour",
    "smartloc_behaviours",
]


MOTION_MODES = ("random", "planned", "stop")
POSE_SOURCES = ("localizer", "odometry", "none")
UPDATE_MODES = ("normal", "skip")
SAMPLE_MODES = ("global", "tracking")
SEED_MODES = ("located_subdivision",)


def _choice(action: str, value: ActionValue, allowed: tuple[str, ...]) -> str:
    if not isinstance(value, str) or value not in allowed:
        raise PluginError(
            f"action {action}: {value!r} is not one of {', '.join(allowed)}; fix the net's actions"
        )
    return value


class MotionOptions(BaseModel):
    """Options of the ``motion`` behaviour."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    goals: tuple[tuple[float, float, float], ...] = Field(
        (), description="Goal poses [x m, y m, theta rad] of the planned path (map frame)."
    )
    speed: float | None = Field(None, gt=0, description="Requested speed, m/s (None: default).")


class MotionBehaviour:
    """``motion: random | planned | stop`` -> a motion request to the robot."""

    def __init__(self, options: MotionOptions) -> None:
        self._goals = tuple(Pose2D(*g) for g in options.goals)
        self._speed = options.speed

    def apply(self, actions: Mapping[str, ActionValue], control: Control) -> None:
        """Request the marked motion mode (every cycle, so a restarted robot catches up)."""
        if "motion" not in actions:
            return
        mode = _choice("motion", actions["motion"], MOTION_MODES)
        goals = self._goals if mode == "planned" else ()
        if mode == "random":
            control.request_motion(MotionCommand("random", goals, self._speed))
        elif mode == "planned":
            control.request_motion(MotionCommand("planned", goals, self._speed))
        else:
            control.request_motion(MotionCommand("stop"))


class PoseSourceBehaviour:
    """``pose_source: localizer | odometry | none`` -> the published pose's source."""

    def apply(self, actions: Mapping[str, ActionValue], control: Control) -> None:
        """Set the pose source of this cycle."""
        if "pose_source" not in actions:
            return
        source = _choice("pose_source", actions["pose_source"], POSE_SOURCES)
        if source == "localizer":
            control.set_pose_source("localizer")
        elif source == "odometry":
            control.set_pose_source("odometry")
        else:
            control.set_pose_source("none")


class UpdateGateBehaviour:
    """``update: normal | skip`` -> whether the sensor update runs."""

    def apply(self, actions: Mapping[str, ActionValue], control: Control) -> None:
        """Enable or skip the next cycle's sensor update."""
        if "update" not in actions:
            return
        value = _choice("update", actions["update"], UPDATE_MODES)
        control.set_update(value == "normal")


class SampleBehaviour:
    """``samples: global | tracking`` -> the localizers' sample regime."""

    def __init__(self) -> None:
        self._mode: str | None = None

    def apply(self, actions: Mapping[str, ActionValue], control: Control) -> None:
        """Switch the sample regime when the marked one changes."""
        if "samples" not in actions:
            return
        mode = _choice("samples", actions["samples"], SAMPLE_MODES)
        if mode == self._mode:
            return
        self._mode = mode
        control.set_sample_mode("global" if mode == "global" else "tracking")


class SeedOptions(BaseModel):
    """Options of the ``seed`` behaviour."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    localizer: str | None = Field(
        None,
        description="Config name of the region localizer to take the region from (None: the"
        " first localizer, in config order, that located one this cycle).",
    )
    reseed_on_change: bool = Field(
        False,
        description="While the seed place stays marked, seed again whenever the located"
        " region changes (the region localizer now locates another subdivision), so an early"
        " wrong location is corrected; False: seed once per marking [G].",
    )
    reseed_when: Literal["best_changes", "best_leaves_parts"] = Field(
        "best_changes",
        description="With reseed_on_change, what counts as another located region:"
        " 'best_changes', another best subdivision; 'best_leaves_parts', a best subdivision"
        " that is none of the parts seeded last (a region with weighted parts, the lem"
        " localizer's region: posterior; a plain region is its own one part) [G].",
    )


class SeedBehaviour:
    """``seed: located_subdivision`` -> MCL's samples uniform inside the located region.

    Seeds once when the action appears in the marking; while the place stays marked it does
    nothing more (with ``reseed_on_change``: until another region is located); when no
    localizer has located a region on that cycle it retries on the next cycles (logging a
    warning once) until one is.
    """

    def __init__(self, options: SeedOptions, context: SetupContext) -> None:
        self.options = options
        self._log = context.log
        self._warned = False
        #: The region seeded while the action holds (``None``: not seeded yet).
        self._region_id: str | None = None
        #: The ids of that region's parts (itself for a plain region).
        self._part_ids: frozenset[str] = frozenset()
        #: ``(cycle, region id, seeded localizer names)`` of every seeding, in order.
        self.seedings: list[tuple[int, str, tuple[str, ...]]] = []
        #: The ids of each seeding's region parts, in the order of ``seedings`` (a plain
        #: region: its own id).
        self.seeded_parts: list[tuple[str, ...]] = []

    def apply(self, actions: Mapping[str, ActionValue], control: Control) -> None:
        """Seed on the cycle the action appears (or the first later one with a region)."""
        if "seed" not in actions:
            self._warned = False
            self._region_id = None
            return
        _choice("seed", actions["seed"], SEED_MODES)
        seeded = self._region_id is not None
        if seeded and not self.options.reseed_on_change:
            return
        if not isinstance(control, RegionControl):
            raise PluginError(
                "behaviour seed: the runtime's control does not support region seeding"
                " (RegionControl); run it with the smartloc runtime"
            )
        regions = control.located_regions()
        name = self.options.localizer
        region = regions.get(name) if name is not None else next(iter(regions.values()), None)
        if seeded and (region is None or not self._another(region)):
            return  # reseed_on_change: still the seeded region, or none located this cycle
        if region is None:
            if not self._warned:
                self._log.warning(
                    "seed: no localizer%s located a region this cycle; retrying",
                    "" if name is None else f" named {name!r}",
                )
                self._warned = True
            return
        names = control.seed_in_region(region)
        self._region_id = region.id
        self._part_ids = _part_ids(region)
        self.seeded_parts.append(_part_order(region))
        self.seedings.append((control.cycle, region.id, names))
        self._log.info("seed: %s seeded inside %s", ", ".join(names) or "nothing", region.id)

    def _another(self, region: Region) -> bool:
        """Whether ``region`` counts as another located region than the one seeded."""
        if self.options.reseed_when == "best_leaves_parts":
            return region.id not in self._part_ids
        return region.id != self._region_id


def _part_order(region: Region) -> tuple[str, ...]:
    """The ids of a ``WeightedRegions``'s parts, most probable first; else the region's own."""
    if not isinstance(region, WeightedRegions) or not region.parts:
        return (region.id,)
    return tuple(str(p.id) for p in region.parts)


def _part_ids(region: Region) -> frozenset[str]:
    return frozenset(_part_order(region))


class SpeechOptions(BaseModel):
    """Options of the ``speech`` behaviour."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    speak: bool = Field(False, description="Speak through espeak-ng when it is installed.")
    program: str = Field("espeak-ng", min_length=1, description="Speech program to run.")
    voice: str | None = Field(None, description="espeak-ng voice (-v), e.g. `en-us`.")
    words_per_minute: int = Field(160, ge=80, le=450, description="Speech rate (-s), wpm.")


class SpeechBehaviour:
    """``say: "text"`` -> said once when it appears (logged; spoken when enabled)."""

    def __init__(self, options: SpeechOptions, context: SetupContext) -> None:
        self.options = options
        self._log = context.log
        self._last: str | None = None
        self._program = shutil.which(options.program) if options.speak else None
        if options.speak and self._program is None:
            self._log.warning("speech: %s not found; messages are only logged", options.program)

    def command_line(self, text: str) -> list[str]:
        """The speech program's command line for ``text``."""
        cmd = [self._program or self.options.program, "-s", str(self.options.words_per_minute)]
        if self.options.voice:
            cmd += ["-v", self.options.voice]
        return [*cmd, "--", text]

    def apply(self, actions: Mapping[str, ActionValue], control: Control) -> None:
        """Say the text on the cycle it appears; forget it when its place is unmarked."""
        text = actions.get("say")
        if text is None:
            self._last = None
            return
        if not isinstance(text, str):
            raise PluginError(f"action say: expected a text, got {text!r}; fix the net's actions")
        if text == self._last:
            return
        self._last = text
        control.say(text)
        self._log.info("say: %s", text)
        if self._program is not None:
            subprocess.Popen(
                self.command_line(text),
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )


def _motion(options: MotionOptions, context: SetupContext) -> MotionBehaviour:
    return MotionBehaviour(options)


def _pose_source(options: NoOptions, context: SetupContext) -> PoseSourceBehaviour:
    return PoseSourceBehaviour()


def _update(options: NoOptions, context: SetupContext) -> UpdateGateBehaviour:
    return UpdateGateBehaviour()


def _samples(options: NoOptions, context: SetupContext) -> SampleBehaviour:
    return SampleBehaviour()


def _seed(options: SeedOptions, context: SetupContext) -> SeedBehaviour:
    return SeedBehaviour(options, context)


def _speech(options: SpeechOptions, context: SetupContext) -> SpeechBehaviour:
    return SpeechBehaviour(options, context)


@hookimpl
def smartloc_behaviours() -> list[BehaviourSpec[Any]]:
    """The six built-in behaviours."""
    return [
        BehaviourSpec(
            "motion",
            MotionOptions,
            _motion,
            ("motion",),
            "random / planned / stop",
            values={"motion": MOTION_MODES},
        ),
        BehaviourSpec(
            "pose_source",
            NoOptions,
            _pose_source,
            ("pose_source",),
            "published pose source",
            values={"pose_source": POSE_SOURCES},
        ),
        BehaviourSpec(
            "update_gate",
            NoOptions,
            _update,
            ("update",),
            "skip the sensor update",
            values={"update": UPDATE_MODES},
        ),
        BehaviourSpec("speech", SpeechOptions, _speech, ("say",), "log / espeak-ng speech"),
        BehaviourSpec(
            "samples",
            NoOptions,
            _samples,
            ("samples",),
            "global / tracking samples",
            values={"samples": SAMPLE_MODES},
        ),
        BehaviourSpec(
            "seed",
            SeedOptions,
            _seed,
            ("seed",),
            "seed MCL inside the located subdivision",
            values={"seed": SEED_MODES},
        ),
    ]
