"""Shared helpers of the rttf Python tests.

* `repo()`: the repository root.
* `recorded(name)`: the shared real crash tests beside the repository, or a
  skip with the reason where that folder is absent; a failure instead under
  RTTF_REQUIRE_SHARED_DATA (as the Rust tests' helper does).
* `cli_json(...)`: the JSON lines `rttf-sim` prints, from the binary named by
  RTTF_SIM (scripts/python.sh builds it and sets it).
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any, Dict, List

import pytest

REPO = Path(__file__).resolve().parents[2]
SHARED = REPO.parent / "shared" / "data" / "recorded"
EXAMPLES = REPO / "examples" / "pulses"
FIXTURES = REPO / "host-sim" / "tests" / "fixtures"


def recorded(name: str) -> Path:
    """The shared recorded test `name`, or skip (fail under RTTF_REQUIRE_SHARED_DATA)."""
    path = SHARED / name
    if (SHARED / "nhtsa-10146-camry-2018-ncap" / "v10146.EV5").exists() and path.exists():
        return path
    if os.environ.get("RTTF_REQUIRE_SHARED_DATA"):
        pytest.fail(f"{path} is absent, and RTTF_REQUIRE_SHARED_DATA is set")
    pytest.skip(f"{path} is absent (the shared data folder is not beside the repository)")


def rttf_sim() -> str:
    exe = os.environ.get("RTTF_SIM")
    if not exe:
        default = REPO / "target" / "debug" / "rttf-sim"
        if default.exists():
            return str(default)
        pytest.fail("RTTF_SIM is not set (scripts/python.sh builds rttf-sim and sets it)")
    return exe


def cli(*args: str, cwd: Path = REPO, ok_codes=(0,)) -> subprocess.CompletedProcess:
    r = subprocess.run([rttf_sim(), *args], cwd=cwd, capture_output=True, text=True)
    assert r.returncode in ok_codes, f"rttf-sim {' '.join(args)}: exit {r.returncode}\n{r.stderr}"
    return r


def cli_json(*args: str, cwd: Path = REPO, ok_codes=(0,)) -> List[Dict[str, Any]]:
    """The JSON lines of `rttf-sim ARGS` (run in `cwd`)."""
    r = cli(*args, cwd=cwd, ok_codes=ok_codes)
    return [json.loads(line) for line in r.stdout.splitlines() if line.strip()]


# Every example and format the repository ships: (path relative to the repo, channel).
EXAMPLE_FILES = [
    "examples/pulses/barrier_14mph_c10in_sine.csv",
    "examples/pulses/halfsine_48kmh_90ms_noise.csv",
    "examples/pulses/kelvin_35mph_c600mm_tm75ms.csv",
    "examples/pulses/truck_35mph_c23in_tm75ms_tesw.csv",
    "examples/pulses/ev5/BARRIER14/BARRIER14.EV5",
    "examples/pulses/ev5/BARRIER14",
    "examples/pulses/isomme/BARRIER14",
    "examples/pulses/isomme/BARRIER14/BARRIER14.mme",
    "host-sim/tests/fixtures/csv/halfsine_2khz.csv",
    "host-sim/tests/fixtures/csv/semicolon_ms.csv",
    "host-sim/tests/fixtures/csv/tab_decel.tsv",
    "host-sim/tests/fixtures/ev5/01234/01234.EV5",
    "host-sim/tests/fixtures/isomme/T001",
]

# The shared real tests: (folder or file under shared/data/recorded).
RECORDED_FILES = [
    "nhtsa-10146-camry-2018-ncap/v10146.EV5",
    "nhtsa-10146-camry-2018-ncap",
    "nhtsa-2320-neon-1996-ncap/v02320tsv.078",
    "iihs_CEP1705_2017_honda_accord_small_overlap_passenger_ACXD.csv",
]
