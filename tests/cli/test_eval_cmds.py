import json

from click.testing import CliRunner

from smartloc.cli import main
from tests.conftest import shared_file


def test_eval_relations_json_and_odometry_export(tmp_path):
    log = shared_file("laser/intel-910-raw.clf.gz")
    rel = shared_file("laser/intel-910.relations")
    odo = tmp_path / "odo.tum"
    runner = CliRunner()
    r = runner.invoke(main, ["log", "odometry", str(log), "-o", str(odo)])
    assert r.exit_code == 0, r.output
    again = runner.invoke(main, ["log", "odometry", str(log), "-o", str(odo)])
    assert again.exit_code == 2 and "--force" in again.output
    r = runner.invoke(main, ["eval", "relations", str(odo), str(rel), "--format", "json"])
    assert r.exit_code == 0, r.output
    data = json.loads(r.output)
    assert data["relations_used"] == 92
    assert set(data) >= {"translation_m", "rotation_deg", "translation_sq_m2", "rotation_sq_deg2"}
    assert set(data["translation_m"]) == {"mean", "std", "max"}
    r = runner.invoke(main, ["eval", "relations", str(odo), str(rel), "--max-span", "60"])
    assert r.exit_code == 0 and "70 relations" in r.output.replace(
        "70 of 70 relations", "70 relations"
    )


def test_eval_ate_json(tmp_path):
    ref = shared_file("laser/intel-910-gmapping.tum.gz")
    r = CliRunner().invoke(main, ["eval", "ate", str(ref), str(ref), "--format", "json"])
    assert r.exit_code == 0, r.output
    data = json.loads(r.output)
    assert data["poses_used"] == 910
    assert data["rmse_m"] == 0.0
