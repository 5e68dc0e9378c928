"""The ``update_timeout`` monitor: ``UpdateTimeout`` once the sensor update is skipped too long.

It goes with ``nets/smart_localization_timeout.yaml`` (docs/verification.md, "The update
timeout"). In the shipped smart-localization net P12 ("Please move back.", update skipped) is
left only by ``NotObstacles``, which the monitors judge at the odometry-predicted pose; after a
kidnapping or odometry drift in a crowd that pose is wrong, ``Obstacles`` keeps coming and the
filter never sees a scan again. This monitor measures how long the update has been skipped in a
row: cycles that have a laser scan but whose localizers were not updated with it (the marking
said ``update: skip``). Once that lasts ``after_s`` seconds of frame time it raises
``UpdateTimeout`` and starts counting again from that cycle. Frame time, not the wall clock, so
a replay raises it at the same cycle as the run it replays. A cycle without a scan neither
counts nor resets (there was nothing to update with); a cycle whose frame time goes back (a
source that restarted) starts the count again.

The figure ``update_skipped_s`` says, every cycle with a scan, for how long the update has been
skipped (0 on an updated cycle).
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from smartloc.hookspecs import CycleView, MonitorOutput, MonitorSpec, SetupContext

__all__ = [
    "SKIPPED_FIGURE",
    "UPDATE_TIMEOUT_EVENT",
    "UpdateTimeoutMonitor",
    "UpdateTimeoutOptions",
    "update_timeout_spec",
]

#: The event the monitor raises; t14 of nets/smart_localization_timeout.yaml takes it.
UPDATE_TIMEOUT_EVENT = "UpdateTimeout"

#: The figure with the time the update has been skipped in a row, seconds.
SKIPPED_FIGURE = "update_skipped_s"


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
        """Start with no skipped update.

        Args:
            options: The monitor's options.
        """
        self.options = options
        self._since: float | None = None

    def evaluate(self, view: CycleView) -> MonitorOutput:
        """Count the skipped updates; raise the event once they last ``after_s`` seconds."""
        if view.frame.scan is None:
            return MonitorOutput()
        if view.updated:
            self._since = None
            return MonitorOutput(figures={SKIPPED_FIGURE: 0.0})
        now = float(view.frame.time)
        if self._since is None or now < self._since:
            self._since = now
        skipped = now - self._since
        if skipped < self.options.after_s:
            return MonitorOutput(figures={SKIPPED_FIGURE: skipped})
        self._since = now
        return MonitorOutput(events=(UPDATE_TIMEOUT_EVENT,), figures={SKIPPED_FIGURE: skipped})


def _create(options: UpdateTimeoutOptions, context: SetupContext) -> UpdateTimeoutMonitor:
    return UpdateTimeoutMonitor(options)


def update_timeout_spec() -> MonitorSpec[Any]:
    """The ``update_timeout`` monitor's spec (listed by the package's ``smartloc_monitors``)."""
    return MonitorSpec(
        name="update_timeout",
        options_model=UpdateTimeoutOptions,
        create=_create,
        events=(UPDATE_TIMEOUT_EVENT,),
        description="UpdateTimeout once the sensor update has been skipped after_s seconds",
    )
