"""The example runs on the shared Camry and writes its plot."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO, recorded


def test_camry_example(tmp_path):
    path = recorded("nhtsa-10146-camry-2018-ncap/v10146.EV5")
    pytest.importorskip("matplotlib")
    out = tmp_path / "camry.png"
    r = subprocess.run(
        [sys.executable, str(REPO / "python/examples/camry.py"), str(path), "--out", str(out)],
        capture_output=True, text=True,
    )
    assert r.returncode == 0, r.stderr
    assert "RTTF" in r.stdout and out.stat().st_size > 10_000
