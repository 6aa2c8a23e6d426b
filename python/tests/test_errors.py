"""Exceptions: InputError on the repository's bad-input fixtures, ConfigError
for bad options, ValueError naming the index for bad arrays."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

import rttf
from conftest import FIXTURES, REPO, rttf_sim

# (file, line, message fragment): the table of host-sim/tests/input_errors.rs.
CSV_BAD = [
    ("empty.csv", None, "file is empty"),
    ("comments_only.csv", None, "no header row"),
    ("header_only.csv", 2, "header but no samples"),
    ("one_sample.csv", 2, "only one sample"),
    ("unknown_unit.csv", 1, 'column accel_furlongs: unknown unit "furlongs"'),
    ("missing_unit.csv", 1, "column accel: no unit"),
    ("no_time.csv", 1, "no time column"),
    ("no_header.csv", 1, "is data, not a header"),
    ("text_in_number.csv", 5, 'column accel_g: "abc" is not a number'),
    ("nan.csv", 3, 'column accel_g: "NaN" is not a finite number'),
    ("inf.csv", 4, 'column accel_g: "inf" is not a finite number'),
    ("nonmonotonic.csv", 4, "time 0.001 s is before the previous sample's 0.002 s"),
    ("duplicate.csv", 4, "duplicate time 0.001 s"),
    ("nonuniform.csv", 5, "non-uniform time step"),
    ("wrong_fields.csv", 3, "3 fields, but the header has 2"),
    ("bad_v0.csv", 1, 'v0_mps: "fast": not a number'),
]


@pytest.mark.parametrize("name,line,fragment", CSV_BAD)
def test_input_error_has_path_line_and_the_cli_message(name, line, fragment, monkeypatch):
    monkeypatch.chdir(REPO)
    rel = f"host-sim/tests/fixtures/csv/bad/{name}"
    with pytest.raises(rttf.InputError) as info:
        rttf.read(rel)
    e = info.value
    assert e.path == rel
    assert e.line == line
    assert fragment in str(e)
    # The same message as the CLI (which prefixes its name).
    r = subprocess.run([rttf_sim(), "evaluate", rel], cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 2
    assert f"rttf-sim: {e}" in r.stderr.splitlines()


def test_missing_file_and_unknown_channel():
    with pytest.raises(rttf.InputError) as info:
        rttf.read("no/such/file.csv")
    assert info.value.path == "no/such/file.csv" and info.value.line is None
    with pytest.raises(rttf.InputError, match="accel_furlong|no column|channel"):
        rttf.read(FIXTURES / "csv/halfsine_2khz.csv", channel="nope")


@pytest.mark.parametrize(
    "opts,fragment",
    [
        ({"clearances": ()}, "clearances: 1 to 8"),
        ({"clearances": [0.1] * 9}, "clearances: 1 to 8"),
        ({"clearances": (-0.1,)}, "clearance"),
        ({"inflation": 2.0}, "inflation"),
        ({"cfc": "cfc77x"}, "CFC"),
        ({"v0": -3.0}, "v0"),
        ({"fire_at": float("nan")}, "fire_at"),
    ],
)
def test_bad_options_are_config_errors(opts, fragment):
    p = rttf.read(REPO / "examples/pulses/barrier_14mph_c10in_sine.csv")
    with pytest.raises(rttf.ConfigError, match=fragment):
        rttf.evaluate(p, **opts)


def test_config_error_is_a_value_error():
    assert issubclass(rttf.ConfigError, ValueError)
    assert not issubclass(rttf.InputError, ValueError)


T = np.arange(100) * 1e-4
A = np.full(100, -10.0)


@pytest.mark.parametrize(
    "t,a,fragment",
    [
        (np.where(np.arange(100) == 37, np.nan, T), A, "index 37"),
        (np.where(np.arange(100) == 50, T[49], T), A, "index 50"),
        (np.concatenate([T[:60], T[60:] + 5e-5]), A, "index 60"),
        (T, np.where(np.arange(100) == 12, np.inf, A), "index 12"),
        (T, A[:99], "100 times but 99 accelerations"),
        (T[:1], A[:1], "at least two"),
        (T.reshape(10, 10), A, "t: a 1-D array is needed, not one of shape (10, 10)"),
        (T, np.array(["x"] * 100), "accel: dtype <U1 is not a real number type"),
        (T, A.astype(complex), "accel: dtype complex128"),
    ],
)
def test_bad_arrays_are_value_errors_naming_the_index(t, a, fragment):
    with pytest.raises(ValueError) as info:
        rttf.Pulse.from_arrays(t, a)
    assert fragment in str(info.value)
    assert not isinstance(info.value, rttf.ConfigError)


def test_bad_unit_or_sign_is_a_config_error():
    with pytest.raises(rttf.ConfigError, match="unit"):
        rttf.Pulse.from_arrays(T, A, unit="furlongs")
    with pytest.raises(rttf.ConfigError, match="sign"):
        rttf.Pulse.from_arrays(T, A, sign="up")


def test_integer_and_float32_arrays_are_taken():
    p = rttf.Pulse.from_arrays(np.arange(100) * 1e-4, np.full(100, -10, dtype=np.int32))
    q = rttf.Pulse.from_arrays(list(np.arange(100) * 1e-4), np.full(100, -10.0, dtype=np.float32))
    assert np.array_equal(p.accel_mps2, q.accel_mps2)


def test_a_record_without_time_zero_is_an_input_error():
    t = 0.01 + np.arange(100) * 1e-4
    p = rttf.Pulse.from_arrays(t, np.full(100, -5.0))
    with pytest.raises(rttf.InputError, match="no sample at time zero") as info:
        rttf.evaluate(p)
    assert info.value.path == "<arrays>"


def test_a_rust_panic_is_a_python_exception_not_an_abort():
    # In a child interpreter: an abort there fails this test, not the suite.
    code = (
        "import rttf\n"
        "try:\n"
        "    rttf._rttf._panic_for_test()\n"
        "except BaseException as e:\n"
        "    print(type(e).__name__, e)\n"
        "print('alive')\n"
    )
    import sys

    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == [
        "PanicException a Rust panic, raised on purpose by the package's tests",
        "alive",
    ]
