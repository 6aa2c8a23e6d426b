//! `immunity`: the velocity–displacement immunity box.

use super::param::fire_algorithm;
use super::{FireAlgorithm, SensingInput};

fire_algorithm! {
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
    pub struct Immunity: AlgorithmKind::Immunity {
        params {
            VELOCITY velocity: MetrePerSecond = 1.6, 0.01 ..= 20.0,
                "velocity edge of the immunity box" symbol "v_box" => velocity_mps;
            TRAVEL travel: Metre = 0.020, 0.001 ..= 1.0,
                "travel edge of the immunity box" symbol "s_box" => travel_m;
        }
        state {
            /// The travel edge was passed in this event.
            spent: bool = false,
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
