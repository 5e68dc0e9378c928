"""Every ``smartloc`` command shown in README.md and the docs pages exists and runs.

Two checks over the pages listed in ``docs/index.md`` (and the README):

1. *Static, every command* (fenced blocks and inline code): the subcommand path resolves to a
   real command and every ``--option`` written exists on it. Slow commands (benchmarks, the
   demo, full replays and map builds) are checked this way only.
2. *Run, the fast ones* (fenced blocks): each command runs in a sandbox copy of the checkout
   (``nets/``, ``configs/``, ``docs/``, ``tests/net/golden/``; ``../shared`` linked when it is
   there), page by page in the order shown, so a command may use what an earlier one wrote.
   It must exit with the status the page implies (0, or the documented 1/2 of a failing
   example), without a traceback, and when the page shows its output every shown line (``...``
   elides lines, timings are not compared) must be printed.
"""

from __future__ import annotations

import glob
import json
import os
import re
import shlex
import shutil
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import click
import pytest
from click.testing import CliRunner

from smartloc.cli import main
from tests.conftest import REPO, SHARED_DATA

pytestmark = pytest.mark.doc_commands


def _pages() -> list[Path]:
    index = (REPO / "docs" / "index.md").read_text(encoding="utf-8")
    names = dict.fromkeys(re.findall(r"\]\(([\w.-]+\.md)\)", index))
    return [REPO / "README.md", REPO / "docs" / "index.md", *(REPO / "docs" / n for n in names)]


@dataclass(frozen=True)
class DocCommand:
    """One command shown on a page.

    Attributes:
        page: The page's file name.
        line: 1-based line of the command on the page.
        text: The command line, continuation lines joined, prompt removed.
        fenced: True for a command in a code block, False for inline code.
        shown: The output lines the page prints after it (console blocks), else empty.
    """

    page: str
    line: int
    text: str
    fenced: bool
    shown: tuple[str, ...] = ()

    @property
    def id(self) -> str:
        """``page:line``, the pytest id."""
        return f"{self.page}:{self.line}"


_FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)


def _fenced(page: Path) -> Iterator[DocCommand]:
    text = page.read_text(encoding="utf-8")
    for match in _FENCE.finditer(text):
        lang, body = match.group(1), match.group(2)
        if lang not in ("", "console", "bash", "sh", "shell"):
            continue
        first = text[: match.start()].count("\n") + 2
        lines = body.splitlines()
        i = 0
        while i < len(lines):
            line_no, raw = first + i, lines[i].strip()
            prompt = raw.startswith("$ ")
            command = raw.removeprefix("$ ")
            while command.endswith("\\") and i + 1 < len(lines):
                i += 1
                command = command[:-1].rstrip() + " " + lines[i].strip()
            i += 1
            if not (prompt or command.startswith("smartloc ")):
                continue
            shown: list[str] = []
            if lang == "console" or prompt:
                while i < len(lines) and not lines[i].startswith("$ "):
                    if lines[i].startswith("smartloc ") and not prompt:
                        break
                    shown.append(lines[i])
                    i += 1
            yield DocCommand(page.name, line_no, command, True, tuple(shown))


def _inline(page: Path) -> Iterator[DocCommand]:
    text = _FENCE.sub(lambda m: "\n" * m.group(0).count("\n"), page.read_text(encoding="utf-8"))
    for match in re.finditer(r"`(smartloc [^`]+)`", text):
        line_no = text[: match.start()].count("\n") + 1
        yield DocCommand(page.name, line_no, " ".join(match.group(1).split()), False)


def _all_commands() -> list[DocCommand]:
    return [c for page in _pages() for c in (*_fenced(page), *_inline(page))]


COMMANDS = _all_commands()


# ---------------------------------------------------------------------------------- static


def _resolve(words: list[str]) -> tuple[list[click.Command], list[str]]:
    """The commands named by the leading words (alternatives ``a|b`` and ``a / b`` each)."""
    ctx = click.Context(main, info_name="smartloc")
    current: list[click.Command] = [main]
    rest = words
    while rest and all(isinstance(c, click.Group) for c in current):
        names = [n for n in re.split(r"[|/]", rest[0]) if n]
        if not names or not all(re.fullmatch(r"[a-z][a-z0-9-]*", n) for n in names):
            break
        found: list[click.Command] = []
        for group in current:
            assert isinstance(group, click.Group)
            for name in names:
                sub = group.get_command(ctx, name)
                assert sub is not None, f"`{' '.join(words)}`: there is no command {name!r}"
                found.append(sub)
        current, rest = found, rest[1:]
        if rest and rest[0] == "/":  # "net check / show / render"
            rest = [w for w in rest if w != "/"]
    return current, rest


def _options(command: click.Command) -> set[str]:
    opts = {"--help", "-h"}
    for param in command.params:
        opts.update(getattr(param, "opts", []))
        opts.update(getattr(param, "secondary_opts", []))
    return opts


def _words(text: str) -> list[str]:
    text = text.split(" #", 1)[0]
    try:
        words = shlex.split(text)
    except ValueError:
        words = text.split()
    return [w.strip("[]") for w in words]


@pytest.mark.parametrize("command", COMMANDS, ids=[c.id for c in COMMANDS])
def test_the_command_and_its_options_exist(command: DocCommand) -> None:
    words = _words(command.text)
    if words[0] == "cd":
        return
    assert words[0] == "smartloc"
    resolved, rest = _resolve(words[1:])
    # A group followed by a placeholder ("smartloc bench NAME --format json"): any subcommand.
    ctx = click.Context(main, info_name="smartloc")
    leaves = [
        sub
        for cmd in resolved
        for sub in (
            [cmd.get_command(ctx, n) for n in cmd.list_commands(ctx)]
            if isinstance(cmd, click.Group)
            else [cmd]
        )
        if sub is not None
    ]
    known = set().union(*(_options(c) for c in leaves))
    for word in rest:
        if word in {">", "|", "&&"}:
            break
        for option in re.findall(r"(?:^|/)(--[a-z][a-z0-9-]*)", word):
            names = ", ".join(c.name or "" for c in resolved)
            assert option in known, (
                f"{command.id}: `{command.text}`: {names} has no option {option}"
                f" (it has: {', '.join(sorted(o for o in known if o.startswith('--')))})"
            )


_REPO_PATH = re.compile(r"^(nets|configs|docs|tests|\.\./shared)/[\w./*-]+$")


@pytest.mark.parametrize("command", COMMANDS, ids=[c.id for c in COMMANDS])
def test_the_repository_paths_a_command_names_exist(command: DocCommand) -> None:
    """``nets/...``, ``configs/...``, ``docs/...``, ``tests/...`` and ``../shared/...`` exist."""
    for word in _words(command.text):
        for token in re.split(r"[=,]", word):
            if not _REPO_PATH.match(token) or re.search(r"[A-Z]{3,}", token):
                continue  # not a repository path, or a placeholder (docs/images/world_WORLD.png)
            if token.startswith("../shared/") and not SHARED_DATA.is_dir():
                continue
            path = REPO.parent / token[3:] if token.startswith("../") else REPO / token
            found = glob.glob(str(path)) if "*" in token else path.exists()
            assert found, f"{command.id}: `{command.text}` names {token}, which does not exist"


# ------------------------------------------------------------------------------------- run

#: Fenced commands not run, each with why (the static check still covers them). Keys are
#: the command text as the page writes it, or a leading part of it.
NOT_RUN: dict[str, str] = {
    "smartloc bench": "a benchmark (minutes; its options are checked statically)",
    "smartloc demo": "the closed-loop demo (tested in tests/demo)",
    "smartloc replay ../shared": "a replay of a real log (tests/cli/test_replay_cmd.py)",
    "smartloc replay intel.bag": "needs the bag written above",
    "smartloc replay LOG": "a synopsis",
    "smartloc map build ../shared/data/laser/intel-910-raw.clf.gz": "maps all 910 Intel scans",
    "smartloc map build ../shared/data/laser/cmu-wean": "maps a whole Wean log",
    "smartloc map overlay runs/wean/map.yaml": "needs the Wean map built above",
    "smartloc eval relations runs/intel-map/trajectory.tum": "needs the Intel map built above",
    "smartloc lem ": "LEM sets (tests/cli/test_lem_cmds.py)",
    "smartloc verify nets/lem_then_mcl.yaml": "the LEM net, verified in tests/net",
    "smartloc sim exhibition_hall --steps 3000": "3000 simulated frames",
    "smartloc world render exhibition_hall -o run.png --trajectory hall_run/truth.tum": (
        "needs the 3000-frame run above"
    ),
    "smartloc world render exhibition_hall -o crowd.png --at 90": "simulates 90 s for a snapshot",
    "smartloc sim office_floor --steps 2000": "2000 simulated frames",
    "smartloc sim corridor --options my_sim.yaml": "my_sim.yaml is the page's own example",
    "smartloc world check two_rooms.yaml": "two_rooms.yaml is the page's own example",
    "smartloc net convert broken.pnml": "broken.pnml is described, not shipped",
    "smartloc run example.robot.yaml": "needs `pip install` of the example plugin",
    "smartloc log to-rosbag": "writes a ROS bag of the whole Intel log",
    "smartloc log info intel.bag": "needs the bag written above",
    "smartloc analyze NET": "a synopsis",
    "smartloc conform runs/edited/run.jsonl": "the page's hand-edited copy of a record",
}

#: Exit status of the documented failing examples (every other command must exit 0).
EXPECTED_STATUS: dict[str, int] = {
    "smartloc net check nets/smart_localization.yaml tests/net/golden/zero_weight.yaml": 2,
    "smartloc net check tests/net/golden/zero_weight.yaml --format json": 2,
    "smartloc net check tests/net/golden/several_errors.yaml": 2,
    "smartloc verify docs/examples/broken_crowd_net.yaml -p move_back_only_when_crowded": 1,
    "smartloc verify docs/examples/broken_crowd_net.yaml": 1,
    "smartloc verify docs/examples/livelock_net.yaml": 1,
    'smartloc net run nets/smart_localization.yaml --events "LocSuc,NotObstacles"': 2,
    'smartloc verify nets/smart_localization.yaml -p "AG (P13 -> AX[LocSuc] P9)"': 2,
    "smartloc verify nets/smart_localization.yaml -p locsucc_gives_absolute_in_one_cycle"
    ' --cycle "LocSucc|NotLocSucc,Obstacles|NotObstacles"'
    ' --cycle "LocSucc|NotLocSucc,Obstacles|NotObstacles,MonitorFault"': 1,
    "smartloc eval ate missing.tum missing.tum --format json": 2,
    "smartloc replay run.log --max-scans -1 --format json": 2,
}

#: Output lines that change from run to run (timings) are not compared.
_VOLATILE = re.compile(r"\d\s*(s|ms|µs)\b|seconds|cycles of .* in ")


_PAIR = r'"(\w+)": (true|false|null|-?\d+(?:\.\d+)?|"[^"]*")'


def _json_pairs(stdout: str) -> set[tuple[str, object]] | None:
    """Every ``(key, scalar value)`` anywhere in a JSON answer, or None when it is not JSON."""
    try:
        data = json.loads(stdout)
    except ValueError:
        return None
    pairs: set[tuple[str, object]] = set()
    stack = [data]
    while stack:
        item = stack.pop()
        if isinstance(item, dict):
            for key, value in item.items():
                if isinstance(value, dict | list):
                    stack.append(value)
                else:
                    pairs.add((key, value))
        elif isinstance(item, list):
            stack.extend(item)
    return pairs


def _printed(shown: str, printed: str) -> bool:
    """Whether a line the page shows was printed; `` ... `` inside it elides words."""
    parts = [re.escape(p) for p in shown.split(" ... ")]
    return re.search(r" .*? ".join(parts), printed) is not None


def _why_not_run(command: DocCommand) -> str | None:
    for prefix, why in NOT_RUN.items():
        if command.text.startswith(prefix):
            return why
    return None


def _sandbox(root: Path) -> Path:
    checkout = root / "checkout"
    checkout.mkdir()
    for folder in ("nets", "configs", "docs"):
        shutil.copytree(REPO / folder, checkout / folder, ignore=shutil.ignore_patterns("build"))
    shutil.copytree(REPO / "tests" / "net" / "golden", checkout / "tests" / "net" / "golden")
    if SHARED_DATA.is_dir():
        (root / "shared").mkdir()
        (root / "shared" / "data").symlink_to(SHARED_DATA)
    return checkout


def _argv(text: str, cwd: Path) -> tuple[list[str], Path | None]:
    """The arguments after ``smartloc`` (globs expanded) and a ``> FILE`` redirect, if any."""
    words = shlex.split(text, comments=True)
    redirect = None
    if ">" in words:
        at = words.index(">")
        redirect, words = cwd / words[at + 1], words[:at]
    argv: list[str] = []
    for word in words[1:]:
        matches = sorted(glob.glob(word, root_dir=cwd)) if any(c in word for c in "*?") else []
        argv.extend(matches or [word])
    return argv, redirect


def _run_groups() -> list[tuple[str, list[DocCommand]]]:
    groups: dict[str, list[DocCommand]] = {}
    for command in COMMANDS:
        if command.fenced:
            groups.setdefault(command.page, []).append(command)
    return list(groups.items())


RUN_GROUPS = _run_groups()


@pytest.mark.parametrize(("page", "commands"), RUN_GROUPS, ids=[p for p, _ in RUN_GROUPS])
def test_the_fast_commands_of_the_page_run(
    page: str, commands: list[DocCommand], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    cwd = _sandbox(tmp_path)
    monkeypatch.chdir(cwd)
    ran, skipped = 0, []
    for command in commands:
        if command.text.startswith("cd "):
            cwd = cwd / command.text[3:].strip()
            if not cwd.is_dir():
                skipped.append(f"{command.id} (folder not in the sandbox)")
                cwd = Path.cwd()
            monkeypatch.chdir(cwd)
            continue
        why = _why_not_run(command)
        if why is None and "../shared" in command.text and not SHARED_DATA.is_dir():
            why = f"../shared/data is absent (looked in {SHARED_DATA})"
        if why is not None:
            skipped.append(f"{command.id}: {why}")
            continue
        argv, redirect = _argv(command.text, cwd)
        result = CliRunner(env={"COLUMNS": "200"}).invoke(main, argv, prog_name="smartloc")
        where = f"{command.id}: `{command.text}`"
        assert result.exception is None or isinstance(result.exception, SystemExit), (
            f"{where}: traceback {result.exception!r}"
        )
        expected = EXPECTED_STATUS.get(command.text, 0)
        assert result.exit_code == expected, f"{where}: exit {result.exit_code}\n{result.output}"
        printed = result.stdout + result.stderr
        if redirect is not None:
            redirect.write_text(result.stdout, encoding="utf-8")
        pairs = _json_pairs(result.stdout)
        if pairs is not None:  # JSON: every "key": scalar the page shows is in the answer
            shown_pairs = re.findall(_PAIR, "\n".join(command.shown))
            for key, value in shown_pairs:
                assert (key, json.loads(value)) in pairs, f"{where}: no {key}: {value} in its JSON"
        else:
            for line in command.shown:
                if line.strip() in ("", "...") or _VOLATILE.search(line):
                    continue
                assert _printed(line.strip(), printed), (
                    f"{where}: the page shows\n{line}\nit printed\n{printed}"
                )
        ran += 1
    if not ran:
        pytest.skip("no fast command on this page: " + "; ".join(skipped))


def test_every_not_run_entry_is_still_on_a_page() -> None:
    """An entry of NOT_RUN or EXPECTED_STATUS that no page shows any more is removed."""
    fenced = [c.text for c in COMMANDS if c.fenced]
    for prefix in NOT_RUN:
        assert any(t.startswith(prefix) for t in fenced), f"NOT_RUN entry {prefix!r} is unused"
    for text in EXPECTED_STATUS:
        assert text in fenced, f"EXPECTED_STATUS entry {text!r} is on no page"


def test_the_pages_show_commands() -> None:
    """The extraction finds the commands (guards against a regex that silently finds none)."""
    assert len([c for c in COMMANDS if c.fenced]) >= 60
    assert len([c for c in COMMANDS if not c.fenced]) >= 100
    assert os.path.basename(_pages()[0]) == "README.md"
