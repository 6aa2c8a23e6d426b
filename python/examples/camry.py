"""Read the NHTSA 10146 Camry (the shared real test), evaluate it at two
clearances, and plot the pulse, the velocity change and the occupant travel
with each RTTF marked.

    python python/examples/camry.py [PATH_TO_v10146.EV5] [--out camry.png]

The plot needs matplotlib (`pip install matplotlib`); without it the example
prints the figures only. The test is not shipped with rttf (its licence):
give its path, or run from the repository with the shared data beside it.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import rttf

DEFAULT = Path(__file__).resolve().parents[3] / "shared/data/recorded/nhtsa-10146-camry-2018-ncap/v10146.EV5"
CLEARANCES = (0.127, 0.2032)  # 5 in and 8 in, m


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("path", nargs="?", default=str(DEFAULT), help="the Camry's v10146.EV5")
    ap.add_argument("--out", default="camry_rttf.png", help="the plot (PNG)")
    args = ap.parse_args()

    pulse = rttf.read(args.path)
    ev = rttf.evaluate(pulse, clearances=CLEARANCES, cfc=60)
    print(f"{pulse.file}: channel {pulse.channel} ({pulse.channel_place}), v0 {ev.v0_mps:.2f} m/s")
    print(f"  dv {ev.delta_v_mps:.2f} m/s, crush {ev.dynamic_crush_m * 1e3:.0f} mm at {ev.t_dynamic_crush_s * 1e3:.1f} ms, OLC {ev.olc_g:.1f} g")
    for c in ev.clearances:
        print(f"  clearance {c.clearance_m * 1e3:.0f} mm: reached at {c.t_clearance_s * 1e3:.2f} ms, RTTF {c.rttf_s * 1e3:.2f} ms")

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot (pip install matplotlib)")
        return

    tr = ev.trace()
    t_ms = tr["t"] * 1e3
    fig, (a, v, s) = plt.subplots(3, 1, sharex=True, figsize=(8, 9))
    a.plot(t_ms, tr["decel"] / 9.80665)
    a.set_ylabel("deceleration, g (CFC 60)")
    v.plot(t_ms, tr["dv"])
    v.set_ylabel("velocity change dv, m/s")
    s.plot(t_ms, tr["travel"] * 1e3)
    s.set_ylabel("occupant travel, mm")
    s.set_xlabel("time from impact, ms")
    for c, colour in zip(ev.clearances, ("C1", "C2")):
        label = f"{c.clearance_m * 1e3:.0f} mm: RTTF {c.rttf_s * 1e3:.1f} ms"
        for ax in (a, v, s):
            ax.axvline(c.rttf_s * 1e3, color=colour, linestyle="--", label=label if ax is a else None)
        s.axhline(c.clearance_m * 1e3, color=colour, linestyle=":")
        s.plot([c.t_clearance_s * 1e3], [c.clearance_m * 1e3], "o", color=colour)
    a.legend()
    a.set_title(f"NHTSA 10146, {pulse.channel}: RTTF at two clearances")
    s.set_xlim(0, 150)
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
