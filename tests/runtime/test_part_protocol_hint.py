"""A plugin part without a protocol method: the hint names the method with its arguments.

Found walking the plugin journey: a localizer class without ``anchor`` said only "is not a
Localizer: missing anchor".
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from pydantic import BaseModel, ConfigDict

from smartloc import hookimpl
from smartloc.errors import PluginError
from smartloc.hookspecs import Estimate, LocalizerSpec
from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config
from smartloc.se2 import Pose2D
from tests.conftest import REPO

FRAMES = REPO / "docs" / "examples" / "smartloc-example-plugin" / "frames.jsonl"


class NoOptions(BaseModel):
    """No options."""

    model_config = ConfigDict(extra="forbid")


class FixedWithoutAnchor:
    """A localizer that forgot ``anchor`` and ``set_sample_mode``."""

    def predict(self, motion: Pose2D, frame: Any) -> None:
        """Nothing to predict."""

    def update(self, scan: Any, world_map: Any) -> None:
        """Nothing to update."""

    def estimate(self) -> Estimate:
        """Always the origin."""
        return Estimate(pose=Pose2D(0.0, 0.0, 0.0), covariance=np.eye(3))


class Provider:
    """A plugin providing that localizer."""

    @hookimpl
    def smartloc_localizers(self) -> list[LocalizerSpec[Any]]:
        """The ``fixed`` localizer."""
        return [LocalizerSpec("fixed", NoOptions, lambda o, c: FixedWithoutAnchor(), "fixed")]


def test_missing_methods_are_named_with_their_arguments(tmp_path: Path) -> None:
    config = tmp_path / "robot.yaml"
    config.write_text(
        "format: 1\nnet: smart_localization\n"
        f"source: {{plugin: recorded, options: {{path: {FRAMES}}}}}\n"
        "localizers: [{plugin: fixed}, {plugin: dead_reckoning}]\n"
        "monitors: [{plugin: smart_monitors}]\n"
        "behaviours: [{plugin: motion}, {plugin: pose_source}, {plugin: update_gate},"
        " {plugin: speech}, {plugin: samples}]\n",
        encoding="utf-8",
    )
    registry = build_registry(extra=[("mine", Provider())])
    loaded = load_config(config, registry)
    with pytest.raises(PluginError) as info:
        Runtime(loaded, registry)
    assert str(info.value) == (
        "localizer 'fixed' (plugin 'mine') is not a Localizer: missing anchor, set_sample_mode"
        " (hint: add anchor(pose, covariance); set_sample_mode(mode) to FixedWithoutAnchor;"
        " the Localizer protocol is in docs/plugins.md, 'The parts plugins build')"
    )
