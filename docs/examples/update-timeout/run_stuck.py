"""Run the stuck update on the shipped net and on the timeout net with ``update_timeout``.

    python docs/examples/update-timeout/run_stuck.py

Prints one letter a cycle for each config: ``u`` when the localizers were updated with the
scan, ``-`` when the update was skipped (docs/verification.md, "The update timeout").
"""

from __future__ import annotations

from pathlib import Path

from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config, open_source

HERE = Path(__file__).resolve().parent


def updates(config: Path) -> str:
    """One letter a cycle of the run of ``config``: ``u`` updated, ``-`` update skipped."""
    registry = build_registry()
    loaded = load_config(config, registry)
    runtime = Runtime(loaded, registry)
    records = runtime.run(open_source(loaded, runtime), keep_records=True).records
    return "".join("u" if r.updated else "-" for r in records)


def main() -> None:
    """Print the two runs one above the other."""
    for config, what in (
        ("shipped_net.robot.yaml", "smart_localization"),
        ("with_timeout.robot.yaml", "smart_localization_timeout + update_timeout (after_s: 5)"),
    ):
        print(f"{updates(HERE / config)}  {what}")


if __name__ == "__main__":
    main()
