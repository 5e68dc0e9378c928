"""Property tests: recorded runs always conform to their net; tampering is always caught;
malformed plugin output is always refused with PluginOutputError."""

from __future__ import annotations

import json
import math
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from smartloc.errors import PluginOutputError
from smartloc.hookspecs import Estimate
from smartloc.net.io import load_net
from smartloc.registry import Registry, build_registry
from smartloc.resources import find_bundled_net
from smartloc.runtime import Runtime, RunWriter, conform_run, load_config, open_source, read_run
from smartloc.runtime.faults import check_estimate
from smartloc.se2 import Pose2D
from smartloc.sources import Frame, write_frames_jsonl
from tests.runtime.conftest import BEHAVIOURS

rows = st.lists(
    st.fixed_dictionaries(
        {
            "v_s_mm2": st.sampled_from([1.0e6, 2.9e7, 3.1e7, 9.1e7]),
            "reliability": st.floats(0.0, 1.0),
            "corruption": st.floats(0.0, 1.0),
        }
    ),
    min_size=1,
    max_size=12,
)


@pytest.fixture(scope="module")
def registry() -> Registry:
    return build_registry()


def _record(folder: Path, figures: list[dict[str, float]], registry: Registry) -> Path:
    (folder / "f.yaml").write_text(
        yaml.safe_dump({"format": 1, "cycles": [{"figures": f} for f in figures]})
    )
    write_frames_jsonl(
        folder / "frames.jsonl",
        [Frame(float(i), Pose2D(0.1 * i, 0.0, 0.01 * i)) for i in range(len(figures))],
    )
    config = {
        "format": 1,
        "net": "smart_localization",
        "source": {"plugin": "recorded", "options": {"path": "frames.jsonl"}},
        "localizers": [
            {"plugin": "replay_figures", "options": {"path": "f.yaml"}},
            {"plugin": "dead_reckoning"},
        ],
        "monitors": [{"plugin": "smart_monitors"}],
        "behaviours": BEHAVIOURS,
    }
    (folder / "robot.yaml").write_text(yaml.safe_dump(config))
    loaded = load_config(folder / "robot.yaml", registry)
    runtime = Runtime(loaded, registry)
    with RunWriter(folder / "run.jsonl") as writer:
        runtime.run(open_source(loaded, runtime), writer=writer)
    return folder / "run.jsonl"


SETTINGS = settings(
    max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)


@SETTINGS
@given(figures=rows, data=st.data())
def test_recorded_runs_conform_and_any_tamper_is_the_first_deviation(
    registry: Registry, figures: list[dict[str, float]], data: Any
) -> None:
    net_path = find_bundled_net("smart_localization")
    assert net_path is not None
    net = load_net(net_path)
    with tempfile.TemporaryDirectory() as tmp:
        run = _record(Path(tmp), figures, registry)
        assert conform_run(read_run(run), net).ok
        # The invariants of the shipped net hold in every recorded marking.
        for cycle in read_run(run):
            m = cycle["marking"]
            for group in (("P1", "P2"), ("P3", "P4"), ("P5", "P6", "P7", "P8"), ("P9", "P10")):
                assert sum(m.get(p, 0) for p in group) == 1
            # "Please move back" only while crowded.
            assert not m.get("P12") or m.get("P9")
        lines = run.read_text().splitlines()
        k = data.draw(st.integers(0, len(figures) - 1))
        place = data.draw(st.sampled_from(net.place_ids))
        cycle = json.loads(lines[k + 1])
        marking = dict(cycle["marking"])
        marking[place] = 0 if marking.get(place) else 1
        cycle["marking"] = {p: n for p, n in marking.items() if n}
        lines[k + 1] = json.dumps(cycle)
        run.write_text("\n".join(lines) + "\n")
        report = conform_run(read_run(run), net)
        assert report.first is not None and report.first.cycle == k


finite = st.floats(-1e3, 1e3)
anything = st.one_of(finite, st.just(math.nan), st.just(math.inf), st.just(-math.inf))


@settings(max_examples=200, deadline=None)
@given(
    pose=st.lists(anything, min_size=3, max_size=3),
    cov=st.lists(anything, min_size=9, max_size=9),
    shape=st.sampled_from([(3, 3), (9,), (1, 9)]),
    figure=anything,
)
def test_check_estimate_accepts_exactly_the_well_formed(
    pose: list[float], cov: list[float], shape: tuple[int, ...], figure: float
) -> None:
    covariance = np.asarray(cov).reshape(shape)
    est = Estimate(Pose2D(*pose), covariance, figures={"f": figure})
    try:
        out = check_estimate(est, "x")
    except PluginOutputError:
        return
    assert all(math.isfinite(v) for v in out.pose)
    c = np.asarray(out.covariance)
    assert c.shape == (3, 3) and np.all(np.isfinite(c)) and np.all(np.diag(c) >= 0)
    assert math.isfinite(out.figures["f"])


class _Chaos:
    """A localizer that fails (raises, NaN pose, wrong covariance shape) on chosen cycles."""

    def __init__(self, plan: list[str]) -> None:
        self.plan = plan
        self.k = -1

    def predict(self, motion: Pose2D, frame: Any) -> None:
        self.k += 1
        if self.plan[self.k] == "raise":
            raise RuntimeError("chaos")

    def update(self, scan: Any, world_map: Any) -> None:
        pass

    def estimate(self) -> Estimate:
        mode = self.plan[self.k]
        if mode == "nan":
            return Estimate(Pose2D(math.nan, 0, 0), np.eye(3))
        if mode == "shape":
            return Estimate(Pose2D(0, 0, 0), np.eye(4))
        rel = 0.9 if mode == "good" else 0.1
        return Estimate(
            Pose2D(float(self.k), 0, 0), np.eye(3), figures={"v_s_mm2": 1e6, "reliability": rel}
        )

    def set_sample_mode(self, mode: str) -> None:
        pass

    def anchor(self, pose: Pose2D, covariance: Any) -> None:
        pass


@settings(
    max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    plan=st.lists(
        st.sampled_from(["good", "bad", "raise", "nan", "shape"]), min_size=1, max_size=15
    )
)
def test_plugin_faults_never_stop_the_run_and_the_record_conforms(plan: list[str]) -> None:
    from pydantic import BaseModel

    from smartloc import hookimpl
    from smartloc.hookspecs import LocalizerSpec, NoOptions
    from smartloc.sources import frames_in_memory

    class Plugin:
        @hookimpl
        def smartloc_localizers(self) -> list[LocalizerSpec[BaseModel]]:
            return [LocalizerSpec("chaos", NoOptions, lambda o, c: _Chaos(plan))]

    registry = build_registry(extra=[("chaos", Plugin())])
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        config = {
            "format": 1,
            "net": "smart_localization",
            "source": {"plugin": "recorded", "options": {"path": "unused.jsonl"}},
            "localizers": [{"plugin": "chaos"}, {"plugin": "dead_reckoning"}],
            "monitors": [{"plugin": "smart_monitors"}],
            "behaviours": BEHAVIOURS,
        }
        (folder / "robot.yaml").write_text(yaml.safe_dump(config))
        loaded = load_config(folder / "robot.yaml", registry)
        runtime = Runtime(loaded, registry)
        frames = frames_in_memory(
            [Frame(float(i), Pose2D(0.1 * i, 0, 0)) for i in range(len(plan))]
        )
        with RunWriter(folder / "run.jsonl") as writer:
            result = runtime.run(frames, writer=writer, keep_records=True)
        assert result.cycles == len(plan)
        for mode, record in zip(plan, result.records, strict=True):
            failed = mode in ("raise", "nan", "shape")
            assert ("LocalizerFault" in record.events) == failed
            if failed:
                assert "P1" not in record.marking  # routed away from success
                assert record.pose_source != "localizer"
        net_path = find_bundled_net("smart_localization")
        assert net_path is not None
        assert conform_run(read_run(folder / "run.jsonl"), load_net(net_path)).ok
