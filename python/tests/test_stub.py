"""The type stubs (rttf/__init__.pyi, rttf/_rttf.pyi) match the installed
package: mypy's stubtest compares every name and signature with the runtime."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest


def test_stubs_cover_the_whole_api_and_match_the_runtime():
    pytest.importorskip("mypy")
    # The allowlist names typing's imports, which older interpreters (3.9)
    # do not make classes (the file says why); unused on newer ones.
    allowlist = Path(__file__).with_name("stubtest-allowlist.txt")
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "mypy.stubtest",
            "rttf",
            "--allowlist",
            str(allowlist),
            "--ignore-unused-allowlist",
        ],
        capture_output=True,
        text=True,
        cwd="/",
    )
    assert r.returncode == 0, r.stdout + r.stderr
