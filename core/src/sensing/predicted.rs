//! `predicted`: predicted occupant displacement, gated by a severity estimate.

use super::param::fire_algorithm;
use super::window::DvHistory;
use super::{FireAlgorithm, SensingInput};
use crate::config::{DEFAULT_CLEARANCE_M, DEFAULT_INFLATION_S};

fire_algorithm! {
    /// `predicted`: fire when the occupant's travel projected over the
    /// inflation time reaches the clearance and the crash is severe enough.
    ///
    /// ```text
    /// fire   <=>  s_pred >= delta  and  dv_W >= v_sev
    /// s_pred  =   s + dv T_f + d_W T_f^2 / 2
    /// dv_W    =   dv(t) - dv(t - W)          (dv = 0 before time zero)
    /// d_W     =   dv_W / W
    /// ```
    ///
    /// The projection holds the *window-mean* deceleration `d_W` constant over
    /// the horizon instead of the instantaneous one, and the same window gives
    /// the severity estimate `dv_W` (the [`super::Window`] measure), which
    /// gates the fire. Before time zero the vehicle is at rest, so early in the
    /// event the window's mean counts that rest too: a blow of a fraction of
    /// `W` moves `d_W` by only that fraction of its peak.
    ///
    /// Good: it asks the question the criterion asks (will the occupant have
    /// moved `delta` one inflation time from now?), so on a steady pulse it
    /// fires near the RTTF whatever the pulse's level, and far earlier than a
    /// dv gate on a severe crash. A short blow carries too little `dv` over
    /// the window to project far: a 100 g blow of 1 ms does not fire the
    /// defaults. Bad: the window mean lags the pulse by about `W / 2`, so a
    /// pulse that starts with a step or rises is projected late (a 20 g
    /// square wave fires 2.2 ms after its RTTF with the defaults, below); a
    /// falling one is projected early, which can fire a stiff no-fire barrier
    /// whose travel would reach `delta` had the pulse not ended. The severity
    /// gate is there for that and for rough roads, whose windowed dv stays
    /// small, and must be calibrated per vehicle (the default only rejects
    /// misuse). It needs 1 KB of history, as [`super::Window`].
    ///
    /// ```
    /// use rttf_core::sensing::{FireAlgorithm, Predicted, SensingInput};
    /// // 20 g (A = 196.13 m/s^2) held from time zero, 10 kHz, defaults. For
    /// // t < W: dv = A t, d_W = A t / W, so s_pred = A (t^2/2 + t T_f + t T_f^2 / (2 W))
    /// // = A (t^2/2 + 0.075 t) reaches 0.127 m at t = 8.19 ms: step 82
    /// // (dv_W = 1.6 m/s is above the severity by then). The RTTF is 5.99 ms.
    /// let mut p = Predicted::default();
    /// let d = 20.0 * 9.80665;
    /// let fired = (0..200u32).find(|&n| {
    ///     let t = n as f32 * 1e-4;
    ///     p.decide(&SensingInput::at(n, 1e-4, d, d * t, 0.5 * d * t * t))
    /// });
    /// assert_eq!(fired, Some(82));
    /// ```
    pub struct Predicted: AlgorithmKind::Predicted {
        params {
            CLEARANCE clearance: Metre = 0.127 (DEFAULT_CLEARANCE_M), 0.001 ..= 10.0,
                "free travel to the deployed bag" symbol "delta" => clearance_m;
            HORIZON horizon: Second = 0.030 (DEFAULT_INFLATION_S), 0.0 ..= 0.1,
                "projection horizon: the bag's inflation time" symbol "T_f" => horizon_s;
            WINDOW window: Second = 0.010, 0.0005 ..= 0.1,
                "window of the severity and the mean deceleration" symbol "W" => window_s;
            SEVERITY severity: MetrePerSecond = 0.5, 0.0 ..= 20.0,
                "velocity change over the window needed to fire" symbol "v_sev" => severity_mps;
        }
        state {
            history: DvHistory = DvHistory::new(),
        }
    }
}

impl FireAlgorithm for Predicted {
    fn reset(&mut self) {
        self.history.reset();
    }

    fn decide(&mut self, input: &SensingInput) -> bool {
        let dv_w = self.history.push(self.p[WINDOW], input);
        if !(dv_w >= self.p[SEVERITY]) {
            return false;
        }
        // The window as rounded to whole samples (never 0 steps).
        let span_s = self.history.span_steps() as f32 * input.period_s;
        let d_w = dv_w / span_s;
        let tf = self.p[HORIZON];
        let s_pred = input.travel_m + tf * (input.delta_v_mps + 0.5 * tf * d_w);
        s_pred >= self.p[CLEARANCE]
    }
}
