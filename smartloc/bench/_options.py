"""Click options shared by the ``smartloc bench`` commands, defined once.

Each benchmark used to spell out its own ``--seed``, ``--repeat``, ``--pnml-dir``,
``--model`` and demo-seed options, and they drifted: ``--seed -1`` was a numpy traceback in
``bench engine`` and ``bench sim`` and a usage error in ``bench mcl``; ``--repeat 0`` a usage
error in some, a pydantic message in others. The decorators here give every benchmark the
same option with the same name, type, range and default rule; a benchmark passes only what
is its own (its default, its help sentence).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import click

__all__ = [
    "default_pnml_dir",
    "demo_seed_options",
    "mcc_models_option",
    "pnml_dir_option",
    "repeat_option",
    "seed_option",
]

F = TypeVar("F", bound=Callable[..., Any])


def default_pnml_dir() -> Path:
    """``../shared/data/pnml`` beside the checkout: the MCC models' folder by default."""
    return Path(__file__).resolve().parents[2].parent / "shared" / "data" / "pnml"


def seed_option(help: str | None = None) -> Callable[[F], F]:
    """``--seed N`` (stored as ``seed``): a non-negative integer, default 0.

    Args:
        help: What the seed draws, for the command's help (none: no sentence).

    Returns:
        The decorator.
    """
    return click.option(
        "--seed", type=click.IntRange(min=0), default=0, show_default=True, help=help
    )


def repeat_option(default: int, help: str | None = None) -> Callable[[F], F]:
    """``--repeat N`` (stored as ``repeat``): timed samples, at least 1.

    Args:
        default: The benchmark's own number of samples.
        help: What one sample is, for the command's help.

    Returns:
        The decorator.
    """
    return click.option(
        "--repeat", type=click.IntRange(min=1), default=default, show_default=True, help=help
    )


def pnml_dir_option(func: F) -> F:
    """``--pnml-dir DIR`` (stored as ``pnml_dir``): the folder of MCC models, ``None`` default.

    The benchmark resolves ``None`` to :func:`default_pnml_dir`.
    """
    return click.option(
        "--pnml-dir",
        type=click.Path(path_type=Path, file_okay=False),
        default=None,
        help="Folder of MCC models [default: ../shared/data/pnml beside the checkout].",
    )(func)


def mcc_models_option(default_note: str) -> Callable[[F], F]:
    """``--model NAME`` (repeatable, stored as ``models``): MCC models of ``--pnml-dir`` to time.

    Args:
        default_note: Which models are timed when none is given, for the help.

    Returns:
        The decorator.
    """
    return click.option(
        "--model",
        "models",
        multiple=True,
        help=f"Model to time (repeatable) [default: {default_note}].",
    )


def demo_seed_options(*, seeds_help: str, config_help: str, scenario_help: str) -> Callable[[F], F]:
    """``--seeds N --first S --config FILE --scenario FILE`` of the closed-loop demo benchmarks.

    Stored as ``seeds`` (at least 1, default 20), ``first`` (at least 0, default 1),
    ``config`` and ``scenario`` (files, default ``None``: the benchmark's bundled ones).

    Args:
        seeds_help: What one seed runs.
        config_help: Which robot config is the default.
        scenario_help: Which scenario is the default.

    Returns:
        The decorator adding the four options, in this order in the help.
    """
    options = (
        click.option("--seeds", type=click.IntRange(min=1), default=20, show_default=True,
                     help=seeds_help),
        click.option("--first", type=click.IntRange(min=0), default=1, show_default=True,
                     help="The first seed."),
        click.option("--config", type=click.Path(path_type=Path, dir_okay=False),
                     help=config_help),
        click.option("--scenario", type=click.Path(path_type=Path, dir_okay=False),
                     help=scenario_help),
    )  # fmt: skip

    def decorate(func: F) -> F:
        for option in reversed(options):  # click lists the last-applied decorator first
            func = option(func)
        return func

    return decorate
