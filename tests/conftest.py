"""Shared fixtures: where the real data of ../shared/data lives, and skips when it is absent."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
SHARED_DATA = REPO.parent / "shared" / "data"


def shared_file(relative: str) -> Path:
    """Path of a file under ``../shared/data``; skip the test with a reason when it is absent."""
    path = SHARED_DATA / relative
    if not path.exists():
        pytest.skip(f"shared data file {relative} is absent (looked in {SHARED_DATA})")
    return path


@pytest.fixture
def shared_data() -> Path:
    """The ``../shared/data`` folder; skips the test when it is absent."""
    if not SHARED_DATA.is_dir():
        pytest.skip(f"shared data folder is absent (looked in {SHARED_DATA})")
    return SHARED_DATA


@pytest.fixture
def repo_root() -> Path:
    """The checkout's root folder."""
    return REPO


@pytest.fixture(scope="session", autouse=True)
def _session_cache_dir(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """Point ``SMARTLOC_CACHE_DIR`` at a temporary folder for the whole session.

    Caches (the LEM set cache) are then written only there and shared by all test modules
    (and by the xdist workers of one run: cache writes are atomic), never in the user's cache.
    """
    base = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        base = base.parent
    folder = base / "smartloc-cache"
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("SMARTLOC_CACHE_DIR", str(folder))
        yield folder
