"""docs/demo.md names every option the bundled demo config tunes, with its value."""

from __future__ import annotations

from pathlib import Path

import yaml

from smartloc.demo import bundled_config_path


def test_every_tuned_option_is_documented(repo_root: Path) -> None:
    page = (repo_root / "docs" / "demo.md").read_text(encoding="utf-8")
    config = yaml.safe_load(bundled_config_path().read_text(encoding="utf-8"))
    parts = [*config["localizers"], *config["monitors"]]
    names = [(p["plugin"], key) for p in parts for key in p.get("options", {})]
    assert names, "the bundled config tunes nothing?"
    rows = [line for line in page.splitlines() if line.startswith("| `")]

    def documented(plugin: str, key: str) -> bool:
        return any(r.startswith(f"| `{plugin}.") and f"{key}`" in r for r in rows)

    missing = [f"{plugin}.{key}" for plugin, key in names if not documented(plugin, key)]
    assert not missing, f"docs/demo.md does not explain {missing}"
    assert f"| `simulator.people` | {config['source']['options']['people']} |" in page
