"""The shared bench options (smartloc/bench/_options.py): one definition in every benchmark."""

from __future__ import annotations

import importlib
from pathlib import Path

import click
import pytest
from click.testing import CliRunner

from smartloc.bench._options import (
    demo_seed_options,
    mcc_models_option,
    pnml_dir_option,
    repeat_option,
    seed_option,
)
from smartloc.cli import main
from smartloc.cli.bench_cmds import BENCHMARKS


def _commands() -> dict[str, click.Command]:
    out = {}
    for name, ref in BENCHMARKS.items():
        module, attr = ref.split(":")
        out[name] = getattr(importlib.import_module(module), attr)
    return out


def _option(command: click.Command, flag: str) -> click.Option | None:
    for param in command.params:
        if isinstance(param, click.Option) and flag in param.opts:
            return param
    return None


def _shape(option: click.Option) -> dict[str, object]:
    info = option.to_info_dict()
    return {k: info[k] for k in ("name", "opts", "type", "multiple", "required")}


def test_every_seed_and_repeat_option_is_the_shared_one() -> None:
    seeds = repeats = 0
    for name, command in _commands().items():
        seed = _option(command, "--seed")
        if seed is not None:
            seeds += 1
            assert isinstance(seed.type, click.IntRange), name
            assert (seed.type.min, seed.type.max, seed.default) == (0, None, 0), name
        repeat = _option(command, "--repeat")
        if repeat is not None and name != "cycle":  # cycle's Hough samples: at least 5
            repeats += 1
            assert isinstance(repeat.type, click.IntRange) and repeat.type.min == 1, name
    assert seeds >= 7 and repeats >= 6


def test_the_mcc_and_demo_options_are_spelled_once() -> None:
    commands = _commands()
    dirs = [_option(commands[n], "--pnml-dir") for n in ("pnml", "reach", "verify")]
    assert all(d is not None for d in dirs)
    assert len({repr(_shape(d)) + str(d.help) for d in dirs if d is not None}) == 1
    for flag in ("--seeds", "--first", "--config", "--scenario"):
        pair = [_option(commands[n], flag) for n in ("demo", "lem-demo")]
        assert pair[0] is not None and pair[1] is not None
        assert _shape(pair[0]) == _shape(pair[1]), flag


@pytest.mark.parametrize("bench", ["engine", "sim", "lem", "raycast"])
def test_a_negative_seed_is_a_usage_error_not_a_traceback(bench: str) -> None:
    res = CliRunner().invoke(main, ["bench", bench, "--seed", "-1"])
    assert res.exit_code == 2
    assert "--seed" in res.output and "x>=0" in res.output
    assert res.exception is None or isinstance(res.exception, SystemExit)


def test_the_decorators_build_the_options_they_say() -> None:
    @click.command()
    @demo_seed_options(seeds_help="S.", config_help="C.", scenario_help="Sc.")
    @pnml_dir_option
    @mcc_models_option("all")
    @repeat_option(4, "R.")
    @seed_option("Seed.")
    def probe(**kwargs: object) -> None:
        click.echo(repr(sorted(kwargs.items())))

    flags = [p.opts[0] for p in probe.params]
    assert flags == [
        *("--seeds", "--first", "--config", "--scenario"),
        *("--pnml-dir", "--model", "--repeat", "--seed"),
    ]
    res = CliRunner().invoke(probe, [])
    assert res.exit_code == 0
    assert res.output.strip() == repr(
        sorted(
            {
                "seeds": 20,
                "first": 1,
                "config": None,
                "scenario": None,
                "pnml_dir": None,
                "models": (),
                "repeat": 4,
                "seed": 0,
            }.items()
        )
    )
    res = CliRunner().invoke(probe, ["--model", "a", "--model", "b", "--pnml-dir", "."])
    assert "('models', ('a', 'b'))" in res.output and f"('pnml_dir', {Path('.')!r})" in res.output
    assert CliRunner().invoke(probe, ["--repeat", "0"]).exit_code == 2
