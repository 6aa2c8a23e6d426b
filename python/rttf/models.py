"""Model crash pulses: the closed forms and impact models of `rttf-sim synth`
and `rttf-sim v2v`, built and sampled by the same library code.

Every function returns a `rttf.Pulse` (SAE J211 sign, m/s^2, sampled at
`rate` Hz from `pre` s before time zero to `post` s after the pulse, with
Gaussian noise of `noise` m/s^2 and `seed` where asked), except `v2v`, which
returns its report (a `rttf.Record`; `.to_dict()` is the JSON `rttf-sim v2v
--format json` prints).

    import rttf
    p = rttf.models.kelvin(15.6464, crush=0.6, tm=0.075)   # 35 mph, c, tm
    rttf.evaluate(p).clearances[0].rttf_s
"""

from __future__ import annotations

import json
from typing import Optional, Sequence, Tuple

from . import _rttf
from ._rttf import Pulse
from ._views import Record

__all__ = ["kelvin", "maxwell", "standard_solid", "synth", "v2v"]


def synth(
    model: str,
    *,
    v0: Optional[float] = None,
    delta_v: Optional[float] = None,
    crush: Optional[float] = None,
    duration: Optional[float] = None,
    tm: Optional[float] = None,
    damping: Optional[float] = None,
    frequency: Optional[float] = None,
    mass: Optional[float] = None,
    stiffness: Optional[float] = None,
    k1: Optional[float] = None,
    k2: Optional[float] = None,
    damper: Optional[float] = None,
    rate: float = 10_000.0,
    pre: float = 0.0,
    post: float = 0.05,
    noise: Optional[float] = None,
    seed: int = 1,
) -> Pulse:
    """A model pulse, as `rttf-sim synth MODEL` samples it (SI units throughout).

    model: "sine", "esw", "tesw", "halfsine", "haversine", "front-triangle",
        "rear-triangle" (shapes: `delta_v` or `v0`, and `duration`/`tm`
        and/or `crush`), "kelvin" (`v0` and `crush`+`tm`, or
        `damping`+`frequency` (Hz), or `mass`+`stiffness`+`damper`),
        "maxwell" (`v0` and `damping`+`frequency`, or
        `mass`+`stiffness`+`damper`), "standard-solid" (`v0`, `mass`, `k1`,
        `k2`, `damper`).
    rate: Hz (1 to 100 kHz); pre, post: s; noise: m/s^2 (standard
        deviation); seed: the noise's.

    Raises `ConfigError` naming the parameter out of range or missing.
    """
    return _rttf.synth(
        model,
        v0=v0,
        delta_v=delta_v,
        crush=crush,
        duration=duration,
        tm=tm,
        damping=damping,
        frequency=frequency,
        mass=mass,
        stiffness=stiffness,
        k1=k1,
        k2=k2,
        damper=damper,
        rate=rate,
        pre=pre,
        post=post,
        noise=noise,
        seed=seed,
    )


def kelvin(
    v0: float,
    *,
    crush: Optional[float] = None,
    tm: Optional[float] = None,
    damping: Optional[float] = None,
    frequency: Optional[float] = None,
    mass: Optional[float] = None,
    stiffness: Optional[float] = None,
    damper: Optional[float] = None,
    **sampling,
) -> Pulse:
    """A Kelvin (spring and damper in parallel) barrier pulse at impact speed
    `v0` (m/s): from its barrier test (`crush` m, `tm` s), or `damping` and
    `frequency` (Hz), or `mass` (kg), `stiffness` (N/m), `damper` (N s/m).
    `sampling`: `rate`, `pre`, `post`, `noise`, `seed` as in `synth`."""
    return synth(
        "kelvin",
        v0=v0,
        crush=crush,
        tm=tm,
        damping=damping,
        frequency=frequency,
        mass=mass,
        stiffness=stiffness,
        damper=damper,
        **sampling,
    )


def maxwell(
    v0: float,
    *,
    damping: Optional[float] = None,
    frequency: Optional[float] = None,
    mass: Optional[float] = None,
    stiffness: Optional[float] = None,
    damper: Optional[float] = None,
    **sampling,
) -> Pulse:
    """A Maxwell (spring and damper in series) barrier pulse at `v0` (m/s):
    `damping` and `frequency` (Hz), or `mass`, `stiffness`, `damper`."""
    return synth(
        "maxwell",
        v0=v0,
        damping=damping,
        frequency=frequency,
        mass=mass,
        stiffness=stiffness,
        damper=damper,
        **sampling,
    )


def standard_solid(v0: float, *, mass: float, k1: float, k2: float, damper: float, **sampling) -> Pulse:
    """A standard-solid barrier pulse at `v0` (m/s): spring `k1` (N/m) in
    parallel with a Maxwell element (`k2` N/m, `damper` N s/m), `mass` kg."""
    return synth("standard-solid", v0=v0, mass=mass, k1=k1, k2=k2, damper=damper, **sampling)


def v2v(
    masses: Tuple[float, float],
    closing_speed: float,
    *,
    front1: dict,
    front2: dict,
    clearances: Sequence[float] = (0.127,),
    inflation: float = 0.030,
) -> Record:
    """Two vehicles head-on, each front a Kelvin element (exact solution).

    masses: (m1, m2), kg. closing_speed: m/s.
    front1, front2: each vehicle's front, `{"v0": ..., "crush": ..., "tm": ...}`
        (its rigid barrier test: m/s, m, s) or `{"damping": ..., "frequency": ...}`.
    clearances, inflation: for each vehicle's RTTF (m, s).

    Returns the report (a `Record`: `.restitution`, `.vehicles[0].delta_v_mps`,
    `.vehicles[1].clearances[0].rttf_s`, ...; `.to_dict()` equals the JSON
    `rttf-sim v2v --format json` prints).
    """

    def parts(front: dict):
        keys = set(front)
        if keys == {"v0", "crush", "tm"}:
            return (front["v0"], front["crush"], front["tm"]), None
        if keys == {"damping", "frequency"}:
            return None, (front["damping"], front["frequency"])
        raise _rttf.ConfigError(
            f"front {front!r}: give {{'v0', 'crush', 'tm'}} (its barrier test) or {{'damping', 'frequency'}}"
        )

    b1, k1 = parts(front1)
    b2, k2 = parts(front2)
    line = _rttf.v2v(
        (float(masses[0]), float(masses[1])), closing_speed, b1, k1, b2, k2, list(clearances), inflation
    )
    return Record(json.loads(line))
