"""``smartloc log to-rosbag`` and the commands that read logs, given a ROS bag."""

import json
from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main
from tests.conftest import shared_file

CONFIG = Path(__file__).resolve().parents[2] / "configs" / "replay_intel.yaml"


def test_cmu_log_to_ros2_bag_keeps_scans_odometry_and_mounting(tmp_path: Path) -> None:
    log = shared_file("laser/cmu-wean/robotdata1.log.gz")
    bag = tmp_path / "wean1"
    runner = CliRunner()
    made = runner.invoke(main, ["log", "to-rosbag", str(log), str(bag), "--format", "json"])
    assert made.exit_code == 0, made.output
    assert json.loads(made.output) == {"bag": str(bag), "ros": 2, "scans": 713, "odometry": 1505}
    info = runner.invoke(main, ["log", "info", str(bag), "--format", "json"])
    assert info.exit_code == 0, info.output
    s = json.loads(info.output)
    assert s["format"] == "rosbag"
    assert s["laser"]["scans"] == 713 and s["laser"]["beams"] == {"180": 713}
    assert s["params"]["laser_offset_source"] == "tf_static"
    again = runner.invoke(main, ["log", "to-rosbag", str(log), str(bag)])
    assert again.exit_code == 2
    assert "never overwritten" in again.output and "Traceback" not in again.output


def test_replay_reads_a_ros1_bag(tmp_path: Path) -> None:
    clf = shared_file("laser/intel-910-raw.clf.gz")
    reference = shared_file("laser/intel-910-gmapping.tum.gz")
    bag = tmp_path / "intel.bag"
    runner = CliRunner()
    made = runner.invoke(main, ["log", "to-rosbag", str(clf), str(bag), "--ros", "1"])
    assert made.exit_code == 0, made.output
    args = ["replay", str(bag), "--reference", str(reference), "--max-scans", "40"]
    result = runner.invoke(main, [*args, "--config", str(CONFIG), "--format", "json"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.output)
    assert summary["log_format"] == "rosbag"
    assert summary["wrong_absolute_poses"] == 0
    assert summary["position_error_m"]["max"] < 0.3


def test_wrong_topic_is_a_user_error(tmp_path: Path) -> None:
    clf = shared_file("laser/intel-910-raw.clf.gz")
    bag = tmp_path / "intel"
    runner = CliRunner()
    assert runner.invoke(main, ["log", "to-rosbag", str(clf), str(bag)]).exit_code == 0
    bad = runner.invoke(main, ["log", "info", str(bag), "--scan-topic", "/front"])
    assert bad.exit_code == 2
    assert "'/front'" in bad.output and "/scan" in bad.output
    assert "Traceback" not in bad.output
