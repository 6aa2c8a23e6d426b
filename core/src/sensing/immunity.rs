//! `immunity`: the velocity–displacement immunity box.

use super::params::{AlgorithmKind, Param, ParamError, Unit, check, defaults};
use super::{FireAlgorithm, SensingInput};

const VELOCITY: usize = 0;
const TRAVEL: usize = 1;

/// `immunity`: fire when the state `(s, dv)` leaves the immunity box
/// `s < s_box, dv < v_box` through its velocity edge.
///
/// ```text
/// fire  <=>  dv >= v_box  and  s < s_box
/// ```
///
/// Misuse and no-fire events (rough road, hammer blows, low-speed
/// barriers) trace a path in the `(s, dv)` plane that stays inside the box
/// or leaves it through the travel edge `s = s_box`: they build velocity
/// slowly for the travel they make. A severe crash gains velocity before
/// the occupant has moved much and leaves through the velocity edge. Once
/// the travel edge is passed the algorithm never fires in that event, even
/// if `s` falls back (it does only while the vehicle speeds up).
/// Along a pulse of a given shape and stiffness, `dv` grows as
/// `v0^(1/3) s^(2/3)` early on (for the sine, `dv ~ v0 w^2 t^2 / 2`,
/// `s ~ v0 w^2 t^3 / 6`), so the box edge separates impact speeds.
///
/// | parameter | unit | default | range | what |
/// |---|---|---|---|---|
/// | `velocity` | m/s | 1.6 | 0.01 to 20 | velocity edge of the box, `v_box` |
/// | `travel` | m | 0.020 | 0.001 to 1 | travel edge of the box, `s_box` |
///
/// The defaults separate the README's 14 mph spring-mass barrier test
/// (`c = 10 in`: leaves at `dv = 1.6` m/s with `s = 16` mm, at 29.7 ms,
/// before its RTTF of 30.8 ms) from the 8 mph test of the same stiffness
/// (`s = 22` mm when `dv = 1.6` m/s): an illustration, not a calibration.
///
/// Good: no history, two comparisons; immune by construction to anything
/// that moves the occupant slowly, and insensitive to a short blow, which
/// brings little `dv`. Bad: a soft must-fire crash (a pole, an offset
/// deformable barrier, an underride) also builds velocity slowly and
/// leaves through the travel edge: never fired; the box is calibrated per
/// vehicle and is usually combined with another algorithm (fire on the
/// other only while outside the box) rather than used alone.
///
/// ```
/// use rttf_core::sensing::{FireAlgorithm, Immunity, SensingInput};
/// let mut a = Immunity::new(1.6, 0.020).unwrap();
/// assert!(!a.decide(&SensingInput::at(300, 1e-4, 100.0, 1.5, 0.010))); // inside
/// assert!(a.decide(&SensingInput::at(310, 1e-4, 100.0, 1.6, 0.012))); // velocity edge
/// assert!(!a.decide(&SensingInput::at(400, 1e-4, 100.0, 2.0, 0.025))); // past the travel edge
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Immunity {
    p: [f32; 2],
    /// The travel edge was passed in this event.
    spent: bool,
}

impl Immunity {
    /// The parameter table (SI units).
    pub const PARAMS: [Param; 2] = [
        Param {
            name: "velocity",
            unit: Unit::MetrePerSecond,
            default: 1.6,
            min: 0.01,
            max: 20.0,
            doc: "velocity edge of the immunity box",
        },
        Param {
            name: "travel",
            unit: Unit::Metre,
            default: 0.020,
            min: 0.001,
            max: 1.0,
            doc: "travel edge of the immunity box",
        },
    ];

    /// `immunity` with the box's velocity edge (m/s) and travel edge (m),
    /// checked against [`Immunity::PARAMS`].
    pub fn new(velocity_mps: f32, travel_m: f32) -> Result<Self, ParamError> {
        let k = AlgorithmKind::Immunity;
        Ok(Self {
            p: [
                check(k, VELOCITY, velocity_mps)?,
                check(k, TRAVEL, travel_m)?,
            ],
            spent: false,
        })
    }

    /// The velocity edge, m/s.
    pub fn velocity_mps(&self) -> f32 {
        self.p[VELOCITY]
    }

    /// The travel edge, m.
    pub fn travel_m(&self) -> f32 {
        self.p[TRAVEL]
    }

    pub(crate) fn values(&self) -> &[f32] {
        &self.p
    }

    pub(crate) fn set_value(&mut self, i: usize, value: f32) {
        if let Some(x) = self.p.get_mut(i) {
            *x = value;
        }
        self.spent = false;
    }
}

impl Default for Immunity {
    fn default() -> Self {
        Self {
            p: defaults(&Self::PARAMS),
            spent: false,
        }
    }
}

impl FireAlgorithm for Immunity {
    fn reset(&mut self) {
        self.spent = false;
    }

    fn decide(&mut self, input: &SensingInput) -> bool {
        // `!(s < edge)`: a NaN travel spends the box too (no fire on it).
        if !(input.travel_m < self.p[TRAVEL]) {
            self.spent = true;
        }
        !self.spent && input.delta_v_mps >= self.p[VELOCITY]
    }
}
