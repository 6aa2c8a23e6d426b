"""Benchmarks of the rttf Python package, side by side in one run (medians).

    scripts/python.sh bench          (installs the package, builds a release rttf-sim)
    python python/benches/bench.py   (with rttf, crashmetrics and RTTF_SIM set)

1. `rttf.evaluate` of one 6000-sample numpy array (`Pulse.from_arrays`
   included) against `crashmetrics.pulse_summary` plus a numpy double
   integration of the occupant travel on the same array.
2. `rttf.batch` over 2000 copies of a 6000-sample CSV against `rttf-sim
   batch` on the same files (same thread count).
3. A fire algorithm written in Python: the scorecard of the standard matrix
   with the built-in `window` and with the same algorithm in Python
   (python/tests/window_algorithm.py), and the per-sample cost of the
   Python call itself (an algorithm that only compares one value).
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import rttf

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))
from window_algorithm import PyWindow  # noqa: E402

G0 = 9.80665


def median_time(f, repeat: int, number: int = 1) -> float:
    """Median over `repeat` rounds of the time of one call, s."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            f()
        times.append((time.perf_counter() - t0) / number)
    return statistics.median(times)


ACCORD = HERE.parents[2] / "shared/data/recorded/iihs_CEP1705_2017_honda_accord_small_overlap_passenger_ACXD.csv"


def kelvin_6000():
    """A full-frontal barrier pulse that stops the vehicle and rebounds: a
    Kelvin model (35 mph, 600 mm, 75 ms) with 0.5 g of noise, 6000 samples
    at 10 kHz. Returns (t, a in m/s^2, v0, name)."""
    p = rttf.models.kelvin(15.6464, crush=0.6, tm=0.075, post=0.6, noise=0.5 * G0, seed=7)
    return p.t[:6000], p.accel_mps2[:6000], p.v0_mps, "Kelvin barrier model with 0.5 g noise"


def pulse_6000():
    """A 6000-sample real record: the IIHS Accord small-overlap test (6000
    samples at 10 kHz from -0.0999 s, 64 km/h; the vehicle does not stop in
    it) where the shared data is beside the repository, else the Kelvin
    model. Returns (t, a in m/s^2, v0, name)."""
    if ACCORD.exists():
        p = rttf.read(ACCORD)
        assert len(p) == 6000
        return p.t, p.accel_mps2, 64.0 / 3.6, "IIHS CEP1705 (real)"
    return kelvin_6000()


def bench_evaluate(case):
    import crashmetrics.pulse as cm

    t, a, v0, name = case()
    g = a / G0
    # crashmetrics wants the record from T0 (its docs): the samples rttf
    # integrates; rttf is given the whole array and finds T0 itself.
    zero = int(np.flatnonzero(t >= -0.5e-4)[0])
    t0, a0 = t[zero:] - t[zero], a[zero:]

    def with_rttf():
        return rttf.evaluate(rttf.Pulse.from_arrays(t, g, unit="g", v0=v0))

    def with_crashmetrics():
        t, a = t0, a0
        s = cm.pulse_summary(t, a, v0)
        # The occupant's travel relative to the vehicle: -double integral.
        dt = np.diff(t)
        dv = np.concatenate(([0.0], np.cumsum(-0.5 * (a[:-1] + a[1:]) * dt)))
        travel = np.concatenate(([0.0], np.cumsum(0.5 * (dv[:-1] + dv[1:]) * dt)))
        k = int(np.searchsorted(travel, 0.127))
        return s, travel[k] if k < len(travel) else None

    with_rttf(), with_crashmetrics()
    r = median_time(with_rttf, repeat=200, number=20)
    c = median_time(with_crashmetrics, repeat=50, number=5)
    core_only = rttf.Evaluator(sample_rate_hz=10_000, unit="m/s^2", v0=v0, end_quiet=1.0, max_event=1.0)
    a32 = a.astype(np.float32)

    def stream():
        core_only.reset()
        core_only.step_block(a32)

    s = median_time(stream, repeat=200, number=20)
    p = rttf.Pulse.from_arrays(t, g, unit="g", v0=v0)
    e = median_time(lambda: rttf.evaluate(p), repeat=200, number=20)
    f = median_time(lambda: rttf.Pulse.from_arrays(t, g, unit="g", v0=v0), repeat=200, number=20)
    print(f"1. one 6000-sample array: {name}")
    print(f"   rttf.evaluate(Pulse.from_arrays(...))          {r * 1e6:9.1f} us")
    print(f"   crashmetrics.pulse_summary + numpy travel     {c * 1e6:9.1f} us")
    print(f"   ratio                                          {c / r:9.1f} x faster")
    print(f"   of which Pulse.from_arrays                     {f * 1e6:9.1f} us")
    print(f"   of which rttf.evaluate                         {e * 1e6:9.1f} us")
    print(f"   (the core alone, Evaluator.step_block)         {s * 1e6:9.1f} us")
    return r, c


def bench_batch(copies: int, jobs: int):
    exe = os.environ.get("RTTF_SIM")
    if not exe:
        print("2. batch: RTTF_SIM is not set (scripts/python.sh bench sets it): skipped")
        return None
    t, a, v0, _ = pulse_6000()
    tmp = Path(tempfile.mkdtemp(prefix="rttf-bench-"))
    try:
        src = tmp / "pulse.csv"
        lines = [f"# v0_mps: {v0}", "time_s,accel_g"]
        lines += [f"{ti:.4f},{ai / G0:.6f}" for ti, ai in zip(t, a)]
        src.write_text("\n".join(lines) + "\n")
        d = tmp / "files"
        d.mkdir()
        for i in range(copies):
            os.link(src, d / f"p{i:05}.csv")
        items = rttf.batch(d, jobs=jobs)
        assert len(items) == copies and all(isinstance(i, rttf.Evaluation) for i in items)

        def py():
            rttf.batch(d, jobs=jobs)

        def cli():
            subprocess.run([exe, "batch", str(d), "-j", str(jobs)], check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

        py(), cli()
        rounds = []
        for _ in range(5):
            rounds.append((median_time(py, 1), median_time(cli, 1)))
        p = statistics.median(x for x, _ in rounds)
        c = statistics.median(y for _, y in rounds)
        print(f"2. batch of {copies} copies of a 6000-sample CSV, {jobs} threads")
        print(f"   rttf.batch                                     {p * 1e3:9.1f} ms")
        print(f"   rttf-sim batch (CSV summary to /dev/null)      {c * 1e3:9.1f} ms")
        print(f"   ratio                                          {p / c:9.2f} x the CLI's time")
        return p, c
    finally:
        shutil.rmtree(tmp)


class Count:
    """The cheapest Python algorithm: one comparison per sample."""

    def __init__(self):
        self.calls = 0

    def reset(self):
        pass

    def decide(self, inp):
        self.calls += 1
        return inp.dv > 1000.0


def bench_python_algorithm():
    exe = os.environ.get("RTTF_SIM")
    tmp = Path(tempfile.mkdtemp(prefix="rttf-bench-"))
    try:
        if not exe:
            print("3. Python algorithm: RTTF_SIM is not set: skipped")
            return None
        subprocess.run([exe, "matrix", "-o", str(tmp / "m")], check=True, stderr=subprocess.DEVNULL)
        m = tmp / "m" / "matrix.csv"
        spec = "window:window=0.01,threshold=1.2"
        b = median_time(lambda: rttf.score(m, algorithm=spec), repeat=5)
        w = median_time(lambda: rttf.score(m, algorithm=PyWindow(0.01, 1.2)), repeat=3)
        counter = Count()
        rttf.score(m, algorithm=counter)
        calls = counter.calls
        n = median_time(lambda: rttf.score(m, algorithm=Count()), repeat=3)
        # The scorecard's own work (reading, the judge, the built-in's
        # negligible steps) is the built-in's run.
        base = b
        print(f"3. fire algorithm in Python, standard matrix ({calls} decide calls a run)")
        print(f"   built-in window (parallel)                     {b * 1e3:9.1f} ms")
        print(f"   the same window in Python (float32 port)       {w * 1e3:9.1f} ms")
        print(f"   one-comparison Python algorithm                {n * 1e3:9.1f} ms")
        print(f"   per-sample overhead of a Python call           {(n - base) / calls * 1e6:9.2f} us")
        print(f"   per-sample cost of the Python window           {(w - base) / calls * 1e6:9.2f} us")
        return b, w, n, calls
    finally:
        shutil.rmtree(tmp)


def main():
    import argparse

    ap = argparse.ArgumentParser()
    ap.add_argument("--copies", type=int, default=2000)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    args = ap.parse_args()
    print(f"rttf {rttf.__version__}, Python {sys.version.split()[0]}, numpy {np.__version__}, {os.cpu_count()} CPUs")
    bench_evaluate(pulse_6000)
    bench_evaluate(kelvin_6000)
    bench_batch(args.copies, args.jobs)
    bench_python_algorithm()


if __name__ == "__main__":
    main()
