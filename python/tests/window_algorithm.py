"""The built-in `window` fire algorithm (core/src/sensing/window.rs) written
in Python, in float32 as the core computes it: fires when the velocity
change over the last `window` seconds reaches `threshold`.

The history is the core's: a ring of 256 slots holding dv every `stride`
steps (linearly interpolated over skipped steps), and the dv a window ago
interpolated between slots.
"""

from __future__ import annotations

import numpy as np

f32 = np.float32
SLOTS = 256
MASK = SLOTS - 1
MAX_SPAN = SLOTS - 2


class PyWindow:
    def __init__(self, window: float, threshold: float) -> None:
        self.window = f32(window)
        self.threshold = f32(threshold)
        self.reset()

    def reset(self) -> None:
        self.ring = [f32(0.0)] * SLOTS
        self.period = None
        self.stride = 1
        self.span = 1
        self.last_step = 0
        self.last_dv = f32(0.0)

    def _configure(self, period: np.float32) -> None:
        n = self.window / period + f32(0.5)
        n = int(n) if n >= f32(1.0) else 1
        n = min(n, 1 << 32)
        stride = max(1, -(-n // MAX_SPAN))
        slots = min(max((n + stride // 2) // stride, 1), MAX_SPAN)
        self.stride = stride
        self.span = slots * stride
        self.period = period

    def _fill(self, n: int, dv: np.float32) -> None:
        k = self.stride
        n0, dv0 = self.last_step, self.last_dv
        newest = n // k * k
        oldest = max(newest - (SLOTS - 1) * k, 0)
        first = n0 if (n == n0 and n0 % k == 0) else (n0 // k + 1) * k
        j = max(first, oldest)
        while j <= n:
            if j == n:
                v = dv
            else:
                f = f32(j - n0) / f32(n - n0)
                v = dv0 + (dv - dv0) * f
            self.ring[(j // k) & MASK] = v
            j += k
        self.last_step = n
        self.last_dv = dv

    def _dv_at(self, n: int, dv_now: np.float32) -> np.float32:
        q = n - self.span
        if q < 0:
            return f32(0.0)
        k = self.stride
        lo = q // k
        v_lo = self.ring[lo & MASK]
        frac = q - lo * k
        if frac == 0:
            return v_lo
        hi = (lo + 1) * k
        v_hi = dv_now if hi == n else self.ring[(lo + 1) & MASK]
        return v_lo + (v_hi - v_lo) * (f32(frac) / f32(k))

    def decide(self, inp) -> bool:
        period = f32(inp.period)
        if self.period is None or period != self.period:
            self._configure(period)
        n, dv = inp.step, f32(inp.dv)
        if n < self.last_step:
            self.reset()
            self._configure(period)
        self._fill(n, dv)
        return bool(dv - self._dv_at(n, dv) >= self.threshold)
