from __future__ import annotations

from typing import Any

import pytest


@pytest.fixture(scope="session")
def office_world() -> Any:
    from smartloc.sim.world import load_world

    return load_world("office_floor")


@pytest.fixture(scope="session")
def office_lemset(office_world: Any) -> Any:
    from smartloc.bench.lem import lemset_for_world

    return lemset_for_world(office_world, seed=0)
