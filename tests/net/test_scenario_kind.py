"""A demo scenario given to ``net run`` and a net scenario given to ``demo`` say so.

Found walking the journeys: ``smartloc demo --scenario nets/scenarios/crowd.yaml`` gave four
problems (duration_s missing, unknown keys net and cycles, a bad start) without saying that
the file is the other kind of scenario.
"""

from __future__ import annotations

import pytest

from smartloc.demo.scenario import load_scenario as load_demo_scenario
from smartloc.errors import ConfigError
from smartloc.net.scenario import load_scenario as load_net_scenario
from tests.conftest import REPO

NET_SCENARIO = REPO / "nets" / "scenarios" / "crowd.yaml"
DEMO_SCENARIO = REPO / "smartloc" / "demo" / "exhibition_hall.scenario.yaml"


def test_a_net_scenario_given_to_the_demo() -> None:
    with pytest.raises(ConfigError) as info:
        load_demo_scenario(NET_SCENARIO)
    d = info.value.diagnostics[0]  # first; the ordinary key problems follow
    assert (d.file, d.line) == (str(NET_SCENARIO), 1)
    assert d.message == (
        "this is a net scenario (read by `smartloc net run --scenario`), not a demo scenario"
    )
    assert d.hint == "give a demo scenario here; see docs/demo.md, 'The scenario file'"


def test_a_demo_scenario_given_to_net_run() -> None:
    with pytest.raises(ConfigError) as info:
        load_net_scenario(DEMO_SCENARIO)
    d = info.value.diagnostics[0]
    assert (d.file, d.line) == (str(DEMO_SCENARIO), 1)
    assert d.message == (
        "this is a demo scenario (read by `smartloc demo --scenario`), not a net scenario"
    )
    assert d.hint == "give a net scenario here; see docs/engine.md, 'Scenario files'"


def test_each_loader_still_reads_its_own_kind() -> None:
    assert load_net_scenario(NET_SCENARIO).cycles
    assert load_demo_scenario(DEMO_SCENARIO).duration_s > 0
