"""An example monitor plugin: ``update_timeout`` raises ``UpdateTimeout`` for a stuck update.

It goes with ``docs/examples/update_timeout_net.yaml`` (docs/verification.md, "Example: a
timeout out of a skipped update"). The monitor counts how long the sensor update has been
skipped in a row: cycles that have a laser scan but were not updated (the marking said
``update: skip``). Once that lasts ``after_s`` seconds of frame time it raises
``UpdateTimeout`` and starts counting again. Frame time, not the wall clock, so a replay
raises it at the same cycle. Cycles without a scan neither count nor reset the count.

It is not installed with smartloc. Register it from Python with
``build_registry(extra=[("update_timeout", update_timeout_monitor)])``, or copy it into your
own plugin package and list it under the ``smartloc`` entry points (docs/plugins.md).
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from smartloc import hookimpl
from smartloc.hookspecs import CycleView, MonitorOutput, MonitorSpec, SetupContext

__all__ = ["UpdateTimeoutMonitor", "UpdateTimeoutOptions", "smartloc_monitors"]

#: The event this monitor raises; t14 of docs/examples/update_timeout_net.yaml takes it.
EVENT = "UpdateTimeout"


class UpdateTimeoutOptions(BaseModel):
    """Options of the ``update_timeout`` monitor."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    after_s: float = Field(
        10.0,
        gt=0,
        allow_inf_nan=False,
        description="Raise UpdateTimeout once the update has been skipped this long in a row,"
        " seconds of frame time [G].",
    )


class UpdateTimeoutMonitor:
    """Raises ``UpdateTimeout`` when the update has been skipped for ``after_s`` seconds."""

    def __init__(self, options: UpdateTimeoutOptions) -> None:
        self.options = options
        self._since: float | None = None

    def evaluate(self, view: CycleView) -> MonitorOutput:
        """Count the skipped updates; the figure ``update_skipped_s`` says for how long."""
        if view.frame.scan is None:  # no scan, nothing to update with: not a skipped update
            return MonitorOutput()
        if view.updated:
            self._since = None
            return MonitorOutput(figures={"update_skipped_s": 0.0})
        now = float(view.frame.time)
        if self._since is None:
            self._since = now
        skipped = now - self._since
        if skipped < self.options.after_s:
            return MonitorOutput(figures={"update_skipped_s": skipped})
        self._since = now  # raised: count the next period from here
        return MonitorOutput(events=(EVENT,), figures={"update_skipped_s": skipped})


def _create(options: UpdateTimeoutOptions, context: SetupContext) -> UpdateTimeoutMonitor:
    return UpdateTimeoutMonitor(options)


@hookimpl
def smartloc_monitors() -> list[MonitorSpec[Any]]:
    """The ``update_timeout`` monitor."""
    return [
        MonitorSpec(
            name="update_timeout",
            options_model=UpdateTimeoutOptions,
            create=_create,
            events=(EVENT,),
            description="UpdateTimeout when the sensor update has been skipped too long",
        )
    ]
