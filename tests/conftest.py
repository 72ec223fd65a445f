"""Shared fixtures: the repository root and the shipped config folder; the synthetic MIT push files
(tests/data/mcube_files.py) importable from every test folder."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"
sys.path.insert(0, str(ROOT / "tests" / "data"))


@pytest.fixture
def configs() -> Path:
    return CONFIGS
