"""Agreement with crashmetrics (an independent implementation) on the real
NHTSA 2320 test, within 0.5 %: peak deceleration, dynamic crush,
restitution and OLC.

Definitions, as crashmetrics' source states them (crashmetrics/pulse.py),
and how they line up with rttf's:

* both integrate from time zero (T0) with v = v0 + integral(a), a piecewise
  linear between samples; crashmetrics' displacement is the trapezoid of
  the sampled velocity, rttf's the exact first-order-hold integral (they
  differ by O(h^2): far inside 0.5 %);
* peak: crashmetrics `peak_deceleration` = max(0, -min a); rttf
  `peak_decel_mps2`, the same over the same samples;
* crush: crashmetrics `max_displacement` (the vehicle's own displacement,
  dynamic crush into a rigid barrier, which NCAP 2320 is); rttf
  `dynamic_crush_m`;
* restitution: crashmetrics `rebound_velocity / v0` with rebound =
  max(0, -min v); rttf `(max dv - v0) / v0`: the same quantity;
* OLC: both the Euro NCAP virtual occupant (65 mm free flight, 235 mm
  restraint); crashmetrics expresses it in g of 9.81 m/s^2, rttf of
  9.80665 m/s^2, so the m/s^2 values are compared.

The per-curve TSV carries no impact speed: both are given the test's
56.5 km/h (NCAP). Without it rttf takes v0 as the largest velocity change
(and warns); the vehicle then never rebounds and creeps forward again after
tm, where crashmetrics' maximum displacement over the record (at its end)
is no longer the dynamic crush at tm that rttf reports: not comparable.
"""

from __future__ import annotations

import numpy as np
import pytest

import rttf
from conftest import recorded

crashmetrics = pytest.importorskip("crashmetrics")
from crashmetrics.pulse import olc, pulse_summary  # noqa: E402


def test_nhtsa_2320_agrees_with_crashmetrics():
    p = rttf.read(recorded("nhtsa-2320-neon-1996-ncap/v02320tsv.078"))
    v0 = 56.5 / 3.6
    ev = rttf.evaluate(p, v0=v0)
    assert ev.v0_source == "option" and ev.v0_mps == v0
    # The samples rttf integrates: from the sample at time zero on.
    zero = int(np.flatnonzero(np.abs(p.t) <= 0.5 / p.sample_rate_hz)[0])
    t, a = p.t[zero:], p.accel_mps2[zero:]
    s = pulse_summary(t - t[0], a, v0)
    o = olc(t - t[0], a, v0)
    G0 = 9.80665
    rel = 5e-3
    assert ev.peak_decel_mps2 == pytest.approx(s.peak_deceleration, rel=rel)
    assert ev.dynamic_crush_m == pytest.approx(s.max_displacement, rel=rel)
    assert ev.restitution == pytest.approx(s.restitution, rel=rel)
    assert ev.olc_g * G0 == pytest.approx(o.value_si, rel=rel)
    # And the times they come with.
    assert ev.t_dynamic_crush_s == pytest.approx(s.time_of_max_displacement, rel=rel)
    # A real NCAP test: some rebound, an OLC in the usual range.
    assert 0.05 < ev.restitution < 0.5 and 15.0 < ev.olc_g < 45.0
