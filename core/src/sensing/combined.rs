//! `combined`: the velocity–time boundary gated by the windowed velocity
//! change.

use super::param::fire_algorithm;
use super::vt_boundary::boundary_mps;
use super::window::DvHistory;
use super::{FireAlgorithm, SensingInput};

fire_algorithm! {
    /// `combined`: fire when `dv` is above the velocity–time boundary of
    /// [`super::VtBoundary`] *and* the pulse is still on: the velocity change
    /// over the last `W` reaches a severity.
    ///
    /// ```text
    /// fire  <=>  t >= t_0  and  dv(t) >= B(t)  and  dv_W(t) >= v_sev
    /// B(t)   =   v_min max(1, (t / t_k)^2)
    /// dv_W   =   dv(t) - dv(t - W)          (dv = 0 before time zero)
    /// ```
    ///
    /// The boundary separates the barrier crashes by speed (the linear-structure
    /// argument in [`super::VtBoundary`]) and the floor rejects misuse that
    /// never builds velocity. What it cannot reject is a misuse event that
    /// builds its velocity *quickly and then stops*: a curb strike (12 g for
    /// 20 ms, 1.5 m/s) is above the boundary of every fast barrier at every
    /// time before the barrier's RTTF. Its pulse is over early, though, and a
    /// crash's is not: the gate `dv_W >= v_sev` (the mean deceleration over
    /// `W`, times `W`) asks that the vehicle still be slowing hard at the fire.
    /// With the start `t_0` past the time a short blow has decayed, the
    /// boundary and the gate together are an immunity against short events in
    /// `(t, dv, dv_W)`: what the immunity box of [`super::Immunity`] does in
    /// `(s, dv)` for slow events, but the curb strike, being abrupt, leaves
    /// that box through its velocity edge as a severe crash does.
    ///
    /// The defaults are an illustration: the calibration on the default
    /// vehicle's standard matrix (`rttf-sim calibrate --algorithm combined
    /// --perturb gain=0.9..1.1,noise=0.5g,seeds=3`) with margin added by hand
    /// towards the no-fire events (docs/scorecard.md). The start in
    /// particular is that vehicle's: a stiff vehicle whose fast barriers must
    /// fire before 17 ms needs another one, and then another way to reject
    /// the curb strike.
    ///
    /// Good: it fires a barrier once it crosses the floor before the knee, so
    /// the fast barriers fire near `t_0` or when they reach the floor; a ±10 %
    /// gain error moves the speed it separates by only that much; short
    /// blows and decaying misuse pulses are rejected by the gate. Bad: the
    /// start is a hard limit on the earliest fire (a crash whose RTTF is
    /// before `t_0` is late); a misuse pulse that is still strong at `t_0`
    /// with enough `dv` (a longer curb strike) fires; the gate's short window
    /// is noisier than `dv` (0.5 g of white noise at 10 kHz is 2 mm/s over
    /// 2 ms). It needs 1 KB of history, as [`super::Window`].
    ///
    /// ```
    /// use rttf_core::sensing::{Combined, FireAlgorithm, SensingInput};
    /// // 12 g (117.68 m/s^2) held from time zero, 10 kHz, defaults: dv is
    /// // above the floor from 6.8 ms and dv_W = 0.177 m/s above the severity
    /// // from 0.94 ms, so the start decides: step 175 (17.5 ms).
    /// let d = 12.0 * 9.80665;
    /// let run = |stop: f32| {
    ///     let mut a = Combined::default();
    ///     (0..600u32).find(|&n| {
    ///         let t = n as f32 * 1e-4;
    ///         let dv = d * if t < stop { t } else { stop };
    ///         a.decide(&SensingInput::at(n, 1e-4, d, dv, 0.0))
    ///     })
    /// };
    /// assert_eq!(run(1.0), Some(175));
    /// // The same level stopped at 15 ms (1.77 m/s, a curb-strike-like blow):
    /// // dv_W is 0 from 16.5 ms on, so the gate never opens after the start.
    /// assert_eq!(run(0.015), None);
    /// ```
    pub struct Combined: AlgorithmKind::Combined {
        params {
            FLOOR floor: MetrePerSecond = 0.8, 0.01 ..= 20.0,
                "floor of the velocity-time boundary" symbol "v_min" => floor_mps;
            KNEE knee: Second = 0.028, 0.001 ..= 0.5,
                "time the boundary's parabola leaves the floor" symbol "t_k" => knee_s;
            START start: Second = 0.0175, 0.0 ..= 0.1,
                "no fire before this time from time zero" symbol "t_0" => start_s;
            WINDOW window: Second = 0.0015, 0.0005 ..= 0.1,
                "window of the severity" symbol "W" => window_s;
            SEVERITY severity: MetrePerSecond = 0.11, 0.0 ..= 20.0,
                "velocity change over the window needed to fire" symbol "v_sev" => severity_mps;
        }
        state {
            history: DvHistory = DvHistory::new(),
        }
    }
}

impl Combined {
    /// The decision at `input` when the velocity change over the window
    /// ending at it is `window_dv_mps` (m/s; what a
    /// [`super::WindowedDv`] of this window returns): the whole of
    /// [`FireAlgorithm::decide`] but the history.
    #[inline]
    pub fn decides(&self, input: &SensingInput, window_dv_mps: f32) -> bool {
        input.t_s >= self.p[START]
            && window_dv_mps >= self.p[SEVERITY]
            && input.delta_v_mps >= boundary_mps(self.p[FLOOR], self.p[KNEE], input.t_s)
    }
}

impl FireAlgorithm for Combined {
    fn reset(&mut self) {
        self.history.reset();
    }

    fn decide(&mut self, input: &SensingInput) -> bool {
        // Every step goes into the history, before the start too.
        let dv_w = self.history.push(self.p[WINDOW], input);
        self.decides(input, dv_w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Feeds `dv(t)` at 10 kHz from time zero; the first fire step.
    fn first_fire(a: &mut Combined, steps: u32, dv: impl Fn(f32) -> f32) -> Option<u32> {
        (0..steps).find(|&n| {
            let t = n as f32 * 1e-4;
            a.decide(&SensingInput::at(n, 1e-4, 0.0, dv(t), 0.0))
        })
    }

    #[test]
    fn each_condition_can_be_the_last_to_hold() {
        // floor 1 m/s, knee 30 ms, start 5 ms, window 2 ms, severity 0.3 m/s.
        let mut a = Combined::new(1.0, 0.030, 0.005, 0.002, 0.3).unwrap();
        // 20 g: dv_W = 0.392 from 2 ms, start at 5 ms, floor at 5.0986 ms:
        // the floor decides, step 51.
        assert_eq!(first_fire(&mut a, 600, |t| 196.133 * t), Some(51));
        // 40 g: floor at 2.55 ms: the start decides, step 50.
        a.reset();
        assert_eq!(first_fire(&mut a, 600, |t| 392.266 * t), Some(50));
        // 7 g (68.65 m/s^2): dv_W = 0.137 < 0.3 at every step: never,
        // although dv passes the floor at 14.6 ms.
        a.reset();
        assert_eq!(first_fire(&mut a, 2000, |t| 68.65 * t), None);
        // 7 g for 20 ms (1.373 m/s, above the floor), then 20 g: dv_W =
        // 0.1373 + 127.48 (t - 20 ms) for t in 20 to 22 ms reaches 0.3 m/s at
        // 21.28 ms: the severity decides, step 213.
        a.reset();
        let f = |t: f32| {
            if t < 0.020 {
                68.65 * t
            } else {
                1.373 + 196.133 * (t - 0.020)
            }
        };
        assert_eq!(first_fire(&mut a, 600, f), Some(213));
    }

    #[test]
    fn the_gate_needs_the_pulse_on() {
        // floor 0.5 m/s, start 10 ms, window 2 ms, severity 0.1 m/s.
        let mut a = Combined::new(0.5, 0.030, 0.010, 0.002, 0.1).unwrap();
        // 10 g for 7 ms (0.686 m/s) then nothing: at 10 ms dv_W = 0: never.
        let blow = |t: f32| 98.0665 * if t < 0.007 { t } else { 0.007 };
        assert_eq!(first_fire(&mut a, 1000, blow), None);
        // 10 g for 9 ms: at 10 ms dv_W = 98.07 x 1 ms = 0.098 < 0.1: never.
        a.reset();
        let blow = |t: f32| 98.0665 * if t < 0.009 { t } else { 0.009 };
        assert_eq!(first_fire(&mut a, 1000, blow), None);
        // 10 g held: step 100 (10 ms; dv_W = 0.196).
        a.reset();
        assert_eq!(first_fire(&mut a, 1000, |t| 98.0665 * t), Some(100));
    }

    #[test]
    fn past_the_knee_the_parabola_decides() {
        // floor 1 m/s, knee 20 ms, no start, window 1 ms, severity 0: the
        // boundary is 2500 t^2 past the knee (2.25 m/s at 30 ms). dv = 0, then
        // 2 + 400 (t - 30 ms) from 30 ms: below the boundary at 30 ms (2.0 <
        // 2.25) and at 31.0 ms (2.4 < 2.4025), above it at 31.1 ms (2.44 >
        // 2.418): step 311.
        let mut a = Combined::new(1.0, 0.020, 0.0, 0.001, 0.0).unwrap();
        let f = |t: f32| {
            if t < 0.030 {
                0.0
            } else {
                2.0 + 400.0 * (t - 0.030)
            }
        };
        assert_eq!(first_fire(&mut a, 1000, f), Some(311));
    }

    #[test]
    fn non_finite_inputs_do_not_fire() {
        let mut a = Combined::default();
        for n in 0..300u32 {
            assert!(!a.decide(&SensingInput::at(n, 1e-4, 0.0, f32::NAN, 0.0)));
        }
        a.reset();
        let mut i = SensingInput::at(300, 1e-4, 0.0, 5.0, 0.0);
        i.t_s = f32::NAN;
        assert!(!a.decide(&i));
    }
}
