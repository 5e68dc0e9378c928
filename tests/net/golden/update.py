"""Regenerate ``tests/net/golden/*.expected`` from the current messages.

Run from the checkout: ``.venv/bin/python -m tests.net.golden.update`` (add file stems to
refresh only those). Review ``git diff tests/net/golden`` before committing: every change of a
message must be deliberate. The tests never rewrite these files themselves.
"""

from __future__ import annotations

import sys
from pathlib import Path

from smartloc.errors import NetFileError
from smartloc.net.yaml_io import parse_net_yaml

GOLDEN = Path(__file__).resolve().parent


def render(path: Path) -> str:
    """The messages reading ``path`` gives, one per line (``valid`` when there is none)."""
    text = path.read_bytes().decode("utf-8")
    try:
        parse_net_yaml(text, path.name)
    except NetFileError as exc:
        return "\n".join(d.format() for d in exc.diagnostics) + "\n"
    return "valid\n"


def broken_cases() -> list[Path]:
    """The broken nets (every ``*.yaml`` but ``valid_*.yaml``)."""
    return sorted(p for p in GOLDEN.glob("*.yaml") if not p.name.startswith("valid_"))


def main(argv: list[str]) -> int:
    """Rewrite the expected files (all, or those named by stem)."""
    for path in broken_cases():
        if argv and path.stem not in argv:
            continue
        path.with_suffix(".expected").write_text(render(path), encoding="utf-8")
        sys.stdout.write(f"wrote {path.with_suffix('.expected').name}\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
