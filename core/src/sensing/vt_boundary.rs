//! `vt-boundary`: the velocity–time boundary.

use super::param::fire_algorithm;
use super::{FireAlgorithm, SensingInput};

/// The boundary `B(t)` of [`VtBoundary`] (and [`super::Combined`]), m/s:
/// the floor up to the knee, then the parabola through the knee.
///
/// A NaN `t` gives the floor; the callers compare `t` with the start
/// first, and a NaN fails that comparison.
pub(crate) fn boundary_mps(floor_mps: f32, knee_s: f32, t_s: f32) -> f32 {
    let r = t_s / knee_s;
    if r > 1.0 {
        floor_mps * r * r
    } else {
        floor_mps
    }
}

fire_algorithm! {
    /// `vt-boundary`: fire when the velocity change since time zero crosses a
    /// boundary that rises with the time since time zero.
    ///
    /// ```text
    /// fire  <=>  t >= t_0  and  dv(t) >= B(t)
    /// B(t)   =   v_min                   for t <= t_k
    ///            v_min (t / t_k)^2       for t >  t_k      (k = v_min / t_k^2)
    /// ```
    ///
    /// `t` is the time from the event's time zero ([`SensingInput::t_s`]).
    /// The floor `v_min` is the velocity no misuse event reaches (rough road,
    /// pothole, hammer blow, door slam); the parabola `k t^2` beyond the knee
    /// `t_k` rejects the slow barrier crashes; before the start `t_0` nothing
    /// fires (the boundary's vertical segment: a blow in the first
    /// milliseconds).
    ///
    /// Why a parabola: early in a barrier crash of a linear structure the
    /// pulse is `a_v(t) = (v / v_ref) a_ref(t)` and the velocity change is
    /// `dv_v(t) = (v / v_ref) dv_ref(t)`, for the sine `v (1 - cos w t) ~
    /// v w^2 t^2 / 2`. A pulse of that shape crosses the floor at `t =
    /// sqrt(2 v_min / (v w^2))`: before the knee when `v w^2 / 2 >= k`, and
    /// then never crosses the parabola, which has its shape; a slower one
    /// crosses the floor after the knee, where the parabola is already above
    /// it, and never fires. So the boundary fires a barrier at the speed
    /// `v_k = 2 k / w^2` and above, and a sensor gain error `g` only moves
    /// that speed to `v_k / g`: a gain spread of ±10 % needs the slowest
    /// must-fire and the fastest no-fire barrier speeds at least `1.1 / 0.9 =
    /// 1.22` apart (the standard matrix: 14 and 9 mph, 1.56). Exactly, the
    /// sine crosses the floor before the knee from `v = v_min / (1 - cos w
    /// t_k)` up, a little above `v_k` (`1 - cos` grows more slowly than its
    /// parabola, which is also why it never catches the parabola later).
    ///
    /// The defaults are an illustration, not a calibration: on a spring-mass
    /// barrier of `tm = 74` ms (`w = 21.1` rad/s, the default vehicle of
    /// `rttf-sim matrix`) they fire from `1 / (1 - cos 0.634) = 5.15` m/s
    /// (11.5 mph) up.
    ///
    /// Good: two comparisons and no history; exact for a linear structure's
    /// barrier family, and a gain error only scales the speed it separates.
    /// Bad: it sees `dv` and `t` only, so a misuse event that gains its
    /// velocity quickly and then stops (a curb strike: 1.5 m/s in 20 ms)
    /// looks like a severe crash: any boundary low enough to time a fast
    /// barrier by its RTTF fires it. [`super::Combined`] gates it with the
    /// windowed velocity change for that. The boundary is calibrated per
    /// vehicle (the knee follows the structure's `w`).
    ///
    /// ```
    /// use rttf_core::sensing::{FireAlgorithm, SensingInput, VtBoundary};
    /// // floor 1 m/s, knee 30 ms, start 5 ms.
    /// let mut a = VtBoundary::new(1.0, 0.030, 0.005).unwrap();
    /// assert!(!a.decide(&SensingInput::at(40, 1e-4, 300.0, 1.2, 0.001))); // 4 ms: before the start
    /// assert!(a.decide(&SensingInput::at(100, 1e-4, 100.0, 1.0, 0.005))); // 10 ms: on the floor
    /// // At 40 ms the boundary is 1 x (40/30)^2 = 1.7778 m/s.
    /// assert!(!a.decide(&SensingInput::at(400, 1e-4, 50.0, 1.77, 0.03)));
    /// assert!(a.decide(&SensingInput::at(400, 1e-4, 50.0, 1.78, 0.03)));
    /// ```
    pub struct VtBoundary: AlgorithmKind::VtBoundary {
        params {
            FLOOR floor: MetrePerSecond = 1.0, 0.01 ..= 20.0,
                "floor of the velocity-time boundary" symbol "v_min" => floor_mps;
            KNEE knee: Second = 0.030, 0.001 ..= 0.5,
                "time the boundary's parabola leaves the floor" symbol "t_k" => knee_s;
            START start: Second = 0.0, 0.0 ..= 0.1,
                "no fire before this time from time zero" symbol "t_0" => start_s;
        }
        state {}
    }
}

impl VtBoundary {
    /// The boundary `B(t)` at `t_s` s from time zero, m/s (infinite
    /// before the start).
    ///
    /// ```
    /// use rttf_core::sensing::VtBoundary;
    /// let a = VtBoundary::new(1.0, 0.030, 0.005).unwrap();
    /// assert_eq!(a.boundary_mps(0.001), f32::INFINITY);
    /// assert_eq!(a.boundary_mps(0.020), 1.0);
    /// assert!((a.boundary_mps(0.060) - 4.0).abs() < 1e-6);
    /// ```
    pub fn boundary_mps(&self, t_s: f32) -> f32 {
        if t_s >= self.p[START] {
            boundary_mps(self.p[FLOOR], self.p[KNEE], t_s)
        } else {
            f32::INFINITY
        }
    }
}

impl FireAlgorithm for VtBoundary {
    fn reset(&mut self) {}

    fn decide(&mut self, input: &SensingInput) -> bool {
        input.t_s >= self.p[START]
            && input.delta_v_mps >= boundary_mps(self.p[FLOOR], self.p[KNEE], input.t_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first step at which `a` fires on a constant deceleration `d`
    /// (m/s^2) from time zero, 10 kHz: `dv = d t`.
    fn first_fire(a: &mut VtBoundary, d: f32, steps: u32) -> Option<u32> {
        (0..steps).find(|&n| {
            let t = n as f32 * 1e-4;
            a.decide(&SensingInput::at(n, 1e-4, d, d * t, 0.5 * d * t * t))
        })
    }

    #[test]
    fn a_square_wave_fires_on_the_floor() {
        // 20 g: dv = 196.133 t reaches 1 m/s at t = 5.0986 ms: step 51.
        let mut a = VtBoundary::default();
        assert_eq!(first_fire(&mut a, 20.0 * 9.80665, 600), Some(51));
        // 4 g: dv = 39.2266 t reaches 1 m/s at 25.49 ms, before the knee: step 255.
        assert_eq!(first_fire(&mut a, 4.0 * 9.80665, 2000), Some(255));
    }

    #[test]
    fn a_level_that_misses_the_floor_before_the_knee_never_fires() {
        // 3 g: dv = 29.42 t is 0.883 m/s at the knee (30 ms); beyond it the
        // parabola t^2 / 0.0009 grows faster than the line: never.
        let mut a = VtBoundary::default();
        assert_eq!(first_fire(&mut a, 3.0 * 9.80665, 3000), None);
    }

    #[test]
    fn the_start_holds_a_fire_back() {
        // 20 g with start 8 ms: dv is above the floor from step 51; the
        // first step whose time is at or after 8 ms is 81, not 80: in f32,
        // 80 x 1e-4 = 0.007999999 < 0.008 (the evaluator computes `t_s` so).
        let mut a = VtBoundary::new(1.0, 0.030, 0.008).unwrap();
        assert_eq!(first_fire(&mut a, 20.0 * 9.80665, 600), Some(81));
        // Start 8.05 ms: step 81 (8.1 ms) with no rounding question.
        let mut a = VtBoundary::new(1.0, 0.030, 0.008_05).unwrap();
        assert_eq!(first_fire(&mut a, 20.0 * 9.80665, 600), Some(81));
    }

    #[test]
    fn a_parabola_at_the_boundary_s_own_shape() {
        // dv = c t^2 with c = 1200 > k = 1 / 0.03^2 = 1111.1: reaches the
        // floor at t = sqrt(1 / 1200) = 28.87 ms, step 289 (28.9 ms).
        let mut a = VtBoundary::default();
        let fired = (0..1000u32).find(|&n| {
            let t = n as f32 * 1e-4;
            a.decide(&SensingInput::at(n, 1e-4, 2400.0 * t, 1200.0 * t * t, 0.0))
        });
        assert_eq!(fired, Some(289));
        // c = 1000 < k: reaches the floor at 31.6 ms, past the knee, where
        // the boundary is 1111 t^2: never.
        let fired = (0..3000u32).find(|&n| {
            let t = n as f32 * 1e-4;
            a.decide(&SensingInput::at(n, 1e-4, 2000.0 * t, 1000.0 * t * t, 0.0))
        });
        assert_eq!(fired, None);
    }

    #[test]
    fn non_finite_inputs_do_not_fire() {
        let mut a = VtBoundary::default();
        let mut i = SensingInput::at(100, 1e-4, 100.0, f32::NAN, 0.0);
        assert!(!a.decide(&i));
        i.delta_v_mps = 5.0;
        i.t_s = f32::NAN;
        assert!(!a.decide(&i));
        i.t_s = f32::INFINITY;
        assert!(!a.decide(&i));
        i.delta_v_mps = f32::INFINITY;
        i.t_s = 0.01;
        assert!(a.decide(&i));
    }
}
