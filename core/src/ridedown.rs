//! Ridedown: a restrained occupant in an equivalent-square-wave pulse
//! (docs/method.md section 5).
//!
//! The vehicle decelerates at a constant `A` (m/s^2) from `t = 0` until it
//! stops at `tm = v0 / A` and then stays at rest (an [`Esw`]). The occupant,
//! of unit mass, starts at `v0` with the vehicle; the restraint has slack
//! (free travel) `delta` (m) and then acts as a linear spring of natural
//! frequency `f` (Hz), `w = 2 pi f` (rad/s), that only pulls the occupant back
//! (tension only: belt, bag). Let `x_r` be the occupant's travel relative to
//! the vehicle beyond the slack, m (the restraint deflection while `x_r > 0`).
//! Then `a_o = w^2 max(x_r, 0)` is the occupant's deceleration (m/s^2,
//! positive slowing), and relative to the vehicle
//! `x_r'' = a_v(t) - a_o`, with `a_v = A` before `tm` and 0 after.
//!
//! **Contact.** In free flight the relative travel is `s = A t^2 / 2`, so the
//! slack is taken up at `t* = sqrt(2 delta / A)` with relative velocity
//! `V* = A t*`, and `V*/v0 = t*/tm = sqrt(delta / c)` (`c = v0^2 / (2A)`):
//! the occupant rides down with the vehicle only if `delta < c`. Otherwise
//! the vehicle stops first, `t* = tm + (delta - c) / v0` and `V* = v0`.
//!
//! **While the vehicle decelerates** (`t* <= t < tm`, `tau = t - t*`):
//!
//! ```text
//! x_r = (A/w^2)(1 - cos w tau) + (V*/w) sin w tau
//! a_o = A (1 - cos w tau) + V* w sin w tau
//! a_max = A + sqrt(A^2 + (V* w)^2)   at   w tau = pi - atan(V* w / A)
//! ```
//!
//! The contact ends (`x_r = 0` again) at `w tau_s = 2 pi - 2 atan(V* w / A)`
//! with relative velocity `-V*` (the motion in the constant field `A` is
//! conservative); the occupant then flies free relative to the vehicle,
//! comes back after `2 V* / A` and meets the restraint again at `V*`. So
//! before `tm` the history is periodic with period `tau_s + 2 V*/A`, every
//! contact a copy of the first (in practice the vehicle stops during the
//! first contact).
//!
//! **After the vehicle stops** (`t >= tm`) there is no more vehicle
//! deceleration: a contact in progress at `tm` with deflection `X` and rate
//! `U` continues as the free spring-mass motion relative to the stopped
//! vehicle, `x_r = X cos w sigma + (U/w) sin w sigma` (`sigma = t - tm`), of
//! amplitude `sqrt(X^2 + (U/w)^2)`, until `x_r` returns to 0 at
//! `w sigma = pi/2 + atan2(U/w, X)`: the occupant leaves the restraint moving
//! rearward and is not followed further (no seat back is modelled),
//! `a_o = 0` from then on. An occupant in free flight at `tm` moving
//! forward at `u` across a gap `g` meets the restraint at `tm + g/u` and
//! gets the half-sine `a_o = u w sin(w sigma')`; one moving rearward never
//! returns. A linear restraint that could also push would instead oscillate
//! forever about the stopped vehicle; the tension-only restraint is what a
//! belt and a bag are.
//!
//! **Efficiency.** `eta = integral a_o(t) v(t) dt / (v0^2 / 2)`, the share
//! of the occupant's initial kinetic energy carried off by riding down with
//! the vehicle. It is computed in closed form from the energy balance: with
//! `v_occ = v + x_r'`, `d(v_occ^2/2)/dt = -a_o v - a_o x_r'`, and
//! `integral a_o x_r' dt` is the restraint's stored energy `w^2 x_r^2 / 2`
//! (it returns to zero at each separation). Integrating to `tm` (where
//! `v = 0` and no further ridedown can occur):
//!
//! ```text
//! eta = 1 - (U^2 + w^2 X^2) / v0^2
//! ```
//!
//! with `U` the occupant's relative velocity at `tm` (its absolute
//! velocity, the vehicle being at rest) and `X` the restraint deflection at
//! `tm` (0 if not in contact). So `eta = 0` when `delta >= c`.

use crate::models::{Esw, ModelError, PulseModel};
use core::f64::consts::{FRAC_PI_2, PI, TAU};

/// Lowest accepted restraint natural frequency, Hz.
pub const MIN_FREQUENCY_HZ: f64 = 1.0e-3;
/// Highest accepted restraint natural frequency, Hz.
pub const MAX_FREQUENCY_HZ: f64 = 1.0e4;
/// Largest accepted slack, m.
pub const MAX_SLACK_M: f64 = 1.0e3;

/// Why a ridedown case could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RidedownError {
    /// The ESW pulse parameters are invalid.
    Pulse(ModelError),
    /// Slack not finite or outside `0..=`[`MAX_SLACK_M`].
    Slack,
    /// Natural frequency not finite or outside
    /// [`MIN_FREQUENCY_HZ`]..=[`MAX_FREQUENCY_HZ`].
    Frequency,
}

impl From<ModelError> for RidedownError {
    fn from(e: ModelError) -> Self {
        RidedownError::Pulse(e)
    }
}

impl core::fmt::Display for RidedownError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            RidedownError::Pulse(e) => write!(f, "pulse: {e}"),
            RidedownError::Slack => f.write_str("slack must be finite, 0 to 1000 m"),
            RidedownError::Frequency => {
                f.write_str("restraint frequency must be finite, 1e-3 to 1e4 Hz")
            }
        }
    }
}

impl core::error::Error for RidedownError {}

/// A peak of the occupant deceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peak {
    /// Occupant deceleration, m/s^2.
    pub decel_mps2: f64,
    /// Time from first contact of the vehicle, s.
    pub time_s: f64,
}

/// The contact in progress at or after the vehicle stops.
#[derive(Clone, Copy, Debug, PartialEq)]
struct PostContact {
    start: f64,
    x0: f64,
    u0: f64,
    len: f64,
}

/// A restrained occupant in an ESW pulse (module docs for the equations).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ridedown {
    pulse: Esw,
    slack: f64,
    w: f64,
    a: f64,
    v0: f64,
    tm: f64,
    c: f64,
    t_contact: f64,
    v_contact: f64,
    tau_sep: f64,
    period: f64,
    post: Option<PostContact>,
    peak: Peak,
    efficiency: f64,
}

impl Ridedown {
    /// An occupant with slack `slack` (m, >= 0) and restraint natural
    /// frequency `frequency_hz` in the pulse `pulse`.
    pub fn new(pulse: Esw, slack: f64, frequency_hz: f64) -> Result<Self, RidedownError> {
        if !(slack.is_finite() && (0.0..=MAX_SLACK_M).contains(&slack)) {
            return Err(RidedownError::Slack);
        }
        if !(frequency_hz.is_finite()
            && (MIN_FREQUENCY_HZ..=MAX_FREQUENCY_HZ).contains(&frequency_hz))
        {
            return Err(RidedownError::Frequency);
        }
        let w = TAU * frequency_hz;
        let a = pulse.level();
        let v0 = pulse.impact_speed();
        let tm = pulse.duration();
        let Some(c) = pulse.dynamic_crush() else {
            return Err(RidedownError::Pulse(ModelError::Crush));
        };
        let (t_contact, v_contact) = if slack < c {
            let t = libm::sqrt(2.0 * slack / a);
            (t, a * t)
        } else {
            (tm + (slack - c) / v0, v0)
        };
        let mut r = Self {
            pulse,
            slack,
            w,
            a,
            v0,
            tm,
            c,
            t_contact,
            v_contact,
            tau_sep: 0.0,
            period: 0.0,
            post: None,
            peak: Peak {
                decel_mps2: 0.0,
                time_s: t_contact,
            },
            efficiency: 0.0,
        };
        r.solve();
        Ok(r)
    }

    /// From the impact speed `v0` (m/s) and the dynamic crush `c` (m) of the
    /// ESW ([`Esw::new`]), slack (m) and restraint frequency (Hz).
    pub fn from_crush(
        v0: f64,
        crush: f64,
        slack: f64,
        frequency_hz: f64,
    ) -> Result<Self, RidedownError> {
        Self::new(Esw::new(v0, crush)?, slack, frequency_hz)
    }

    /// From the impact speed `v0` (m/s) and the ESW length `tm` (s)
    /// ([`Esw::from_duration`]), slack (m) and restraint frequency (Hz).
    pub fn from_duration(
        v0: f64,
        duration: f64,
        slack: f64,
        frequency_hz: f64,
    ) -> Result<Self, RidedownError> {
        Self::new(Esw::from_duration(v0, duration)?, slack, frequency_hz)
    }

    /// Deflection and rate of the first (periodic) contact, `tau` after its
    /// start, while the vehicle decelerates.
    fn contact_state(&self, tau: f64) -> (f64, f64) {
        let (w, a, v) = (self.w, self.a, self.v_contact);
        let p = w * tau;
        let (sin, cos) = (libm::sin(p), libm::cos(p));
        let x = a / (w * w) * (2.0 * libm::sin(0.5 * p) * libm::sin(0.5 * p)) + v / w * sin;
        let u = a / w * sin + v * cos;
        (x, u)
    }

    /// Time into the periodic regime folded into one period.
    fn fold(&self, tau: f64) -> f64 {
        if self.period > 0.0 && tau >= self.period {
            let k = libm::floor(tau / self.period);
            (tau - k * self.period).max(0.0).min(self.period)
        } else {
            tau
        }
    }

    fn solve(&mut self) {
        let (w, a, v) = (self.w, self.a, self.v_contact);
        // State at tm: deflection (negative: gap) and relative velocity.
        let (x_tm, u_tm);
        let mut pre_peak = None;
        if self.t_contact < self.tm {
            let theta = libm::atan2(v * w, a);
            self.tau_sep = (TAU - 2.0 * theta) / w;
            self.period = self.tau_sep + 2.0 * v / a;
            let phase = self.fold(self.tm - self.t_contact);
            if phase <= self.tau_sep {
                let (x, u) = self.contact_state(phase);
                x_tm = libm::fmax(x, 0.0);
                u_tm = u;
                self.post = Self::post_contact(self.tm, x_tm, u_tm, w);
            } else {
                let sf = phase - self.tau_sep;
                let u = -v + a * sf;
                let gap = libm::fmax(v * sf - 0.5 * a * sf * sf, 0.0);
                x_tm = -gap;
                u_tm = u;
                if u > 0.0 {
                    self.post = Self::post_contact(self.tm + gap / u, 0.0, u, w);
                }
            }
            let t_peak = self.t_contact + (PI - theta) / w;
            pre_peak = Some(if t_peak <= self.tm {
                Peak {
                    decel_mps2: a + libm::hypot(a, v * w),
                    time_s: t_peak,
                }
            } else {
                // Still rising in the first contact when the vehicle stops.
                Peak {
                    decel_mps2: w * w * libm::fmax(x_tm, 0.0),
                    time_s: self.tm,
                }
            });
        } else {
            x_tm = -(self.slack - self.c);
            u_tm = self.v0;
            self.post = Self::post_contact(self.t_contact, 0.0, self.v0, w);
        }
        let post_peak = self.post.map(|p| {
            if p.u0 > 0.0 {
                Peak {
                    decel_mps2: w * w * libm::hypot(p.x0, p.u0 / w),
                    time_s: p.start + libm::atan2(p.u0 / w, p.x0) / w,
                }
            } else {
                Peak {
                    decel_mps2: w * w * p.x0,
                    time_s: p.start,
                }
            }
        });
        self.peak = match (pre_peak, post_peak) {
            (Some(p), Some(q)) => {
                if q.decel_mps2 > p.decel_mps2 {
                    q
                } else {
                    p
                }
            }
            (Some(p), None) | (None, Some(p)) => p,
            (None, None) => self.peak,
        };
        let xp = libm::fmax(x_tm, 0.0);
        let residual = (u_tm * u_tm + w * w * xp * xp) / (self.v0 * self.v0);
        self.efficiency = (1.0 - residual).clamp(0.0, 1.0);
    }

    fn post_contact(start: f64, x0: f64, u0: f64, w: f64) -> Option<PostContact> {
        if x0 <= 0.0 && u0 <= 0.0 {
            return None;
        }
        let phi = libm::atan2(u0 / w, x0);
        Some(PostContact {
            start,
            x0,
            u0,
            len: (FRAC_PI_2 + phi) / w,
        })
    }

    /// The vehicle pulse.
    pub fn pulse(&self) -> &Esw {
        &self.pulse
    }

    /// Restraint slack, m.
    pub fn slack(&self) -> f64 {
        self.slack
    }

    /// Restraint natural circular frequency `w = 2 pi f`, rad/s.
    pub fn omega(&self) -> f64 {
        self.w
    }

    /// Time the slack is taken up, `t*`, s.
    pub fn contact_time(&self) -> f64 {
        self.t_contact
    }

    /// Occupant velocity relative to the vehicle at contact, `V*`, m/s.
    pub fn contact_velocity(&self) -> f64 {
        self.v_contact
    }

    /// `V* / v0`: `sqrt(delta / c)` when `delta < c`, else 1.
    pub fn contact_ratio(&self) -> f64 {
        self.v_contact / self.v0
    }

    /// Whether the occupant meets the restraint while the vehicle is still
    /// decelerating (`delta < c`): the ridedown existence criterion.
    pub fn ridedown_exists(&self) -> bool {
        self.t_contact < self.tm
    }

    /// Restraint deflection `max(x_r, 0)` at time `t` (s), m; 0 before
    /// contact and after the final separation, NaN for a NaN time.
    pub fn restraint_deflection(&self, t: f64) -> f64 {
        if t.is_nan() {
            return f64::NAN;
        }
        if t < self.t_contact {
            return 0.0;
        }
        if t < self.tm {
            let tau = self.fold(t - self.t_contact);
            if tau > self.tau_sep {
                return 0.0;
            }
            return libm::fmax(self.contact_state(tau).0, 0.0);
        }
        match self.post {
            Some(p) if t >= p.start && t - p.start <= p.len => {
                let s = self.w * (t - p.start);
                libm::fmax(p.x0 * libm::cos(s) + p.u0 / self.w * libm::sin(s), 0.0)
            }
            _ => 0.0,
        }
    }

    /// Occupant deceleration `a_o(t) = w^2 max(x_r, 0)`, m/s^2 (module docs).
    pub fn occupant_decel(&self, t: f64) -> f64 {
        self.w * self.w * self.restraint_deflection(t)
    }

    /// The peak of docs/method.md, `a_max = A + sqrt(A^2 + (V* w)^2)` at
    /// `t* + (pi - atan(V* w / A)) / w`; `None` when the contact comes after
    /// the vehicle has stopped. It is the history's peak only if
    /// [`Ridedown::peak_before_stop`].
    pub fn peak_formula(&self) -> Option<Peak> {
        if !self.ridedown_exists() {
            return None;
        }
        let (w, a, v) = (self.w, self.a, self.v_contact);
        Some(Peak {
            decel_mps2: a + libm::hypot(a, v * w),
            time_s: self.t_contact + (PI - libm::atan2(v * w, a)) / w,
        })
    }

    /// Whether the formula's peak comes before the vehicle stops.
    pub fn peak_before_stop(&self) -> bool {
        self.peak_formula().is_some_and(|p| p.time_s <= self.tm)
    }

    /// The actual peak of the occupant deceleration history (the formula's
    /// peak, or the largest value reached once the vehicle has stopped).
    pub fn peak(&self) -> Peak {
        self.peak
    }

    /// Time after which the restraint carries no load, s.
    pub fn release_time(&self) -> f64 {
        match self.post {
            Some(p) => p.start + p.len,
            None => self.tm,
        }
    }

    /// Ridedown efficiency `eta` in `[0, 1]` (module docs).
    pub fn efficiency(&self) -> f64 {
        self.efficiency
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MPH: f64 = 0.447_04;

    /// Trapezoid of `a_o v` over `[0, tm]`, normalised by `v0^2/2`.
    fn quadrature(r: &Ridedown, n: usize) -> f64 {
        let tm = r.pulse().duration();
        let v0 = r.pulse().impact_speed();
        let h = tm / n as f64;
        let f = |t: f64| r.occupant_decel(t) * r.pulse().vehicle_velocity(t);
        let mut sum = 0.5 * (f(0.0) + f(tm * (1.0 - 1e-15)));
        for i in 1..n {
            sum += f(i as f64 * h);
        }
        sum * h / (0.5 * v0 * v0)
    }

    fn typical() -> Ridedown {
        // 35 mph, 0.6 m crush, 0.1 m slack, 8 Hz restraint.
        Ridedown::from_crush(35.0 * MPH, 0.6, 0.1, 8.0).unwrap()
    }

    #[test]
    fn contact_ratio_is_sqrt_slack_over_crush() {
        for &(slack, crush) in &[(0.1, 0.6), (0.05, 0.4), (0.3, 0.31), (0.0, 0.5)] {
            let r = Ridedown::from_crush(15.0, crush, slack, 10.0).unwrap();
            let expect: f64 = (slack / crush).sqrt();
            assert!(
                (r.contact_ratio() - expect).abs() < 1e-12,
                "{slack} {crush}"
            );
            let tm = r.pulse().duration();
            assert!((r.contact_time() / tm - expect).abs() < 1e-12);
            assert!(r.ridedown_exists());
        }
        let late = Ridedown::from_crush(15.0, 0.4, 0.5, 10.0).unwrap();
        assert!(!late.ridedown_exists());
        assert_eq!(late.contact_ratio(), 1.0);
        assert_eq!(late.efficiency(), 0.0);
        assert!(late.peak_formula().is_none());
        // Contact at tm + (delta - c)/v0, then a half-sine of amplitude v0 w.
        let tm = late.pulse().duration();
        assert!((late.contact_time() - (tm + 0.1 / 15.0)).abs() < 1e-15);
        let w = late.omega();
        assert!((late.peak().decel_mps2 - 15.0 * w).abs() < 1e-9);
    }

    #[test]
    fn typical_case_numbers() {
        let r = typical();
        let a = r.pulse().level();
        let v = r.contact_velocity();
        let w = r.omega();
        assert!(r.peak_before_stop());
        let p = r.peak();
        assert_eq!(Some(p), r.peak_formula());
        assert!((p.decel_mps2 - (a + (a * a + (v * w) * (v * w)).sqrt())).abs() < 1e-9);
        // A = v0^2/(2c) = 204.0 m/s^2, t* = 31.31 ms, peak 59.59 g at 73.82 ms
        // (tm = 76.69 ms), by hand from the formulas of docs/method.md.
        assert!((a - 204.008).abs() < 1e-3, "{a}");
        assert!((r.contact_time() - 0.031_311).abs() < 1e-6);
        assert!((p.decel_mps2 / 9.80665 - 59.594).abs() < 1e-3);
        assert!((p.time_s - 0.073_821).abs() < 1e-6, "{}", p.time_s);
        let eta = r.efficiency();
        assert!(eta > 0.0 && eta < 1.0, "{eta}");
    }

    #[test]
    fn peak_matches_sampled_history() {
        for &(slack, f, crush) in &[
            (0.1, 8.0, 0.6),
            (0.02, 3.0, 0.6),
            (0.25, 15.0, 0.3),
            (0.0, 5.0, 0.5),
            (0.3, 4.0, 0.31),
            (0.5, 8.0, 0.4),
        ] {
            let r = Ridedown::from_crush(15.0, crush, slack, f).unwrap();
            let end = r.release_time() + 0.01;
            let n = 200_000;
            let mut best = (0.0_f64, 0.0_f64);
            for i in 0..=n {
                let t = end * i as f64 / n as f64;
                let a = r.occupant_decel(t);
                assert!(a >= 0.0 && a.is_finite());
                if a > best.0 {
                    best = (a, t);
                }
            }
            let p = r.peak();
            assert!(p.decel_mps2 >= best.0 * (1.0 - 1e-12), "{slack} {f}");
            assert!((p.decel_mps2 - best.0) / p.decel_mps2 < 1e-6, "{slack} {f}");
            assert!(
                (p.time_s - best.1).abs() < 2.0 * end / n as f64,
                "{slack} {f}"
            );
            assert!((r.occupant_decel(p.time_s) - p.decel_mps2).abs() < 1e-9 * p.decel_mps2);
            // Zero after the release.
            assert_eq!(r.occupant_decel(r.release_time() + 1e-9), 0.0);
        }
    }

    #[test]
    fn peak_after_stop_is_found() {
        // A soft restraint: the formula's peak comes after the vehicle stops.
        let r = Ridedown::from_crush(15.0, 0.6, 0.05, 2.0).unwrap();
        assert!(!r.peak_before_stop());
        let f = r.peak_formula().unwrap();
        let p = r.peak();
        assert!(p.time_s >= r.pulse().duration());
        assert!(p.decel_mps2 < f.decel_mps2);
    }

    #[test]
    fn efficiency_hand_case() {
        // Zero slack and tm = pi/w: a_o = A (1 - cos w t), v = v0 - A t.
        // integral_0^tm a_o v dt = A v0 tm/2 - A^2 [t sin(wt)/w + (cos wt - 1)/w^2]_0^tm
        //                        = v0^2/2 - 2 A^2/w^2,  and A/w = A tm/pi = v0/pi,
        // so eta = 1 - 4/pi^2 = 0.594715...
        let tm = 0.1;
        let r = Ridedown::from_duration(15.0, tm, 0.0, 1.0 / (2.0 * tm)).unwrap();
        let expect = 1.0 - 4.0 / (PI * PI);
        assert!(
            (r.efficiency() - expect).abs() < 1e-12,
            "{}",
            r.efficiency()
        );
        assert!((quadrature(&r, 100_000) - expect).abs() < 1e-6);
        // tm = 2 pi/w: the occupant ends at rest with an unloaded restraint, eta = 1.
        let r = Ridedown::from_duration(15.0, tm, 0.0, 1.0 / tm).unwrap();
        assert!((r.efficiency() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn efficiency_matches_quadrature() {
        for &(slack, f) in &[
            (0.1, 8.0),
            (0.02, 30.0),
            (0.25, 12.0),
            (0.05, 2.0),
            (0.4, 6.0),
        ] {
            let r = Ridedown::from_crush(15.0, 0.6, slack, f).unwrap();
            let q = quadrature(&r, 200_000);
            assert!(
                (r.efficiency() - q).abs() < 1e-5,
                "{slack} {f}: {} {q}",
                r.efficiency()
            );
            assert!(r.efficiency() > 0.0 && r.efficiency() < 1.0);
        }
    }

    #[test]
    fn periodic_contacts_before_the_stop() {
        // A long pulse and a stiff restraint: the occupant bounces off the
        // restraint twice before the vehicle stops (tm = 0.4 s, period 0.17 s).
        let r = Ridedown::from_crush(15.0, 3.0, 0.1, 20.0).unwrap();
        let (ts, tau_s, period) = (r.contact_time(), r.tau_sep, r.period);
        assert!(ts + period + tau_s < r.pulse().duration());
        // Free flight between contacts, identical second contact.
        assert_eq!(r.occupant_decel(ts + tau_s + 0.5 * (period - tau_s)), 0.0);
        for i in 1..20 {
            let tau = tau_s * f64::from(i) / 20.0;
            let a1 = r.occupant_decel(ts + tau);
            let a2 = r.occupant_decel(ts + period + tau);
            assert!(a1 > 0.0);
            assert!((a1 - a2).abs() < 1e-9 * a1, "{i}");
        }
        let q = quadrature(&r, 400_000);
        assert!((r.efficiency() - q).abs() < 1e-5, "{} {q}", r.efficiency());
    }

    #[test]
    fn deflection_is_continuous_at_the_stop() {
        for &(crush, slack, f) in &[
            (0.6, 0.1, 8.0),
            (0.6, 0.05, 2.0),
            (3.0, 0.1, 20.0),
            (0.6, 0.3, 30.0),
        ] {
            let r = Ridedown::from_crush(15.0, crush, slack, f).unwrap();
            let tm = r.pulse().duration();
            let before = r.restraint_deflection(tm * (1.0 - 1e-12));
            let after = r.restraint_deflection(tm);
            assert!(
                (before - after).abs() < 1e-9,
                "{crush} {slack} {f}: {before} {after}"
            );
        }
    }

    #[test]
    fn less_slack_rides_down_more() {
        let base = Ridedown::from_crush(15.0, 0.6, 0.1, 8.0)
            .unwrap()
            .efficiency();
        let less_slack = Ridedown::from_crush(15.0, 0.6, 0.05, 8.0)
            .unwrap()
            .efficiency();
        assert!(less_slack > base);
    }

    #[test]
    fn invalid_inputs() {
        let esw = Esw::new(15.0, 0.6).unwrap();
        assert_eq!(Ridedown::new(esw, -0.1, 8.0), Err(RidedownError::Slack));
        assert_eq!(Ridedown::new(esw, f64::NAN, 8.0), Err(RidedownError::Slack));
        assert_eq!(Ridedown::new(esw, 0.1, 0.0), Err(RidedownError::Frequency));
        assert_eq!(
            Ridedown::new(esw, 0.1, f64::INFINITY),
            Err(RidedownError::Frequency)
        );
        assert_eq!(
            Ridedown::from_crush(-1.0, 0.6, 0.1, 8.0),
            Err(RidedownError::Pulse(ModelError::Speed))
        );
        let r = typical();
        assert!(r.occupant_decel(f64::NAN).is_nan());
        assert_eq!(r.occupant_decel(-1.0), 0.0);
        assert_eq!(r.occupant_decel(f64::INFINITY), 0.0);
    }
}
