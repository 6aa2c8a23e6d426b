//! Verdicts: an event's class, its RTTF and a fire time in; on time, late,
//! missed, ok, false fire or late fire out (docs/method.md section 8).
//!
//! The margin is `rttf_s - fire_s` (positive: early). With a tolerance `T`
//! (default 0: there is no allowance in practice):
//!
//! | class | no fire | `fire <= rttf + T` | `fire > rttf + T` |
//! |---|---|---|---|
//! | must | `missed` | `on-time` | `late` |
//! | no | `ok` | `false-fire` | `false-fire` |
//! | may | `ok` | `ok` | `late-fire` |
//!
//! An event whose occupant never reaches the clearance in the record has
//! no RTTF: a fire is then on time (must) or ok (may), since the bag is
//! never needed by the criterion. A negative RTTF makes every fire late.

use serde::Serialize;

use super::class::Class;

/// An event's verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// Must-fire, fired at or before the RTTF (plus the tolerance).
    OnTime,
    /// Must-fire, fired after it.
    Late,
    /// Must-fire, did not fire.
    Missed,
    /// No-fire that did not fire, or may-fire that did not or did on time.
    Ok,
    /// No-fire that fired.
    FalseFire,
    /// May-fire that fired after the RTTF (a late bag harms).
    LateFire,
}

impl Verdict {
    /// The report's word: `on-time`, `late`, `missed`, `ok`, `false-fire`,
    /// `late-fire`.
    pub const fn name(self) -> &'static str {
        match self {
            Verdict::OnTime => "on-time",
            Verdict::Late => "late",
            Verdict::Missed => "missed",
            Verdict::Ok => "ok",
            Verdict::FalseFire => "false-fire",
            Verdict::LateFire => "late-fire",
        }
    }

    /// Whether the verdict fails a calibration (exit status 1):
    /// `false-fire`, `missed` or `late`.
    pub const fn fails(self) -> bool {
        matches!(self, Verdict::FalseFire | Verdict::Missed | Verdict::Late)
    }

    /// How bad the verdict is within its class (0 best).
    const fn rank(self) -> u8 {
        match self {
            Verdict::OnTime | Verdict::Ok => 0,
            Verdict::Late | Verdict::FalseFire | Verdict::LateFire => 1,
            Verdict::Missed => 2,
        }
    }
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The verdict for `class` with RTTF `rttf_s` and fire time `fire_s` (s
/// from time zero), tolerance `tolerance_s`.
pub fn judge(class: Class, rttf_s: Option<f64>, fire_s: Option<f64>, tolerance_s: f64) -> Verdict {
    let on_time = |fire: f64| rttf_s.is_none_or(|r| fire <= r + tolerance_s);
    match (class, fire_s) {
        (Class::Must, None) => Verdict::Missed,
        (Class::Must, Some(f)) if on_time(f) => Verdict::OnTime,
        (Class::Must, Some(_)) => Verdict::Late,
        (Class::No | Class::May, None) => Verdict::Ok,
        (Class::No, Some(_)) => Verdict::FalseFire,
        (Class::May, Some(f)) if on_time(f) => Verdict::Ok,
        (Class::May, Some(_)) => Verdict::LateFire,
    }
}

/// One fire time judged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Outcome {
    /// Fire time, s from time zero; `None`: no fire.
    pub fire_s: Option<f64>,
    /// `rttf - fire`, s; `None` without a fire or an RTTF.
    pub margin_s: Option<f64>,
    /// The verdict.
    pub verdict: Verdict,
}

impl Outcome {
    /// Judges `fire_s` (see [`judge`]).
    pub fn new(class: Class, rttf_s: Option<f64>, fire_s: Option<f64>, tolerance_s: f64) -> Self {
        Self {
            fire_s,
            margin_s: rttf_s.zip(fire_s).map(|(r, f)| r - f),
            verdict: judge(class, rttf_s, fire_s, tolerance_s),
        }
    }

    /// Whether `self` is a worse case than `other` for an event of `class`:
    /// a worse verdict; with the same verdict, a smaller margin (a no-fire
    /// event: an earlier fire; a fire is worse than none in a class where
    /// both are fine).
    pub fn worse_than(&self, other: &Outcome, class: Class) -> bool {
        let (a, b) = (self.verdict.rank(), other.verdict.rank());
        if a != b {
            return a > b;
        }
        match class {
            Class::No => match (self.fire_s, other.fire_s) {
                (Some(x), Some(y)) => x < y,
                (Some(_), None) => true,
                _ => false,
            },
            Class::Must | Class::May => {
                let m = |o: &Outcome| o.margin_s.unwrap_or(f64::INFINITY);
                m(self) < m(other)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MS: f64 = 1e-3;

    #[test]
    fn the_verdict_table() {
        let r = Some(20.0 * MS);
        assert_eq!(judge(Class::Must, r, Some(19.0 * MS), 0.0), Verdict::OnTime);
        assert_eq!(judge(Class::Must, r, Some(20.0 * MS), 0.0), Verdict::OnTime); // exactly at the RTTF
        assert_eq!(judge(Class::Must, r, Some(20.1 * MS), 0.0), Verdict::Late);
        assert_eq!(
            judge(Class::Must, r, Some(20.1 * MS), 0.2 * MS),
            Verdict::OnTime
        );
        assert_eq!(judge(Class::Must, r, None, 0.0), Verdict::Missed);
        assert_eq!(judge(Class::No, r, None, 0.0), Verdict::Ok);
        assert_eq!(
            judge(Class::No, r, Some(90.0 * MS), 0.0),
            Verdict::FalseFire
        );
        assert_eq!(judge(Class::May, r, None, 0.0), Verdict::Ok);
        assert_eq!(judge(Class::May, r, Some(10.0 * MS), 0.0), Verdict::Ok);
        assert_eq!(
            judge(Class::May, r, Some(25.0 * MS), 0.0),
            Verdict::LateFire
        );
    }

    #[test]
    fn a_negative_rttf_makes_every_fire_late() {
        let r = Some(-5.0 * MS);
        assert_eq!(judge(Class::Must, r, Some(0.0), 0.0), Verdict::Late);
        let o = Outcome::new(Class::Must, r, Some(0.0), 0.0);
        assert_eq!(o.margin_s, Some(-5.0 * MS));
    }

    #[test]
    fn without_an_rttf_a_fire_is_on_time() {
        assert_eq!(judge(Class::Must, None, Some(1.0), 0.0), Verdict::OnTime);
        assert_eq!(judge(Class::May, None, Some(1.0), 0.0), Verdict::Ok);
        assert_eq!(
            Outcome::new(Class::Must, None, Some(1.0), 0.0).margin_s,
            None
        );
    }

    #[test]
    fn worst_case_ordering() {
        let r = Some(20.0 * MS);
        let o = |c, f: Option<f64>| Outcome::new(c, r, f.map(|x| x * MS), 0.0);
        assert!(o(Class::Must, None).worse_than(&o(Class::Must, Some(30.0)), Class::Must));
        assert!(o(Class::Must, Some(30.0)).worse_than(&o(Class::Must, Some(25.0)), Class::Must));
        assert!(o(Class::Must, Some(19.0)).worse_than(&o(Class::Must, Some(10.0)), Class::Must));
        assert!(o(Class::No, Some(10.0)).worse_than(&o(Class::No, Some(50.0)), Class::No));
        assert!(o(Class::No, Some(50.0)).worse_than(&o(Class::No, None), Class::No));
        assert!(o(Class::May, Some(10.0)).worse_than(&o(Class::May, None), Class::May));
        assert!(o(Class::May, Some(30.0)).worse_than(&o(Class::May, Some(10.0)), Class::May));
    }
}

#[cfg(test)]
mod proptests {
    use super::*;
    use proptest::prelude::*;

    fn class() -> impl Strategy<Value = Class> {
        prop_oneof![Just(Class::Must), Just(Class::No), Just(Class::May)]
    }

    proptest! {
        /// Delaying a fire (or losing it) never makes an event's verdict
        /// better, nor its margin larger.
        #[test]
        fn a_later_fire_never_improves_the_verdict(
            class in class(),
            rttf in proptest::option::of(-0.05f64..0.1),
            fire in proptest::option::of(0.0f64..0.2),
            delay in 0.0f64..0.1,
            lose in any::<bool>(),
            tol in 0.0f64..0.002,
        ) {
            let a = Outcome::new(class, rttf, fire, tol);
            let later = if lose { None } else { fire.map(|f| f + delay) };
            let b = Outcome::new(class, rttf, later, tol);
            if class == Class::No || (class == Class::May && lose) {
                // Losing a fire is the one change that can help a no-fire
                // or may-fire event; a later fire is still a false fire.
                prop_assert!(lose || b.verdict == a.verdict);
            } else {
                prop_assert!(b.verdict.rank() >= a.verdict.rank(), "{a:?} -> {b:?}");
                if let (Some(x), Some(y)) = (a.margin_s, b.margin_s) {
                    prop_assert!(y <= x);
                }
            }
        }
    }
}
