#!/usr/bin/env python3
"""Writes the example pulse fixtures in examples/pulses/ (committed; rerun
only to change them). Closed-form pulses of docs/method.md section 4 at 10 kHz,
in g with SAE J211 signs (deceleration negative), each value the nearest
float32 printed with 9 significant digits (so it reads back exactly), then
30 ms at rest so that the evaluator's event ends.

    python3 scripts/gen_pulses.py
"""
import math
import os
import struct

G0 = 9.80665
MPH = 0.44704
INCH = 0.0254
RATE_HZ = 10_000
REST_S = 0.030


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def write(name, comments, decel_mps2, duration_s):
    """decel_mps2(t) for 0 <= t <= duration_s, positive when slowing."""
    n_pulse = int(round(duration_s * RATE_HZ))
    n = n_pulse + 1 + int(round(REST_S * RATE_HZ))
    path = os.path.join(os.path.dirname(__file__), "..", "examples", "pulses", name)
    with open(path, "w", newline="\n") as f:
        for c in comments:
            f.write(f"# {c}\n")
        f.write("time_s,accel_g\n")
        for k in range(n):
            t = k / RATE_HZ
            d = decel_mps2(t) if k <= n_pulse else 0.0
            g = f32(-d / G0) + 0.0  # + 0.0: no "-0"
            f.write(f"{t:.4f},{g:.9g}\n")


def spring_mass():
    v0, c = 14 * MPH, 10 * INCH
    w = v0 / c
    write(
        "spring_mass_14mph_10in.csv",
        [
            "spring-mass (sine) model, docs/method.md section 4: 14 mph barrier test, c = 10 in",
            "d(t) = v0 w sin(w t), w = v0 / c, for 0 <= w t <= pi (rebound included), then rest",
            "closed form: 5 in reached at p = t/tc = 1.498 (60.8 ms), RTTF 30.8 ms",
            f"v0_mps: {v0:.5f}",
        ],
        lambda t: v0 * w * math.sin(min(w * t, math.pi)),
        math.pi / w,
    )


def esw():
    v0, c = 30 * MPH, 24 * INCH
    a = v0 * v0 / (2 * c)
    tm = 2 * c / v0
    write(
        "esw_30mph_24in.csv",
        [
            "equivalent square wave (ESW), docs/method.md section 4: 30 mph, c = 24 in",
            "d = v0^2 / (2 c) for 0 <= t <= tm = 2 c / v0, then rest",
            f"closed form: t_delta = tm sqrt(delta / c) = {1e3 * tm * math.sqrt(5 / 24):.2f} ms for 5 in",
            f"v0_mps: {v0:.5f}",
        ],
        lambda t: a,
        tm,
    )


def halfsine():
    dv, T = 56 / 3.6, 0.090
    peak = dv * math.pi / (2 * T)
    write(
        "halfsine_56kmh_90ms.csv",
        [
            "halfsine, docs/method.md section 4: velocity change 56 km/h over T = 90 ms",
            "d = D sin(pi t / T), D = dv pi / (2 T), then rest",
            f"v0_mps: {dv:.5f}",
        ],
        lambda t: peak * math.sin(math.pi * min(t, T) / T),
        T,
    )


if __name__ == "__main__":
    spring_mass()
    esw()
    halfsine()
