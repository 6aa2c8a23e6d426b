"""The type stubs (rttf/__init__.pyi, rttf/_rttf.pyi) match the installed
package: mypy's stubtest compares every name and signature with the runtime."""

from __future__ import annotations

import subprocess
import sys

import pytest


def test_stubs_cover_the_whole_api_and_match_the_runtime():
    pytest.importorskip("mypy")
    r = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "rttf"], capture_output=True, text=True, cwd="/"
    )
    assert r.returncode == 0, r.stdout + r.stderr
