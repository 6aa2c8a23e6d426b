//! Two vehicles, head-on: two Kelvin elements in series.

use super::state_space::{Contact3, Scan};
use super::{Kelvin, ModelError, PulseModel, check_mass, check_speed};

/// Grid steps per radian of the series element's frequency when looking
/// for separation.
const SCAN_STEPS_PER_RADIAN: f64 = 32.0;
/// Most grid steps (the step doubles every 1024).
const SCAN_MAX_STEPS: u32 = 16_384;
/// Gauss-Legendre panels for the energy integrals.
const ENERGY_PANELS: u32 = 32;

/// One vehicle of a head-on collision ([`V2v`]), its summary figures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct V2vVehicle {
    /// Mass `m_i`, kg.
    pub mass_kg: f64,
    /// Velocity change over the contact, `(1 + e) vr mu / m_i`, m/s.
    pub delta_v_mps: f64,
    /// Peak deceleration `max F / m_i`, m/s^2.
    pub peak_decel_mps2: f64,
    /// Time of the peak, s.
    pub t_peak_s: f64,
    /// Crush of this vehicle's structure `u_i` at maximum approach, m.
    pub crush_m: f64,
    /// This vehicle's share of the approach, `u_i / u` at maximum approach.
    pub crush_share: f64,
    /// Energy absorbed by this vehicle's structure up to maximum approach,
    /// `integral_0^tmax F u_i' dt` (spring energy plus damper loss), J; the
    /// two add up to `mu vr^2 / 2`.
    pub energy_j: f64,
    /// Equivalent barrier speed `sqrt(2 E_i / m_i)`, m/s.
    pub ebs_mps: f64,
}

/// The resultant single Kelvin element beside the series solution
/// (exact only when `c1/k1 = c2/k2`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct V2vResultant {
    /// The element `k = k1 k2/(k1 + k2)`, `c = c1 c2/(c1 + c2)` carrying the
    /// reduced mass `mu` at the closing speed.
    pub model: Kelvin,
    /// Its coefficient of restitution.
    pub restitution: f64,
    /// Its restitution minus the series solution's.
    pub restitution_error: f64,
    /// Its velocity change of each vehicle, `(1 + e) vr mu / m_i`, m/s.
    pub delta_v_mps: [f64; 2],
    /// Those minus the series solution's, m/s.
    pub delta_v_error_mps: [f64; 2],
}

/// Head-on collision of two vehicles, each front a Kelvin element
/// `(k_i, c_i)`, in series through a massless interface (docs/method.md
/// section 6). With approach `u = x1 - x2` (m, positive closing), reduced
/// mass `mu = m1 m2/(m1 + m2)`, closing speed `vr`, and `u1` the crush of
/// vehicle 1's element (`u2 = u - u1`):
///
/// ```text
/// mu u'' = -F,    F = k1 u1 + c1 u1' = k2 u2 + c2 u2'
/// u1'    = (k2 u - (k1 + k2) u1 + c2 u') / (c1 + c2)
/// u(0) = u1(0) = 0,   u'(0) = vr,   contact while F > 0
/// d_i(t) = F(t) / m_i,     dv_i = (1 + e) vr mu / m_i,   e = -u'(ts)/vr
/// ```
///
/// solved exactly (three states, matrix exponential: `state_space`
/// module); with `c1 = c2 = 0` the interface is static,
/// `u1 = k2 u/(k1 + k2)`. `F(0+) = vr c1 c2/(c1 + c2)`: a step at contact.
/// Momentum is conserved by construction: `m1 dv1 = m2 dv2`.
///
/// Each vehicle's pulse ([`V2v::pulse1`], [`V2v::pulse2`]) is a
/// [`PulseModel`]: the relative motion scaled by `mu / m_i`, with impact
/// speed `vr mu / m_i` (the vehicle's speed in the centre-of-mass frame),
/// so its `s_i = double integral of d_i` gives that vehicle's occupant
/// travel and RTTF, and its dynamic crush is its displacement in that frame
/// (`mu u_max / m_i`; the structural crush is [`V2vVehicle::crush_m`]).
///
/// ```
/// use rttf_core::models::{Kelvin, PulseModel, V2v};
/// let mph = 0.447_04;
/// let a = Kelvin::from_barrier_test(35.0 * mph, 0.600, 0.075).unwrap();
/// let b = Kelvin::from_barrier_test(35.0 * mph, 0.550, 0.070).unwrap();
/// let crash = V2v::new(1500.0, &a, 2200.0, &b, 90.0 / 3.6).unwrap();
/// assert!((crash.restitution() - 0.4569).abs() < 5e-5);
/// assert!((crash.separation_time() - 0.1460).abs() < 5e-5);
/// let [v1, v2] = crash.vehicles();
/// assert!((v1.delta_v_mps - 21.66).abs() < 5e-3 && (v2.delta_v_mps - 14.77).abs() < 5e-3);
/// let rttf1 = crash.pulse1().required_time_to_fire(0.127, 0.030).unwrap();
/// assert!((rttf1 - 0.00665).abs() < 5e-6);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct V2v {
    rel: Contact3,
    m: [f64; 2],
    k: [f64; 2],
    c: [f64; 2],
    mu: f64,
    vehicles: [V2vVehicle; 2],
    resultant: Option<V2vResultant>,
}

/// One vehicle's pulse in a [`V2v`] collision (or, with scale 1, the
/// relative motion).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct V2vPulse {
    rel: Contact3,
    gamma: f64,
}

/// Composite 5-point Gauss-Legendre quadrature over `[a, b]`.
fn gauss<F: Fn(f64) -> f64>(f: F, a: f64, b: f64, panels: u32) -> f64 {
    const X: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683,
        0.538_469_310_105_683,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
        0.236_926_885_056_189,
    ];
    let h = (b - a) / f64::from(panels);
    let mut sum = 0.0;
    for p in 0..panels {
        let mid = a + (f64::from(p) + 0.5) * h;
        for (x, w) in X.iter().zip(W) {
            sum += w * f(mid + 0.5 * h * x);
        }
    }
    0.5 * h * sum
}

impl V2v {
    /// Two vehicles of masses `m1`, `m2` (kg) whose fronts are the Kelvin
    /// structures identified from their own barrier tests (`k_i = m_i wn_i^2`,
    /// `c_i = 2 z_i m_i wn_i`; the barrier models' impact speeds play no
    /// part), closing at `vr` (m/s).
    pub fn new(
        m1: f64,
        front1: &Kelvin,
        m2: f64,
        front2: &Kelvin,
        closing_speed: f64,
    ) -> Result<Self, ModelError> {
        let m1 = check_mass(m1)?;
        let m2 = check_mass(m2)?;
        Self::from_elements(
            m1,
            front1.stiffness(m1),
            front1.damping_coefficient(m1),
            m2,
            front2.stiffness(m2),
            front2.damping_coefficient(m2),
            closing_speed,
        )
    }

    /// From the masses (kg), stiffnesses `k_i > 0` (N/m) and damping
    /// coefficients `c_i >= 0` (N s/m) directly.
    pub fn from_elements(
        m1: f64,
        k1: f64,
        c1: f64,
        m2: f64,
        k2: f64,
        c2: f64,
        closing_speed: f64,
    ) -> Result<Self, ModelError> {
        let m1 = check_mass(m1)?;
        let m2 = check_mass(m2)?;
        let vr = check_speed(closing_speed)?;
        for k in [k1, k2] {
            if !(k.is_finite() && k > 0.0) {
                return Err(ModelError::Stiffness);
            }
        }
        for c in [c1, c2] {
            if !(c.is_finite() && c >= 0.0) {
                return Err(ModelError::DampingCoefficient);
            }
        }
        let mu = m1 * m2 / (m1 + m2);
        let ks = k1 * k2 / (k1 + k2);
        let cs = c1 + c2;
        // Rows: u' ; u'' = -F/mu ; u1'.
        let (f_row, u1_row) = if cs > 0.0 {
            (
                [c1 * k2 / cs, c1 * c2 / cs, (k1 * c2 - c1 * k2) / cs],
                [k2 / cs, c2 / cs, -(k1 + k2) / cs],
            )
        } else {
            ([0.0, 0.0, k1], [0.0, k2 / (k1 + k2), 0.0])
        };
        let a = [
            [0.0, 1.0, 0.0],
            [-f_row[0] / mu, -f_row[1] / mu, -f_row[2] / mu],
            u1_row,
        ];
        let wn = libm::sqrt(ks / mu);
        if !(wn.is_finite() && wn > 0.0) {
            return Err(ModelError::Stiffness);
        }
        let rel = Contact3::new(
            a,
            vr,
            Scan {
                step: 1.0 / (SCAN_STEPS_PER_RADIAN * wn),
                max_steps: SCAN_MAX_STEPS,
            },
        )?;
        let [_, v_end, _, _, _] = rel.end_state();
        let e = -v_end / vr;
        let tmax = rel.tm().ok_or(ModelError::NoSeparation)?;
        let [u_max, _, u1_max, _, _] = rel.state_raw(tmax);
        let force = |z: &[f64; 5]| {
            let [u, ud, u1, _, _] = *z;
            f_row[0] * u + f_row[1] * ud + f_row[2] * u1
        };
        let e1 = gauss(
            |t| {
                let z = rel.state_raw(t);
                let [_, _, u1d, _, _] = rel.rate_raw(t);
                force(&z) * u1d
            },
            0.0,
            tmax,
            ENERGY_PANELS,
        );
        let e2 = gauss(
            |t| {
                let z = rel.state_raw(t);
                let [ud, _, u1d, _, _] = rel.rate_raw(t);
                force(&z) * (ud - u1d)
            },
            0.0,
            tmax,
            ENERGY_PANELS,
        );
        let (peak, t_peak) = rel.peak();
        let vehicle = |m: f64, crush: f64, energy: f64| V2vVehicle {
            mass_kg: m,
            delta_v_mps: (1.0 + e) * vr * mu / m,
            peak_decel_mps2: peak * mu / m,
            t_peak_s: t_peak,
            crush_m: crush,
            crush_share: crush / u_max,
            energy_j: energy,
            ebs_mps: libm::sqrt(2.0 * libm::fmax(energy, 0.0) / m),
        };
        let vehicles = [vehicle(m1, u1_max, e1), vehicle(m2, u_max - u1_max, e2)];
        let c_series = if cs > 0.0 { c1 * c2 / cs } else { 0.0 };
        let resultant = Kelvin::from_elements(vr, mu, ks, c_series)
            .ok()
            .and_then(|model| {
                let er = model.restitution()?;
                let dv = [(1.0 + er) * vr * mu / m1, (1.0 + er) * vr * mu / m2];
                Some(V2vResultant {
                    model,
                    restitution: er,
                    restitution_error: er - e,
                    delta_v_mps: dv,
                    delta_v_error_mps: [
                        dv[0] - vehicles[0].delta_v_mps,
                        dv[1] - vehicles[1].delta_v_mps,
                    ],
                })
            });
        Ok(Self {
            rel,
            m: [m1, m2],
            k: [k1, k2],
            c: [c1, c2],
            mu,
            vehicles,
            resultant,
        })
    }

    /// Coefficient of restitution `e = -u'(ts) / vr`.
    pub fn restitution(&self) -> f64 {
        let [_, v_end, _, _, _] = self.rel.end_state();
        -v_end / self.rel.v0()
    }

    /// Separation time `ts` (first return of `F` to zero), s.
    pub fn separation_time(&self) -> f64 {
        self.rel.separation()
    }

    /// Maximum approach `u(tmax)`, m.
    pub fn max_approach(&self) -> f64 {
        self.rel.displacement(self.t_max_approach())
    }

    /// Time of maximum approach `tmax` (`u' = 0`, both vehicles at the
    /// common velocity), s.
    pub fn t_max_approach(&self) -> f64 {
        self.rel.tm().unwrap_or(f64::NAN)
    }

    /// Closing speed `vr`, m/s.
    pub fn closing_speed(&self) -> f64 {
        self.rel.v0()
    }

    /// Reduced mass `mu = m1 m2/(m1 + m2)`, kg.
    pub fn reduced_mass(&self) -> f64 {
        self.mu
    }

    /// Contact force `F(t)`, N (0 outside the contact).
    pub fn force(&self, t: f64) -> f64 {
        self.mu * self.rel.decel(t)
    }

    /// `(k_i, c_i)` of vehicle 1 and 2: N/m, N s/m.
    pub fn elements(&self) -> [(f64, f64); 2] {
        let [k1, k2] = self.k;
        let [c1, c2] = self.c;
        [(k1, c1), (k2, c2)]
    }

    /// Vehicle 1's figures.
    pub fn vehicle1(&self) -> V2vVehicle {
        let [v, _] = self.vehicles;
        v
    }

    /// Vehicle 2's figures.
    pub fn vehicle2(&self) -> V2vVehicle {
        let [_, v] = self.vehicles;
        v
    }

    /// Both vehicles' figures.
    pub fn vehicles(&self) -> [V2vVehicle; 2] {
        self.vehicles
    }

    /// Vehicle 1's pulse `F / m1` ([`V2vPulse`]).
    pub fn pulse1(&self) -> V2vPulse {
        let [m1, _] = self.m;
        V2vPulse {
            rel: self.rel,
            gamma: self.mu / m1,
        }
    }

    /// Vehicle 2's pulse `F / m2`.
    pub fn pulse2(&self) -> V2vPulse {
        let [_, m2] = self.m;
        V2vPulse {
            rel: self.rel,
            gamma: self.mu / m2,
        }
    }

    /// The relative motion `u` as a pulse (`F / mu`, impact speed `vr`).
    pub fn relative(&self) -> V2vPulse {
        V2vPulse {
            rel: self.rel,
            gamma: 1.0,
        }
    }

    /// The resultant-Kelvin approximation and its errors; `None` when the
    /// resultant element is not an underdamped Kelvin model.
    pub fn resultant(&self) -> Option<V2vResultant> {
        self.resultant
    }
}

impl V2vPulse {
    /// The factor `mu / m_i` from the relative motion to this pulse.
    pub fn scale(&self) -> f64 {
        self.gamma
    }

    /// Time of the peak deceleration, s.
    pub fn t_peak(&self) -> f64 {
        self.rel.peak().1
    }
}

impl PulseModel for V2vPulse {
    fn decel(&self, t: f64) -> f64 {
        self.gamma * self.rel.decel(t)
    }
    fn delta_v(&self, t: f64) -> f64 {
        self.gamma * self.rel.delta_v(t)
    }
    fn vehicle_displacement(&self, t: f64) -> f64 {
        self.gamma * self.rel.displacement(t)
    }
    fn sled_displacement(&self, t: f64) -> f64 {
        self.gamma * self.rel.sled(t)
    }
    fn impact_speed(&self) -> f64 {
        self.gamma * self.rel.v0()
    }
    fn duration(&self) -> f64 {
        self.rel.separation()
    }
    fn total_delta_v(&self) -> f64 {
        let [_, _, _, dv, _] = self.rel.end_state();
        self.gamma * dv
    }
    fn peak_decel(&self) -> f64 {
        self.gamma * self.rel.peak().0
    }
    fn dynamic_crush(&self) -> Option<f64> {
        self.rel.tm().map(|t| self.gamma * self.rel.displacement(t))
    }
    fn t_dynamic_crush(&self) -> Option<f64> {
        self.rel.tm()
    }
    fn starts_with_step(&self) -> bool {
        self.rel.decel(0.0) > 0.0
    }
    fn ends_with_step(&self) -> bool {
        false
    }
    fn separation_time(&self) -> Option<f64> {
        Some(self.rel.separation())
    }
    fn restitution(&self) -> Option<f64> {
        let [_, v_end, _, _, _] = self.rel.end_state();
        Some(-v_end / self.rel.v0())
    }
}
