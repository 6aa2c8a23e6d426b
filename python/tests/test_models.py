"""rttf.models against the closed forms and the CLI."""

from __future__ import annotations

import numpy as np
import pytest

import rttf
from conftest import cli, cli_json


def test_kelvin_from_its_barrier_test_has_that_crush_and_tm():
    # 35 mph, c = 0.6 m at tm = 75 ms: the evaluation finds them back.
    p = rttf.models.kelvin(15.6464, crush=0.6, tm=0.075)
    assert p.v0_mps == 15.6464
    assert p.t[0] == 0.0 and p.sample_rate_hz == pytest.approx(10_000.0)
    ev = rttf.evaluate(p)
    assert ev.dynamic_crush_m == pytest.approx(0.6, rel=1e-3)
    assert ev.t_dynamic_crush_s == pytest.approx(0.075, abs=2e-4)
    assert ev.v0_source == "file"
    assert p.meta["model"] == "kelvin"


def test_synth_equals_the_cli_samples(tmp_path):
    out = tmp_path / "k.csv"
    cli("synth", "kelvin", "--v0", "15.6464m/s", "--crush", "0.6m", "--tm", "0.075s", "-o", str(out))
    from_cli = rttf.read(out)
    mine = rttf.models.synth("kelvin", v0=15.6464, crush=0.6, tm=0.075)
    # The CLI writes g as text (shortest round trip), read back times G0.
    assert np.allclose(mine.accel_mps2, from_cli.accel_mps2, rtol=1e-14, atol=1e-12)
    assert np.array_equal(mine.t, from_cli.t) or np.allclose(mine.t, from_cli.t, rtol=0, atol=1e-15)


def test_halfsine_closed_form():
    # A half sine of dv 13.33 m/s over 90 ms: peak = dv pi / (2 T).
    p = rttf.models.synth("halfsine", delta_v=13.3333, duration=0.09, post=0.0)
    assert -p.accel_mps2.min() == pytest.approx(13.3333 * np.pi / (2 * 0.09), rel=1e-4)


def test_maxwell_and_standard_solid_build():
    m = rttf.models.maxwell(15.0, damping=0.3, frequency=10.0)
    s = rttf.models.standard_solid(15.0, mass=1500.0, k1=5e5, k2=5e5, damper=2e4)
    for p in (m, s):
        ev = rttf.evaluate(p)
        # Every model stops the vehicle: dv reaches v0.
        assert ev.delta_v_mps >= 15.0 * (1 - 1e-3)


def test_model_errors_are_config_errors():
    with pytest.raises(rttf.ConfigError, match="kelvin"):
        rttf.models.kelvin(15.0, crush=0.6)
    with pytest.raises(rttf.ConfigError, match="unknown model"):
        rttf.models.synth("parabola", v0=10.0)


def test_v2v_equals_the_cli_json():
    (line,) = cli_json(
        "v2v", "--mass1", "1500kg", "--mass2", "2000kg", "--closing-speed", "20m/s",
        "--crush1", "0.6m", "--tm1", "0.075s", "--test-speed1", "15.6464m/s",
        "--damping2", "0.2", "--frequency2", "8Hz", "--clearance", "0.127m", "--format", "json",
    )
    r = rttf.models.v2v(
        (1500.0, 2000.0), 20.0,
        front1={"v0": 15.6464, "crush": 0.6, "tm": 0.075},
        front2={"damping": 0.2, "frequency": 8.0},
    )
    assert r.to_dict() == line
    # Momentum: m1 dv1 = m2 dv2.
    v1, v2 = r.vehicles
    assert 1500.0 * v1.delta_v_mps == pytest.approx(2000.0 * v2.delta_v_mps, rel=1e-9)
