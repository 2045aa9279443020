"""Shared test fixtures."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _real_data_dir() -> Path:
    env = os.environ.get("DIHW_REAL_DATA")
    return Path(env) if env else ROOT.parent / "shared" / "data" / "real"


@pytest.fixture(scope="session")
def repo_root() -> Path:
    """The repository root (where pyproject.toml is)."""
    return ROOT


@pytest.fixture(scope="session")
def real_data() -> Path:
    """Folder of real measured data (../shared/data/real); skips when absent."""
    path = _real_data_dir()
    if not path.is_dir():
        pytest.skip(f"real measured data not found at {path} (set DIHW_REAL_DATA to its folder)")
    return path
