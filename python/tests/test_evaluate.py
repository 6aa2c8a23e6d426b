"""rttf.read and rttf.evaluate against the CLI, key for key and value for value."""

from __future__ import annotations

import math
import os
import shutil

import numpy as np
import pytest

import rttf
from conftest import EXAMPLE_FILES, RECORDED_FILES, REPO, SHARED, cli_json, recorded

OPTION_SETS = [
    ({}, []),
    (
        {"clearances": (0.127, 0.2), "inflation": 0.025, "cfc": 180, "remove_bias": True},
        ["--clearance", "0.127m", "--clearance", "0.2m", "--inflation", "0.025s", "--cfc", "180", "--remove-bias"],
    ),
    ({"v0": 15.0, "fire_at": 0.01, "cfc": "iso:60"}, ["--v0", "15m/s", "--fire-at", "0.01s", "--cfc", "iso:60"]),
]


@pytest.mark.parametrize("rel", EXAMPLE_FILES)
@pytest.mark.parametrize("opts,flags", OPTION_SETS)
def test_to_dict_equals_the_cli_json_on_every_example(rel, opts, flags, monkeypatch):
    monkeypatch.chdir(REPO)
    ev = rttf.evaluate(rttf.read(rel), **opts)
    (line,) = cli_json("evaluate", "--format", "json", *flags, rel)
    assert ev.to_dict() == line
    assert ev.to_json() == ev._native.json


@pytest.mark.parametrize("rel", RECORDED_FILES)
def test_to_dict_equals_the_cli_json_on_every_real_test(rel, monkeypatch):
    recorded(rel)
    monkeypatch.chdir(SHARED)
    for opts, flags in OPTION_SETS:
        ev = rttf.evaluate(rttf.read(rel), **opts)
        (line,) = cli_json("evaluate", "--format", "json", *flags, rel, cwd=SHARED)
        assert ev.to_dict() == line, (rel, opts)


def test_attributes_are_the_dict_values():
    ev = rttf.evaluate(rttf.read(REPO / "examples/pulses/kelvin_35mph_c600mm_tm75ms.csv"), clearances=(0.127, 0.3))
    d = ev.to_dict()
    assert ev.delta_v_mps == d["delta_v_mps"]
    assert ev.clearances[1].rttf_s == d["clearances"][1]["rttf_s"]
    assert ev.clearances[0].closed_form.esw.t_clearance_s == d["clearances"][0]["closed_form"]["esw"]["t_clearance_s"]
    assert ev.faults.nan == 0
    with pytest.raises(AttributeError, match="no field"):
        ev.no_such_field
    # The file says v0 = 15.6464 m/s (35 mph).
    assert ev.v0_mps == pytest.approx(15.6464)
    assert ev.v0_source == "file"


def test_a_file_and_the_same_samples_as_arrays_give_the_same_evaluation():
    path = REPO / "examples/pulses/halfsine_48kmh_90ms_noise.csv"
    p = rttf.read(path)
    # The file's own columns, parsed by numpy (the CSV is time_s, accel_g).
    lines = [l for l in path.read_text().splitlines() if l and not l.startswith("#")]
    assert lines[0] == "time_s,accel_g"
    data = np.array([[float(x) for x in l.split(",")] for l in lines[1:]])
    t, g = data[:, 0], data[:, 1]
    q = rttf.Pulse.from_arrays(t, g, unit="g", v0=p.v0_mps)
    assert np.array_equal(q.accel_mps2, p.accel_mps2)
    assert np.array_equal(q.t, p.t)
    for opts, _ in OPTION_SETS:
        a, b = rttf.evaluate(p, **opts).to_dict(), rttf.evaluate(q, **opts).to_dict()
        for k in ("file", "channel"):
            a.pop(k), b.pop(k)
        assert a == b


def test_decel_positive_arrays_are_negated_to_j211():
    t = np.arange(1000) * 1e-4
    a = 20.0 * np.sin(np.pi * t / 0.1)
    p = rttf.Pulse.from_arrays(t, a, unit="g", sign="decel_positive")
    assert np.array_equal(p.accel_mps2, a * -9.80665)
    q = rttf.Pulse.from_arrays(t, -a * 9.80665, unit="m/s^2", channel="accel_g")
    assert rttf.evaluate(p).to_dict() == rttf.evaluate(q).to_dict()


def test_pulse_fields_of_a_real_test():
    p = rttf.read(recorded("nhtsa-10146-camry-2018-ncap/v10146.EV5"))
    assert p.sample_rate_hz == pytest.approx(10_000.0)
    assert p.t.dtype == np.float64 and p.accel_mps2.dtype == np.float64
    assert len(p.t) == len(p.accel_mps2) == len(p)
    # NFP -500 at 10 kHz: the first sample is at -0.05 s.
    assert p.t[0] == pytest.approx(-0.05)
    # 57.09 km/h from the header.
    assert p.v0_mps == pytest.approx(57.09 / 3.6, rel=1e-3)
    assert p.channel_place == rttf.evaluate(p).channel_place == "rear-seat-crossmember"
    assert p.vehicle == 1
    assert isinstance(p.meta, dict) and p.meta
    # A frontal deceleration is negative in SAE J211.
    assert p.accel_mps2.min() < -200.0


def test_trace_is_what_the_core_integrated():
    p = rttf.read(REPO / "examples/pulses/barrier_14mph_c10in_sine.csv")
    ev = rttf.evaluate(p)
    tr = ev.trace()
    assert set(tr) == {"t", "decel", "dv", "travel", "crush"}
    n = len(tr["t"])
    assert all(len(v) == n and v.dtype == np.float64 for v in tr.values())
    assert tr["t"][0] == pytest.approx(0.0, abs=1e-12)
    # The largest dv of the trace is the summary's (f32 core vs f64 summary).
    assert tr["dv"].max() == pytest.approx(ev.delta_v_mps, rel=1e-5)
    # The travel reaches the clearance at t_clearance: interpolate the trace.
    tc = ev.clearances[0].t_clearance_s
    assert np.interp(tc, tr["t"], tr["travel"]) == pytest.approx(0.127, rel=1e-3)
    # Sine pulse with v0 = 6.25856 m/s, c = 0.254 m: x = v0 t - s, so crush
    # at tm = c.
    assert np.nanmax(tr["crush"]) == pytest.approx(0.254, rel=1e-3)
    # The core's decel is the negated J211 sample.
    zero = int(np.argmin(np.abs(p.t)))
    assert tr["decel"][10] == pytest.approx(-p.accel_mps2[zero + 10], rel=1e-6)


@pytest.mark.parametrize("folder", ["examples/pulses/ev5/BARRIER14", "examples/pulses/isomme/BARRIER14"])
def test_zipped_tests_read_as_their_folders(folder, tmp_path, monkeypatch):
    import zipfile

    src = REPO / folder
    z = tmp_path / "BARRIER14.zip"
    with zipfile.ZipFile(z, "w") as f:
        for p in sorted(src.rglob("*")):
            if p.is_file():
                f.write(p, p.relative_to(src))
    a = rttf.evaluate(rttf.read(z)).to_dict()
    (line,) = cli_json("evaluate", "--format", "json", str(z))
    assert a == line
    b = rttf.evaluate(rttf.read(src)).to_dict()
    a.pop("file"), b.pop("file")
    assert a == b
