import json

from click.testing import CliRunner

from smartloc.cli import main
from tests.conftest import shared_file


def test_log_info_json_summarises_the_intel_log():
    path = shared_file("laser/intel-910-raw.clf.gz")
    result = CliRunner().invoke(main, ["log", "info", str(path), "--format", "json"])
    assert result.exit_code == 0, result.output
    s = json.loads(result.output)
    assert s["messages"] == {"FLASER": 910}
    assert s["laser"]["beams"] == {"180": 910}
    assert s["laser"]["angular_resolution_deg"] == 1.0
    assert 490 < s["odometry_path_length_m"] < 510  # "about 500 m of travel"
    assert 2600 < s["duration_s"] < 2700  # "44 min"
    assert s["skipped_lines"] == {}


def test_log_info_text_and_missing_file():
    path = shared_file("laser/cmu-wean/robotdata1.log.gz")
    result = CliRunner().invoke(main, ["log", "info", str(path)])
    assert result.exit_code == 0
    assert "713" in result.output and "cmu" in result.output
    missing = CliRunner().invoke(main, ["log", "info", "does-not-exist.log"])
    assert missing.exit_code == 2
    assert "file not found" in missing.output
    assert "Traceback" not in missing.output
