"""The simulator as an input source of ``smartloc run`` (plugin ``simulator``).

Registered through the ``smartloc`` entry-point group like every other provider. A robot
config selects it with::

    source:
      plugin: simulator
      options: {world: exhibition_hall, people: 20, frames: scan}

It is a :class:`~smartloc.sources.ClosedLoopSource`: after every cycle the runtime hands it the
motion the net's marking asks for (``random`` exploration while not localized, ``planned``
once localized, ``stop``), so the net really drives the simulated robot. The simulator's seed
comes from the run's seed (the source's generator) unless the options fix one.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from smartloc.hookspecs import SetupContext, SourceSpec, hookimpl
from smartloc.io.records import SonarReading
from smartloc.sim.simulator import SimOptions, Simulator
from smartloc.sim.world import ScenarioEvent, load_world, with_events
from smartloc.sources import Frame, MotionCommand

__all__ = ["SimulatorSource", "SimulatorSourceOptions", "smartloc_sources"]


class SimulatorSourceOptions(BaseModel):
    """Options of the ``simulator`` source."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    world: str = Field(
        "exhibition_hall",
        description="A bundled world's name or a world file (relative to the config's folder).",
    )
    people: int | None = Field(None, ge=0, description="Number of people (default: the world's).")
    seed: int | None = Field(
        None, ge=0, description="Fix the simulation seed (default: from the run)."
    )
    max_frames: int | None = Field(None, ge=1, description="End the source after this many.")
    frames: Literal["scan", "event"] = Field(
        "scan",
        description=(
            "'scan': one frame per laser scan, carrying every sonar ring reading since the "
            "previous scan frame (each with its own time and odometry); 'event': one frame "
            "per laser or sonar event (sonar-only frames have no scan)."
        ),
    )
    sim: SimOptions = Field(
        default_factory=SimOptions, description="Laser, sonar, odometry noise, motion options."
    )
    events: list[ScenarioEvent] = Field(
        default_factory=list, description="Scenario events (crowd, kidnap) added to the world's."
    )
    world_events: bool = Field(True, description="Keep the world file's own events.")


class SimulatorSource:
    """A :class:`Simulator` seen as a closed-loop input source.

    Args:
        simulator: The simulator.
        every: ``scan`` (frames with a laser scan only) or ``event`` (every sensor event).
        max_frames: Stop after this many frames (``None``: run until closed).
    """

    def __init__(
        self, simulator: Simulator, every: Literal["scan", "event"], max_frames: int | None
    ) -> None:
        self.simulator = simulator
        self.every = every
        self.max_frames = max_frames
        self._closed = False
        self.commands: list[MotionCommand] = []

    def frames(self) -> Iterator[Frame]:
        """Yield frames until ``max_frames`` or :meth:`close`.

        With ``every="scan"`` each frame carries every sonar reading taken since the previous
        scan frame (the ones of its own instant included), oldest first; none is dropped or
        repeated.
        """
        sim = self.simulator
        count = 0
        pending: list[SonarReading] = []
        while not self._closed and (self.max_frames is None or count < self.max_frames):
            frame = sim.step()
            if self.every == "scan":
                pending.extend(frame.sonar)
                if frame.scan is None:
                    continue
                frame = Frame(
                    time=frame.time,
                    odometry=frame.odometry,
                    scan=frame.scan,
                    sonar=tuple(pending),
                    truth=frame.truth,
                )
                pending.clear()
            count += 1
            yield frame

    def command(self, command: MotionCommand) -> None:
        """Apply the motion the net asks for from the next frame on."""
        if not self.commands or self.commands[-1] != command:
            self.commands.append(command)
        self.simulator.command(command)

    def close(self) -> None:
        """End the run; safe to call twice."""
        self._closed = True
        self.simulator.close()


def _create(options: SimulatorSourceOptions, ctx: SetupContext) -> SimulatorSource:
    candidate = Path(options.world)
    if not candidate.is_absolute() and (ctx.base_dir / candidate).is_file():
        candidate = ctx.base_dir / candidate
    world = load_world(candidate if candidate.is_file() else options.world)
    if options.events or not options.world_events:
        world = with_events(world, options.events, keep_own=options.world_events)
    seed = options.seed if options.seed is not None else int(ctx.rng.integers(0, 2**31 - 1))
    sim = Simulator(world, options.sim, seed=seed, people=options.people, grid=None)
    ctx.log.info("simulating %s with %d people, seed %d", world.name, sim.n_people, seed)
    return SimulatorSource(sim, options.frames, options.max_frames)


@hookimpl
def smartloc_sources() -> Sequence[SourceSpec[Any]]:
    """The ``simulator`` source."""
    return [
        SourceSpec(
            name="simulator",
            options_model=SimulatorSourceOptions,
            create=_create,
            description="simulated robot in a world with moving people (closed loop)",
        )
    ]
