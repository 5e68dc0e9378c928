from __future__ import annotations

from typing import Any

import pytest


@pytest.fixture(scope="session")
def office_world() -> Any:
    from smartloc.sim.world import load_world

    return load_world("office_floor")


@pytest.fixture(scope="session")
def office_lemset(office_world: Any) -> Any:
    """office_floor's LEM set (seed 0, default options) through the session's LEM set cache,
    so it is built once per test session and shared with the demo tests."""
    from smartloc.bench.lem import world_geometry
    from smartloc_lem.cache import cached_lemset, default_cache_dir
    from smartloc_lem.lemset import LemOptions

    return cached_lemset(world_geometry(office_world), LemOptions(), 0, default_cache_dir()).lemset
