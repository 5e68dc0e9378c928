"""Run the stuck update on the shipped net and on the example net with ``update_timeout``.

    python docs/examples/update-timeout/run_stuck.py

Prints one letter a cycle for each config: ``u`` when the localizers were updated with the
scan, ``-`` when the update was skipped (docs/verification.md, "Example: a timeout out of a
skipped update"). The ``update_timeout`` monitor of this folder is registered from Python
(it is not installed with smartloc).
"""

from __future__ import annotations

import sys
from pathlib import Path

from smartloc.registry import build_registry
from smartloc.runtime import Runtime, load_config, open_source

HERE = Path(__file__).resolve().parent


def updates(config: Path) -> str:
    """One letter a cycle of the run of ``config``: ``u`` updated, ``-`` update skipped."""
    sys.path.insert(0, str(HERE))
    try:
        import update_timeout_monitor
    finally:
        sys.path.remove(str(HERE))
    registry = build_registry(extra=[("update_timeout", update_timeout_monitor)])
    loaded = load_config(config, registry)
    runtime = Runtime(loaded, registry)
    records = runtime.run(open_source(loaded, runtime), keep_records=True).records
    return "".join("u" if r.updated else "-" for r in records)


def main() -> None:
    """Print the two runs side by side."""
    for config, what in (
        ("shipped_net.robot.yaml", "shipped net"),
        ("with_timeout.robot.yaml", "example net + update_timeout (after_s: 5)"),
    ):
        print(f"{updates(HERE / config)}  {what}")


if __name__ == "__main__":
    main()
