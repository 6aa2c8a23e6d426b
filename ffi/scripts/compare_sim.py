#!/usr/bin/env python3
"""Checks the C example's results against rttf-sim's for the same pulse.

    compare_sim.py C_OUTPUT.txt SIM.json INFLATION_S

C_OUTPUT.txt is what examples/host/rttf_eval printed (-z, so that time zero
is the file's, as rttf-sim takes it); SIM.json is `rttf-sim evaluate
--format json` for the same file and clearances. Per clearance, exactly:
the clearance and t_clearance_s as float32 (the core's own numbers), the
step at which the RTTF became known, the reference predictor's
fire-required step, and the RTTF. rttf-sim computes its RTTF in double as
t_clearance - inflation; the library in float. So rttf-sim's must equal
double(t_clearance) - inflation, and the C one float32(t_clearance -
float32(inflation)), both bit for bit.
"""
import json
import struct
import sys


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def parse_c(path):
    rows = []
    for line in open(path):
        if not line.startswith("clearance_m="):
            continue
        kv = dict(item.split("=", 1) for item in line.split())
        rows.append(kv)
    return rows


def number(s):
    return None if s == "none" else float(s)


def main():
    c_path, sim_path, inflation = sys.argv[1], sys.argv[2], float(sys.argv[3])
    c_rows = parse_c(c_path)
    sim = json.loads(open(sim_path).readline())["clearances"]
    problems = []
    if len(c_rows) != len(sim):
        problems.append(f"{len(c_rows)} clearances in the C output, {len(sim)} in rttf-sim's")
    for i, (c, s) in enumerate(zip(c_rows, sim)):
        def check(what, ok, got, want):
            if not ok:
                problems.append(f"clearance {i} {what}: C {got}, rttf-sim {want}")

        check("clearance_m", f32(float(c["clearance_m"])) == f32(s["clearance_m"]),
              c["clearance_m"], s["clearance_m"])
        t_c = number(c["t_clearance_s"])
        t_s = s["t_clearance_s"]
        check("t_clearance_s", (t_c is None and t_s is None)
              or (t_c is not None and t_s is not None and f32(t_c) == t_s), t_c, t_s)
        known = None if c["known_step"] == "none" else int(c["known_step"])
        check("known_step", known == s["rttf_known_step"], known, s["rttf_known_step"])
        fire = None if c["fire_required_step"] == "none" else int(c["fire_required_step"])
        check("fire_required_step", fire == s["fire_required_step"], fire, s["fire_required_step"])
        r_c = number(c["rttf_s"])
        r_s = s["rttf_s"]
        if t_c is None or t_s is None:
            check("rttf_s", r_c is None and r_s is None, r_c, r_s)
        else:
            # Both report the core's own RTTF, t - inflation in float.
            check("rttf_s (C = t - inflation in float)",
                  f32(r_c) == f32(f32(t_c) - f32(inflation)), r_c, r_s)
            check("rttf_s (rttf-sim = the core's, as C)", f32(r_c) == r_s, r_c, r_s)
    for p in problems:
        print(f"{c_path}: {p}")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
