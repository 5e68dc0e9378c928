"""The built-in behaviours carry out the net's actions through the control interface."""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pytest

from smartloc.errors import PluginError
from smartloc.hookspecs import Control, SetupContext
from smartloc.sources import MotionCommand
from smartloc_behaviours import (
    MotionBehaviour,
    MotionOptions,
    PoseSourceBehaviour,
    SampleBehaviour,
    SpeechBehaviour,
    SpeechOptions,
    UpdateGateBehaviour,
)


@dataclass
class RecordingControl:
    """A Control that records what behaviours ask for."""

    calls: list[tuple[str, Any]] = field(default_factory=list)

    @property
    def cycle(self) -> int:
        return 0

    def request_motion(self, command: MotionCommand) -> None:
        self.calls.append(("motion", command))

    def set_update(self, enabled: bool) -> None:
        self.calls.append(("update", enabled))

    def set_pose_source(self, source: str) -> None:
        self.calls.append(("pose_source", source))

    def set_sample_mode(self, mode: str) -> None:
        self.calls.append(("samples", mode))

    def say(self, text: str) -> None:
        self.calls.append(("say", text))


def test_recording_control_satisfies_the_protocol() -> None:
    assert isinstance(RecordingControl(), Control)


def test_motion_modes_and_goals() -> None:
    ctl = RecordingControl()
    b = MotionBehaviour(MotionOptions(goals=((1.0, 2.0, 0.0),), speed=0.5))
    b.apply({"motion": "random"}, ctl)
    b.apply({"motion": "planned"}, ctl)
    b.apply({"motion": "stop"}, ctl)
    b.apply({}, ctl)
    modes = [(c.mode, c.goals, c.speed) for _, c in ctl.calls]
    assert modes == [
        ("random", (), 0.5),
        ("planned", ((1.0, 2.0, 0.0),), 0.5),
        ("stop", (), None),
    ]
    with pytest.raises(PluginError, match="not one of random, planned, stop"):
        b.apply({"motion": "fly"}, ctl)


def test_pose_source_update_gate_and_samples() -> None:
    ctl = RecordingControl()
    PoseSourceBehaviour().apply({"pose_source": "odometry"}, ctl)
    UpdateGateBehaviour().apply({"update": "skip"}, ctl)
    UpdateGateBehaviour().apply({"update": "normal"}, ctl)
    samples = SampleBehaviour()
    samples.apply({"samples": "global"}, ctl)
    samples.apply({"samples": "global"}, ctl)  # no change, no call
    samples.apply({"samples": "tracking"}, ctl)
    assert ctl.calls == [
        ("pose_source", "odometry"),
        ("update", False),
        ("update", True),
        ("samples", "global"),
        ("samples", "tracking"),
    ]


def test_speech_says_once_per_appearance_and_logs(caplog: Any) -> None:
    ctx = SetupContext(rng=np.random.default_rng(0), log=logging.getLogger("t.speech"))
    b = SpeechBehaviour(SpeechOptions(), ctx)
    ctl = RecordingControl()
    with caplog.at_level("INFO", logger="t.speech"):
        for actions in (
            {"say": "Please move back."},
            {"say": "Please move back."},
            {},
            {"say": "Please move back."},
        ):
            b.apply(actions, ctl)
    assert ctl.calls == [("say", "Please move back."), ("say", "Please move back.")]
    assert caplog.messages.count("say: Please move back.") == 2


def test_speech_command_line_for_espeak() -> None:
    ctx = SetupContext(rng=np.random.default_rng(0))
    b = SpeechBehaviour(SpeechOptions(voice="en-us", words_per_minute=150), ctx)
    assert b.command_line("hi") == ["espeak-ng", "-s", "150", "-v", "en-us", "--", "hi"]


def test_speech_without_the_program_only_logs(caplog: Any) -> None:
    ctx = SetupContext(rng=np.random.default_rng(0), log=logging.getLogger("t.speech2"))
    with caplog.at_level("WARNING", logger="t.speech2"):
        b = SpeechBehaviour(SpeechOptions(speak=True, program="no-such-speech-program"), ctx)
    assert "not found" in caplog.text
    ctl = RecordingControl()
    b.apply({"say": "hello"}, ctl)
    assert ctl.calls == [("say", "hello")]
