"""rttf.Evaluator: the streaming core, against rttf.evaluate."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rttf
from conftest import EXAMPLES, recorded


def evaluator_like_evaluate(p: "rttf.Pulse", clearances, occupant=None):
    """The configuration `evaluate` gives the core for this pulse (see
    host-sim/src/evaluate.rs: m/s^2, the record as one event), with the
    occupant `occupant` (None: unbelted)."""
    zero = int(np.flatnonzero(p.t >= -0.5 / p.sample_rate_hz)[0])
    stream = p.accel_mps2[zero:]
    duration = np.float32(len(stream) * p.sample_period_s) + np.float32(1.0)
    end = float(min(duration, np.float32(60.0)))
    ev = rttf.Evaluator(
        sample_rate_hz=p.sample_rate_hz,
        clearances=clearances,
        unit="m/s^2",
        v0=p.v0_mps,
        end_quiet=end,
        max_event=end,
        occupant=occupant,
    )
    return ev, stream


@pytest.mark.parametrize(
    "name", ["kelvin_35mph_c600mm_tm75ms.csv", "halfsine_48kmh_90ms_noise.csv", "truck_35mph_c23in_tm75ms_tesw.csv"]
)
def test_step_block_equals_evaluate(name):
    p = rttf.read(EXAMPLES / name)
    clearances = (0.127, 0.2)
    ref = rttf.evaluate(p, clearances=clearances)
    ev, stream = evaluator_like_evaluate(p, clearances)
    # Blocks of odd sizes: bit-identical however the stream is cut.
    for chunk in np.array_split(stream, 7):
        ev.step_block(chunk)
    st = ev.status()
    for c, r in zip(st["clearances"], ref.clearances):
        assert c["rttf_s"] == r.rttf_s
        assert c["t_clearance_s"] == r.t_clearance_s
        assert c["known_step"] == r.rttf_known_step
        assert c["fire_required_step"] == r.fire_required_step
    assert st["faults"] == ref.to_dict()["faults"]
    # One by one gives the same.
    one, _ = evaluator_like_evaluate(p, clearances)
    for a in stream:
        one.step(a)
    assert one.status() == st


def test_step_block_equals_evaluate_on_a_real_test():
    p = rttf.read(recorded("nhtsa-10146-camry-2018-ncap/v10146.EV5"))
    ref = rttf.evaluate(p)
    ev, stream = evaluator_like_evaluate(p, (0.127,))
    ev.step_block(stream.astype(np.float32))
    assert ev.status()["clearances"][0]["rttf_s"] == ref.clearances[0].rttf_s


def test_status_has_the_c_api_fields():
    ev = rttf.Evaluator(sample_rate_hz=10_000, clearances=(0.127,))
    assert ev.status()["phase"] == "awaiting_first_sample"
    # A 20 g square wave (SAE J211: negative), samples in g.
    out = ev.step_block(np.full(600, -20.0))
    assert out["event_started"] and out["reached_mask"] == 1
    st = ev.status()
    assert set(st) == {
        "phase", "step_index", "time_s", "sample_period_s", "travel_m", "delta_v_mps",
        "deceleration_mps2", "vehicle_displacement_m", "reached_mask", "fire_required_mask",
        "degraded", "fire_required", "fire_step", "events", "clearance_count", "faults", "clearances",
        "has_occupant", "occupant_travel_m", "occupant_velocity_mps", "occupant_decel_mps2",
        "occupant_peak_decel_mps2", "occupant_peak_s", "occupant_contact_s", "ridedown_efficiency",
    }
    assert st["phase"] == "in_event" and st["step_index"] == 599 and st["events"] == 1
    # dv = A t, with A = 196.133 m/s^2, at t = 599 * 0.1 ms.
    assert st["delta_v_mps"] == pytest.approx(196.133 * 0.0599, rel=1e-5)
    # t_clearance = sqrt(2 * 0.127 / A) = 35.99 ms; RTTF = 5.99 ms.
    c = st["clearances"][0]
    assert c["t_clearance_s"] == pytest.approx((2 * 0.127 / 196.133) ** 0.5, rel=1e-5)
    assert c["rttf_s"] == pytest.approx((2 * 0.127 / 196.133) ** 0.5 - 0.030, rel=1e-4)
    assert c["has_rttf"] and c["margin_s"] is None and not c["has_margin"]
    assert st["vehicle_displacement_m"] is None
    # A NaN sample is held and counted; a gap too.
    ev.step(float("nan"))
    ev.report_gap(3)
    st = ev.status()
    assert st["faults"]["nan"] == 1 and st["faults"]["gaps"] == 1 and st["faults"]["missing_samples"] == 3
    assert st["degraded"]
    assert ev.command_fire()
    assert ev.sensing_input()["step"] == st["step_index"]


def test_decel_positive_and_threshold_origin():
    a = rttf.Evaluator(sample_rate_hz=10_000, sign="decel_positive", time_origin="threshold")
    b = rttf.Evaluator(sample_rate_hz=10_000, time_origin="threshold")
    quiet, pulse = np.zeros(50), np.full(600, 20.0)
    for ev, s in ((a, 1.0), (b, -1.0)):
        ev.step_block(quiet)
        ev.step_block(s * pulse)
    assert a.status() == b.status()
    assert a.status()["phase"] == "in_event"


@pytest.mark.parametrize(
    "kw,fragment",
    [
        ({"clearances": ()}, "clearances"),
        ({"inflation": 5.0}, "inflation"),
        ({"time_origin": "later"}, "time_origin"),
        ({"sign": "up"}, "sign"),
        ({"unit": "ft/s^2"}, "unit"),
    ],
)
def test_bad_configuration_is_a_config_error(kw, fragment):
    with pytest.raises(rttf.ConfigError, match=fragment):
        rttf.Evaluator(sample_rate_hz=10_000, **kw)
    with pytest.raises(rttf.ConfigError, match="sample period"):
        rttf.Evaluator(sample_rate_hz=500_000)


def test_the_signature_of_the_issue_and_the_rate_a_keyword():
    # Evaluator(clearances=..., inflation=..., time_origin=..., sign=...),
    # with the sample rate a required keyword (the core's period is fixed).
    ev = rttf.Evaluator(
        clearances=(0.127, 0.2), inflation=0.03, time_origin="threshold", sign="j211", sample_rate_hz=10_000
    )
    assert ev.status()["sample_period_s"] == pytest.approx(1e-4)
    with pytest.raises(TypeError):
        rttf.Evaluator(10_000)  # type: ignore[misc]
    with pytest.raises(TypeError, match="sample_rate_hz"):
        rttf.Evaluator(clearances=(0.127,))  # type: ignore[call-arg]


def test_status_gives_none_where_c_gives_nan_or_no_step():
    # Where the C API's rttf_evaluator_status has NaN or RTTF_NO_STEP (not
    # known yet), status() has None, and the has_* flags say the same.
    ev = rttf.Evaluator(sample_rate_hz=10_000, clearances=(0.127, 0.5))
    ev.step_block(np.full(400, -20.0))  # 40 ms of 20 g: 0.127 m reached, 0.5 m not
    st = ev.status()
    assert st["fire_step"] is None and st["vehicle_displacement_m"] is None
    near, far = st["clearances"]
    assert near["has_rttf"] and near["rttf_s"] is not None and near["known_step"] is not None
    for k in ("t_clearance_s", "rttf_s", "margin_s", "known_step", "fire_required_step"):
        assert far[k] is None, k
    assert not far["has_rttf"] and not far["has_margin"] and not far["has_fire_required_step"]
    for c in st["clearances"]:
        assert c["has_rttf"] == (c["rttf_s"] is not None)
        assert c["has_margin"] == (c["margin_s"] is not None)
        assert c["has_fire_required_step"] == (c["fire_required_step"] is not None)
        assert all(not (isinstance(v, float) and math.isnan(v)) for v in c.values())
    # A fire command: its step, and the margin RTTF - t_fire of the clearance
    # already reached (a number now, not None).
    assert ev.command_fire()
    st = ev.status()
    assert st["fire_step"] == st["step_index"] == 399
    t_fire = 399 * 1e-4
    assert st["clearances"][0]["margin_s"] == pytest.approx(st["clearances"][0]["rttf_s"] - t_fire, abs=1e-6)
    assert st["clearances"][1]["margin_s"] is None
    # With v0 the vehicle displacement is a number: x = v0 t - s.
    v = rttf.Evaluator(sample_rate_hz=10_000, v0=10.0)
    v.step_block(np.full(100, -20.0))
    s = v.status()
    assert s["vehicle_displacement_m"] == pytest.approx(10.0 * s["time_s"] - s["travel_m"], rel=1e-4)
