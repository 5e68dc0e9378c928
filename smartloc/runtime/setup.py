"""Building what a run needs from a resolved config: the map and the input source."""

from __future__ import annotations

import logging
from typing import Any

import numpy as np

from smartloc.errors import InputFileError, PluginError
from smartloc.hookspecs import SetupContext
from smartloc.registry import Registry
from smartloc.runtime.config import LoadedConfig
from smartloc.runtime.cycle import Runtime
from smartloc.se2 import Pose2D
from smartloc.sources import InputSource, MapSource

__all__ = ["load_world_map", "open_source", "prepare_run", "source_generator"]


def load_world_map(loaded: LoadedConfig) -> Any:
    """The map the config names (ROS map_server YAML, BeeSoft .dat, image), or ``None``.

    Raises:
        MapFileError: The map file is invalid (located), or an image has no map_resolution.
    """
    if loaded.config.map is None:
        return None
    from smartloc.maps.formats import load_map

    return load_map(loaded.resolve(loaded.config.map), resolution=loaded.config.map_resolution)


def source_generator(loaded: LoadedConfig, seed: int | None = None) -> np.random.Generator:
    """The input source's generator: the child of the run's seed after every part's."""
    n = len(loaded.localizers) + len(loaded.monitors) + len(loaded.behaviours)
    run_seed = loaded.config.seed if seed is None else seed
    return np.random.default_rng(np.random.SeedSequence(run_seed).spawn(n + 1)[n])


def open_source(loaded: LoadedConfig, runtime: Runtime) -> InputSource:
    """Build the config's input source with the run's source generator.

    Raises:
        PluginError: The source's factory failed or built something that is not a source.
    """
    return _build_source(loaded, runtime.source_rng, runtime.world_map)


def prepare_run(
    loaded: LoadedConfig, registry: Registry, *, seed: int | None = None
) -> tuple[Runtime, InputSource]:
    """Build the source, then the runtime, with the map from the config or from the source.

    The map is the config's ``map`` when it names one, otherwise the source's own when it is a
    :class:`~smartloc.sources.MapSource` (a simulator knows its world), otherwise ``None``.

    Args:
        loaded: The resolved config.
        registry: The plugins.
        seed: Overrides the config's seed.

    Returns:
        The runtime and its input source.

    Raises:
        PluginError: The source or a part could not be built.
        MapFileError: The config's map file is invalid.
    """
    world_map = load_world_map(loaded)
    source = _build_source(loaded, source_generator(loaded, seed), world_map)
    if world_map is None and isinstance(source, MapSource):
        world_map = source.world_map()
    return Runtime(loaded, registry, world_map=world_map, seed=seed), source


def _build_source(loaded: LoadedConfig, rng: np.random.Generator, world_map: Any) -> InputSource:
    part = loaded.source
    laser = loaded.config.sensors.laser
    ctx = SetupContext(
        rng=rng,
        world_map=world_map,
        laser_offset=Pose2D(*laser.offset),
        laser_max_range=laser.max_range,
        base_dir=loaded.base_dir,
        log=logging.getLogger(f"smartloc.source.{part.name}"),
    )
    try:
        source = part.provided.spec.create(part.options, ctx)
    except PluginError:
        raise
    except InputFileError as exc:  # a file its options name (a world, a log): keep the problems
        raise type(exc)(
            exc.diagnostics,
            f"source {part.name!r} (plugin {part.provided.plugin!r}) could not be created:"
            f" {exc.summary}",
        ) from exc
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
