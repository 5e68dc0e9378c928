"""Building what a run needs from a resolved config: the map and the input source."""

from __future__ import annotations

import logging
from typing import Any

from smartloc.errors import PluginError
from smartloc.hookspecs import SetupContext
from smartloc.runtime.config import LoadedConfig
from smartloc.runtime.cycle import Runtime
from smartloc.se2 import Pose2D
from smartloc.sources import InputSource

__all__ = ["load_world_map", "open_source"]


def load_world_map(loaded: LoadedConfig) -> Any:
    """The map the config names (a ROS map_server YAML), or ``None``.

    Raises:
        MapFileError: The map file is invalid (located).
    """
    if loaded.config.map is None:
        return None
    from smartloc.maps.ros_map import read_ros_map

    return read_ros_map(loaded.resolve(loaded.config.map))


def open_source(loaded: LoadedConfig, runtime: Runtime) -> InputSource:
    """Build the config's input source with the run's source generator.

    Raises:
        PluginError: The source's factory failed or built something that is not a source.
    """
    part = loaded.source
    laser = loaded.config.sensors.laser
    ctx = SetupContext(
        rng=runtime.source_rng,
        world_map=runtime.world_map,
        laser_offset=Pose2D(*laser.offset),
        laser_max_range=laser.max_range,
        base_dir=loaded.base_dir,
        log=logging.getLogger(f"smartloc.source.{part.name}"),
    )
    try:
        source = part.provided.spec.create(part.options, ctx)
    except PluginError:
        raise
    except Exception as exc:
        raise PluginError(
            f"source {part.name!r} (plugin {part.provided.plugin!r}) could not be created:"
            f" {type(exc).__name__}: {exc}"
        ) from exc
    if not isinstance(source, InputSource):
        raise PluginError(
            f"source {part.name!r} (plugin {part.provided.plugin!r}) built a"
            f" {type(source).__name__}, which has no frames()/close()"
        )
    return source
