"""A third-party plugin that fails to import: where it failed and how to get out of it.

Found walking the plugin journey: a plugin module with a broken import stops every smartloc
command (``smartloc plugins`` too); the message named the module but neither the file and line
that failed nor what to do.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from smartloc.errors import PluginError
from smartloc.registry import build_registry


def _install(site: Path, module: str, source: str) -> Path:
    """A module and the dist-info an installer writes for its ``smartloc`` entry point."""
    site.mkdir(parents=True, exist_ok=True)
    path = site / f"{module}.py"
    path.write_text(source, encoding="utf-8")
    dist = site / "my_loc-0.0.1.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: my-loc\nVersion: 0.0.1\n")
    (dist / "entry_points.txt").write_text(f"[smartloc]\nmyloc = {module}\n")
    return path


@pytest.fixture
def site(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.syspath_prepend(str(tmp_path / "site"))
    return tmp_path / "site"


def test_missing_import_names_file_line_and_the_way_out(site: Path) -> None:
    module = "my_loc_missing_import"
    path = _install(site, module, '"""A plugin."""\n\nimport numpy\nimport not_a_module_xyz\n')
    try:
        with pytest.raises(PluginError) as info:
            build_registry()
    finally:
        sys.modules.pop(module, None)
    message = str(info.value)
    assert message.startswith(
        f"plugin 'myloc' (entry point '{module}' of distribution my-loc 0.0.1) failed to import"
        f" at {path}:4: ModuleNotFoundError: No module named 'not_a_module_xyz'"
    )
    assert message.endswith(
        "(hint: every smartloc command loads every installed plugin; fix that module, or"
        " pip uninstall my-loc)"
    )


def test_syntax_error_names_its_line(site: Path) -> None:
    module = "my_loc_syntax_error"
    path = _install(site, module, "def smartloc_localizers(:\n    return []\n")
    try:
        with pytest.raises(PluginError) as info:
            build_registry()
    finally:
        sys.modules.pop(module, None)
    assert f"failed to import at {path}:1: SyntaxError:" in str(info.value)
