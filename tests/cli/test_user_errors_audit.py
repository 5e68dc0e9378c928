"""The user's audit: every command given the inputs users get wrong exits 2 with a located message.

Each case is a command line fed one bad input (a missing file, a folder, an empty or binary file,
a truncated gzip, YAML with a tab / a duplicate key / a wrong type / an unknown key, a net arc to
an unknown place, a PNML with a DOCTYPE, a log or TUM line that is malformed, a bad option
value). The bar (DESIGN.md section 10): exit status 2, no Python traceback, a message that names
the file (and the line, column or element when there is one) and what is wrong; with
``--format json`` the error is pure JSON on standard output.

The cases marked "was broken" failed the bar before the audit (a traceback, exit 0 on bad
input, or text instead of JSON); the others keep the bar from regressing.
"""

from __future__ import annotations

import contextlib
import gzip
import json
import os
import threading
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from click.testing import CliRunner

from smartloc.cli import main
from tests.conftest import REPO

NET = REPO / "nets" / "smart_localization.yaml"
#: The line of the net that tab.yaml indents with a tab (the first place), "LINE:1" in messages.
TAB_AT = "tab.yaml:{}:1".format(
    NET.read_text(encoding="utf-8")
    .splitlines()
    .index('  - {id: P1, label: "State: Local Success"}')
    + 1
)

_FLASER = "FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 {t} host {t}\n"
_TUM = "{t} 0.5 0.25 0 0 0 0 1\n"


def _write_inputs(root: Path) -> None:
    """Write every bad input of the audit under ``root``."""
    net = NET.read_text(encoding="utf-8")
    (root / "adir").mkdir()
    (root / "empty.yaml").write_text("", encoding="utf-8")
    (root / "empty.jsonl").write_text("", encoding="utf-8")
    binary = bytes(range(256)) * 8
    for name in ("bin.yaml", "bin.tum", "bin.jsonl", "bin.log"):
        (root / name).write_bytes(binary)
    whole = gzip.compress("".join(_FLASER.format(t=i) for i in range(400)).encode())
    (root / "trunc.log.gz").write_bytes(whole[: len(whole) // 2])
    whole_tum = gzip.compress("".join(_TUM.format(t=i) for i in range(400)).encode())
    (root / "trunc.tum.gz").write_bytes(whole_tum[: len(whole_tum) // 2])
    (root / "tab.yaml").write_text(net.replace("  - {id: P1,", "\t- {id: P1,", 1), encoding="utf-8")
    (root / "dup.yaml").write_text(
        net.replace("name: smart_localization\n", "name: smart_localization\nname: twice\n", 1),
        encoding="utf-8",
    )
    (root / "wrongtype.yaml").write_text(
        net.replace("format: 1\n", "format: one\n", 1), encoding="utf-8"
    )
    (root / "unknownkey.yaml").write_text(
        net.replace("format: 1\n", "format: 1\ncolour: red\n", 1), encoding="utf-8"
    )
    (root / "unknownplace.yaml").write_text(
        net.replace("in: [P2]", "in: [P99]", 1), encoding="utf-8"
    )
    (root / "doctype.pnml").write_text(
        '<?xml version="1.0"?>\n<!DOCTYPE pnml [<!ENTITY x "boom">]>\n'
        '<pnml xmlns="http://www.pnml.org/version-2009/grammar/pnml"><net id="n"'
        ' type="http://www.pnml.org/version-2009/grammar/ptnet"><page id="g">'
        '<place id="p1"><name><text>&x;</text></name></place></page></net></pnml>\n',
        encoding="utf-8",
    )
    (root / "huge.yaml").write_text(
        "format: 1\nname: huge\nplaces:\n  - {id: P1, tokens: 99999999999999999999999}\n"
        "transitions:\n  - {id: t1, in: [P1], out: [P1], event: E}\n",
        encoding="utf-8",
    )
    good = "".join(_FLASER.format(t=i) for i in range(3))
    (root / "carmen_bad.log").write_text(good + "FLASER 3 1.0 2.0\n" + good, encoding="utf-8")
    (root / "cmu_bad.log").write_text(
        "O 0 0 0 0.1\nL 0 0 0 0 0 0 " + "100 " * 180 + "0.2\nL 1 2 zz\n", encoding="utf-8"
    )
    tum = "".join(_TUM.format(t=i) for i in range(5))
    (root / "ok.tum").write_text(tum, encoding="utf-8")
    (root / "fewcols.tum").write_text(tum + "5 0.5 0.25\n", encoding="utf-8")
    (root / "nan.tum").write_text(tum + "5 0.5 nan 0 0 0 0 1\n", encoding="utf-8")
    (root / "inf.relations").write_text("0 1 0 0 0 0 0 inf\n", encoding="utf-8")
    (root / "text.jsonl").write_text("this is not a run record\n", encoding="utf-8")
    corridor = (REPO / "smartloc" / "sim" / "worlds" / "corridor.yaml").read_text(encoding="utf-8")
    (root / "nan_world.yaml").write_text(
        corridor.replace("grid_resolution_m: 0.05", "grid_resolution_m: .nan", 1), encoding="utf-8"
    )
    (root / "inf_options.yaml").write_text("laser: {max_range_m: .inf}\n", encoding="utf-8")
    ros = "image: map.pgm\nresolution: 0.05\norigin: {o}\noccupied_thresh: 0.65\nfree_thresh: 0.2\n"
    (root / "short_origin.yaml").write_text(ros.format(o="[0, 0]"), encoding="utf-8")
    (root / "long_origin.yaml").write_text(ros.format(o="[0, 0, 0, 1]"), encoding="utf-8")


@dataclass(frozen=True)
class Case:
    """One bad command line and what its message must name.

    Attributes:
        id: The pytest id.
        args: The command line after ``smartloc``; ``{d}`` is the inputs folder.
        shows: Substrings the error must contain (``{d}`` replaced), e.g. ``"bad.log:16"``.
    """

    id: str
    args: tuple[str, ...]
    shows: tuple[str, ...] = field(default_factory=tuple)


def _case(case_id: str, command: str, *shows: str) -> Case:
    return Case(case_id, tuple(command.split()), shows)


CASES = [
    # --- usage (was broken with --format json: click's text on stderr, nothing on stdout)
    _case("unknown-command", "nosuch", "No such command 'nosuch'"),
    _case("unknown-subcommand", "net nosuch", "No such command 'nosuch'"),
    _case("missing-argument", "net check", "Missing argument"),
    _case("unknown-option", "verify " + str(NET) + " --colour red", "--colour"),
    # --- nets: every reading command shares the readers; one command per input kind.
    _case("net-check-missing", "net check {d}/absent.yaml", "absent.yaml", "file not found"),
    _case("net-show-folder", "net show {d}/adir", "adir"),
    _case("net-run-empty", "net run {d}/empty.yaml --events LocSucc", "empty.yaml:1:1", "empty"),
    _case("net-show-binary", "net show {d}/bin.yaml", "bin.yaml", "UTF-8"),
    _case("verify-tab", "verify {d}/tab.yaml", TAB_AT, "tabs"),
    _case("analyze-duplicate-key", "analyze -q {d}/dup.yaml", "dup.yaml:4:1", "duplicate key"),
    _case(
        "net-render-wrong-type", "net render {d}/wrongtype.yaml -o {d}/x.dot", "wrongtype.yaml:2"
    ),
    _case("net-show-unknown-key", "net show {d}/unknownkey.yaml", "unknownkey.yaml:3:1", "colour"),
    _case(
        "net-check-unknown-place", "net check {d}/unknownplace.yaml", "unknownplace.yaml:", "P99"
    ),
    _case("net-convert-doctype", "net convert {d}/doctype.pnml {d}/x.yaml", "doctype.pnml:2"),
    # was broken: a token count beyond 64 bits passed net check, then every command that
    # compiles the net (run, analyze, verify) gave an OverflowError traceback.
    _case("net-run-huge-tokens", "net run {d}/huge.yaml --events E", "huge.yaml:4:14", "count"),
    _case("analyze-huge-tokens", "analyze -q {d}/huge.yaml", "places[0].tokens"),
    _case("net-check-huge-tokens", "net check {d}/huge.yaml", "more than smartloc can count"),
    _case("net-run-unknown-event", "net run " + str(NET) + " --events Foo", "Foo"),
    # was broken: a click usage error (a folder given for FILE) was text even with --format json.
    _case("net-convert-folder", "net convert {d}/adir {d}/x.pnml", "adir", "directory"),
    _case("net-render-folder", "net render {d}/adir -o {d}/x.dot", "adir", "directory"),
    _case("verify-junit-folder", "verify " + str(NET) + " --junit {d}/adir", "adir", "directory"),
    # --- logs
    _case("log-info-missing", "log info {d}/absent.log", "absent.log", "file not found"),
    _case("log-info-folder", "log info {d}/adir", "adir", "directory"),
    _case("log-info-binary", "log info {d}/bin.log", "bin.log", "no CARMEN message"),
    _case("log-info-truncated-gzip", "log info {d}/trunc.log.gz", "trunc.log.gz", "truncated"),
    _case("log-info-strict-carmen", "log info --strict {d}/carmen_bad.log", "carmen_bad.log:4"),
    _case("log-info-strict-cmu", "log info --strict {d}/cmu_bad.log", "cmu_bad.log:3"),
    # --- trajectories and relations
    _case(
        "eval-ate-few-columns", "eval ate {d}/fewcols.tum {d}/ok.tum", "fewcols.tum:6", "3 fields"
    ),
    _case("eval-ate-binary", "eval ate {d}/ok.tum {d}/bin.tum", "bin.tum:1"),
    _case("eval-ate-truncated-gzip", "eval ate {d}/trunc.tum.gz {d}/ok.tum", "trunc.tum.gz"),
    _case("eval-ate-empty", "eval ate {d}/empty.yaml {d}/ok.tum", "empty.yaml", "no pose"),
    # was broken: NaN and inf were read as numbers (eval relations printed NaN errors, exit 0).
    _case("eval-ate-nan", "eval ate {d}/nan.tum {d}/ok.tum", "nan.tum:6:7", "y is nan"),
    _case(
        "eval-relations-inf",
        "eval relations {d}/ok.tum {d}/inf.relations",
        "inf.relations:1:15",
        "yaw is inf",
    ),
    _case(
        "eval-relations-nan-poses",
        "eval relations {d}/nan.tum {d}/inf.relations",
        "nan.tum:6:7",
    ),
    # --- run records
    # was broken: a binary run record gave a UnicodeDecodeError traceback.
    _case("conform-binary", "conform {d}/bin.jsonl " + str(NET), "bin.jsonl", "UTF-8"),
    # was broken: an empty run record "conformed" (exit 0, fitness 1.0, 0 cycles).
    _case("conform-empty", "conform {d}/empty.jsonl " + str(NET), "empty.jsonl", "empty"),
    _case("conform-not-json", "conform {d}/text.jsonl " + str(NET), "text.jsonl:1:1", "JSON"),
    # was broken (JSON): click's own folder check.
    _case("conform-folder", "conform {d}/adir " + str(NET), "adir", "directory"),
    # --- configs, worlds, simulator
    _case("run-missing", "run {d}/absent.yaml", "absent.yaml", "file not found"),
    _case("run-unknown-key", "run {d}/unknownkey.yaml", "unknownkey.yaml:3:1", "colour"),
    _case("run-folder", "run {d}/adir", "adir", "directory"),
    _case("world-check-tab", "world check {d}/tab.yaml", TAB_AT, "tabs"),
    _case("world-check-empty", "world check {d}/empty.yaml", "empty.yaml:1:1"),
    _case("sim-options-duplicate", "sim corridor --options {d}/dup.yaml --out {d}/s", "dup.yaml"),
    _case("sim-options-missing", "sim corridor --options {d}/absent.yaml", "absent.yaml"),
    # was broken: a .nan in a world file was a ValueError traceback (cannot convert NaN).
    _case("world-check-nan", "world check {d}/nan_world.yaml", "nan_world.yaml:8:20", "finite"),
    _case("sim-nan-world", "sim {d}/nan_world.yaml --out {d}/s", "grid_resolution_m"),
    _case("sim-options-inf", "sim corridor --options {d}/inf_options.yaml", "inf_options.yaml:1"),
    _case("sim-bad-crowd", "sim corridor --crowd x --out {d}/s", "--crowd", "T:D:K"),
    _case("sim-unknown-world", "sim nosuchworld --out {d}/s", "nosuchworld", "bundled worlds"),
    # --- replay options (checked before any log is read)
    _case(
        "replay-pose-two-numbers",
        "replay {d}/carmen_bad.log --initial-pose 1,2",
        "--initial-pose",
        "x,y,theta",
    ),
    _case(
        "replay-pose-not-numbers",
        "replay {d}/carmen_bad.log --initial-pose a,b,c",
        "--initial-pose",
    ),
    # was broken: a NaN or infinite start pose was accepted (every cycle a localizer fault).
    _case(
        "replay-pose-nan", "replay {d}/carmen_bad.log --initial-pose nan,0,0", "finite", "nan,0,0"
    ),
    _case("replay-pose-inf", "replay {d}/carmen_bad.log --initial-pose 1,2,inf", "finite"),
    # was broken: click's ranges let nan through (nan < 0 is false); sim then failed writing
    # its summary (ValueError traceback), analyze took inf as a time budget.
    _case("sim-nan-laser-rate", "sim corridor --laser-rate nan --out {d}/s", "--laser-rate", "nan"),
    _case("analyze-inf-budget", "analyze " + str(NET) + " --time-budget inf", "finite"),
    _case("eval-ate-nan-tolerance", "eval ate {d}/ok.tum {d}/ok.tum --tolerance nan", "finite"),
    _case("world-render-nan-time", "world render corridor -o {d}/w.png --at nan", "--at"),
    _case("replay-negative-max-scans", "replay {d}/carmen_bad.log --max-scans -1", "--max-scans"),
    # was broken: "ok.tum: File exists" (the OS error of making a folder over a file).
    _case("map-build-out-is-a-file", "map build {d}/carmen_bad.log --out {d}/ok.tum", "is a file"),
    _case("map-build-negative-max-scans", "map build {d}/carmen_bad.log --max-scans -1", "-1"),
    _case("replay-missing-log", "replay {d}/absent.log", "absent.log", "file not found"),
    # --- maps
    # was broken: a resolution asking for petabytes was a MemoryError traceback.
    _case(
        "world-map-tiny-resolution",
        "world map corridor -o {d}/m.yaml --resolution 1e-7",
        "not enough memory",
        "--resolution",
    ),
    # was broken: "origin: [0, 0]" said "required key 'origin' is missing"; [0, 0, 0, 1]
    # gave pydantic's raw "Tuple should have at most 3 items after validation".
    _case(
        "map-info-short-origin",
        "map info {d}/short_origin.yaml",
        "short_origin.yaml:3:9",
        "expected at least 3 items, got 2",
    ),
    _case("map-info-long-origin", "map info {d}/long_origin.yaml", "at most 3 items, got 4"),
    _case("map-info-tab", "map info {d}/tab.yaml", TAB_AT),
    _case("map-info-wrong-type", "map info {d}/wrongtype.yaml", "wrongtype.yaml"),
    _case("schema-output-folder", "schema -o {d}/adir", "adir", "directory"),
    # --- outputs whose folder cannot exist (its parent is a file)
    # was broken: each of these was a NotADirectoryError traceback (exit 1).
    _case("schema-output-under-a-file", "schema -o {d}/ok.tum/s.json", "ok.tum/s.json"),
    _case("net-render-output-under-a-file", "net render " + str(NET) + " -o {d}/ok.tum/r.dot"),
    _case("world-render-output-under-a-file", "world render corridor -o {d}/ok.tum/w.png"),
    # was broken: log odometry had no --format, and a bad -o was a traceback.
    _case("log-odometry-output-under-a-file", "log odometry {d}/carmen_bad.log -o {d}/ok.tum/o"),
    _case("log-odometry-missing", "log odometry {d}/absent.log -o {d}/o.tum", "absent.log"),
    _case("sim-out-under-a-file", "sim corridor --steps 2 --out {d}/ok.tum/sim", "ok.tum/sim"),
    # was broken: these replaced an existing file without being asked (exit 0).
    _case("world-render-existing-output", "world render corridor -o {d}/ok.tum", "exists"),
    _case(
        "map-overlay-existing-image",
        "map overlay {d}/absent.yaml {d}/absent.yaml --image {d}/ok.tum",
        "ok.tum exists",
    ),
    # was broken: world schema had no --format, and a bad -o was a traceback.
    _case("world-schema-output-under-a-file", "world schema -o {d}/ok.tum/s.json", "ok.tum"),
]


@pytest.fixture(scope="module")
def inputs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("bad_inputs")
    _write_inputs(root)
    return root


def _invoke(args: list[str], cwd: Path) -> tuple[int, str, str, BaseException | None]:
    old = Path.cwd()
    os.chdir(cwd)  # outputs a command might write by default land in the test's folder
    try:
        result = CliRunner(env={"COLUMNS": "200"}).invoke(main, args)
    finally:
        os.chdir(old)
    return result.exit_code, result.stdout, result.stderr, result.exception


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input_is_a_located_message_and_exit_2(case: Case, inputs: Path) -> None:
    args = [a.replace("{d}", str(inputs)) for a in case.args]
    code, stdout, stderr, exc = _invoke(args, inputs)
    assert exc is None or isinstance(exc, SystemExit), f"traceback: {exc!r}"
    assert code == 2, stdout + stderr
    text = stdout + stderr
    assert "Traceback" not in text
    for needle in case.shows:
        assert needle.replace("{d}", str(inputs)) in text, text


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_with_format_json_the_error_is_json_on_stdout(case: Case, inputs: Path) -> None:
    args = [a.replace("{d}", str(inputs)) for a in case.args]
    code, stdout, _stderr, exc = _invoke([*args, "--format", "json"], inputs)
    assert exc is None or isinstance(exc, SystemExit), f"traceback: {exc!r}"
    assert code == 2
    payload = json.loads(stdout)
    shown = _as_text(payload)
    assert shown.strip(), stdout
    for needle in case.shows:
        assert needle.replace("{d}", str(inputs)) in shown, shown


def _as_text(payload: dict[str, object]) -> str:
    """The errors of a JSON answer as the CLI prints them (``file:line:column: message``).

    A single-file command answers ``{"error", "diagnostics"}``; ``verify`` and ``net check``
    answer per file (``{"nets": [...]}``, ``{"files": [{"errors": [...]}]}``).
    """
    lines = [str(payload[k]) for k in ("error", "hint") if payload.get(k)]
    for key in ("diagnostics", "errors"):
        for d in payload.get(key, []):  # type: ignore[attr-defined]
            where = ":".join(str(d[k]) for k in ("file", "line", "column") if d[k] is not None)
            lines.append(f"{where}: {d['path']}: {d['message']} (hint: {d['hint']})")
    for key in ("nets", "files"):
        for item in payload.get(key, []):  # type: ignore[attr-defined]
            lines.append(_as_text(item))
    return "\n".join(line for line in lines if line)


def test_a_usage_error_with_format_json_names_the_command_and_its_help() -> None:
    result = CliRunner().invoke(main, ["replay", "x.log", "--max-scans", "-1", "--format=json"])
    assert result.exit_code == 2
    payload = json.loads(result.stdout)
    assert "--max-scans" in payload["error"] and "-1" in payload["error"]
    assert payload["command"].endswith("replay")
    assert payload["hint"].endswith("replay --help'")


def test_a_usage_error_without_json_stays_click_text_on_stderr() -> None:
    result = CliRunner().invoke(main, ["replay", "x.log", "--max-scans", "-1"])
    assert result.exit_code == 2
    assert result.stdout == ""
    assert "Invalid value for '--max-scans'" in result.stderr
    assert "Usage:" in result.stderr


def test_map_build_reports_the_log_lines_it_skipped(inputs: Path, tmp_path: Path) -> None:
    """Was broken: map build dropped malformed log lines without a word (never data lost)."""
    log = str(inputs / "carmen_bad.log")
    args = ["map", "build", log, "--no-register", "--quiet", "--out", str(tmp_path / "m")]
    result = CliRunner().invoke(main, [*args, "--format", "json"])
    assert result.exit_code == 0, result.output
    issues = json.loads(result.stdout)["log_issues"]
    assert issues["skipped_lines"] == {"truncated line": 1}
    assert issues["first_line"] == {"truncated line": 4}
    text = CliRunner().invoke(main, [*args, "--force"])
    assert text.exit_code == 0
    assert "skipped 1 malformed line (truncated line, first at line 4)" in text.stderr


def test_map_build_on_a_missing_log_leaves_no_output_folder(tmp_path: Path) -> None:
    out = tmp_path / "never"
    args = ["map", "build", str(tmp_path / "absent.log"), "--out", str(out)]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 2
    assert not out.exists()


def _fifo_feeding(path: Path, data: bytes) -> threading.Thread:
    """Make ``path`` a FIFO and write ``data`` into it from a thread once a reader opens it."""
    os.mkfifo(path)

    def feed() -> None:
        with contextlib.suppress(BrokenPipeError), path.open("wb") as fifo:
            fifo.write(data)

    thread = threading.Thread(target=feed, daemon=True)
    thread.start()
    return thread


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs POSIX FIFOs")
@pytest.mark.parametrize("compress", [False, True], ids=["plain", "gzip"])
def test_a_trajectory_read_from_a_pipe_loses_nothing(tmp_path: Path, compress: bool) -> None:
    """Was broken: the gzip probe read a buffer-full of the pipe, and the poses in it were lost.

    ``smartloc eval relations <(zcat intel-910-gmapping.tum.gz) intel-910.relations`` used 86
    of the 92 relations without a word (the first 8 KB of poses were gone).
    """
    text = "".join(_TUM.format(t=i) for i in range(400)).encode()
    (tmp_path / "ref.tum").write_bytes(text)
    feeder = _fifo_feeding(tmp_path / "pipe", gzip.compress(text) if compress else text)
    args = ["eval", "ate", str(tmp_path / "pipe"), str(tmp_path / "ref.tum"), "--format", "json"]
    result = CliRunner().invoke(main, args)
    feeder.join(timeout=10)
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["poses_used"] == 400


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs POSIX FIFOs")
def test_a_laser_log_from_a_pipe_is_refused_not_cut(tmp_path: Path) -> None:
    """Was broken: format detection read the pipe's start, so the log lost its first scans."""
    log = "".join(_FLASER.format(t=i) for i in range(100)).encode()  # fits a pipe buffer
    feeder = _fifo_feeding(tmp_path / "pipe", log)
    result = CliRunner().invoke(main, ["log", "info", str(tmp_path / "pipe")])
    reader = os.open(tmp_path / "pipe", os.O_RDONLY | os.O_NONBLOCK)  # lets the feeder finish
    feeder.join(timeout=5)
    os.close(reader)
    assert result.exit_code == 2
    assert "cannot be read from a pipe" in result.stderr
    assert "save it to a file first" in result.stderr
