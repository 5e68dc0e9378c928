import json

from click.testing import CliRunner

from smartloc.cli import main


def test_user_errors_are_json_when_json_was_asked_and_never_a_traceback(tmp_path):
    missing = str(tmp_path / "absent.log")
    r = CliRunner().invoke(main, ["log", "info", missing, "--format", "json"])
    assert r.exit_code == 2
    payload = json.loads(r.stdout)
    assert payload["diagnostics"][0]["message"] == "file not found"
    assert payload["diagnostics"][0]["file"] == missing
    text = CliRunner().invoke(main, ["log", "info", missing])
    assert text.exit_code == 2
    assert "file not found" in text.output and "Traceback" not in text.output
    assert not text.stdout.lstrip().startswith("{")
