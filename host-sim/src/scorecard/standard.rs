//! The standard test matrix of one vehicle (`rttf-sim matrix`).
//!
//! # The vehicle
//!
//! A vehicle is a lumped front structure against a rigid barrier
//! (docs/method.md section 7): a Kelvin element (natural frequency `wn`,
//! damping factor `z`) while it loads, to the dynamic crush at `tm`, then
//! a stiffer elastic unloading that returns the chosen restitution `e`:
//!
//! ```text
//! loading   x(t) = (v0/wd) exp(-z wn t) sin(wd t),  d = wn^2 x + 2 z wn x',  wd tm = acos z
//! unloading d(t) = d_m cos(wu (t - tm)),  0 <= t - tm <= pi / (2 wu),  wu = d_m / (e v0)
//! ```
//!
//! with `d_m = wn^2 c` the deceleration at `tm` (continuous), so that the
//! vehicle leaves the barrier at `-e v0` and the total velocity change is
//! `(1 + e) v0`. The structure is **linear**: `wn` and `z` do not depend
//! on the speed, so `tm` is the same at every speed and `c` scales with
//! `v0`, and so does the whole pulse (`a'(t) = (v'/v) a(t)`).
//!
//! A barrier test (`v0`, `c`, `tm`) identifies the element by the
//! chapter's Kelvin fit: its `tc/tm = c / (v0 tm)` gives `z` (one root),
//! then `wn = acos(z) / (tm sqrt(1 - z^2))`. A test with `tc/tm >= 2/pi`
//! (0.637) is a spring-mass (`z = 0`), and then, as the chapter does, `c`
//! and `v0` give `wn = v0 / c`.
//!
//! **The default vehicle** is fitted so to the real NCAP test NHTSA 10146
//! (2018 Toyota Camry, 56 km/h full frontal; the rear-seat crossmember
//! channel, as `rttf-sim evaluate` picks and reads it): `v0 = 15.858` m/s,
//! `c = 750.8` mm at `tm = 74.17` ms, `tc/tm = 0.638`, restitution 0.158.
//! Its `tc/tm` is that of a spring-mass, so `z = 0` and
//! `wn = v0 / c = 21.12` rad/s (3.36 Hz). At the test's 57.09 km/h the
//! model reaches 127 mm at 48.41 ms, RTTF 18.41 ms, against the real
//! pulse's 47.34 ms and 17.34 ms: **1.07 ms later** (the real pulse is
//! front-loaded against a sine of the same `c`). `rttf-sim matrix --from
//! FILE` scales a real recorded pulse instead, which keeps its shape.
//!
//! # The events
//!
//! | events | class | source |
//! |---|---|---|
//! | rigid barrier 8, 9 mph | no | the vehicle; restitution 0.30 (**assumption**: low-speed tests rebound more, the issue's 0.1 to 0.4) |
//! | rigid barrier 10, 11, 12, 13 mph | may | the vehicle; restitution from 0.30 at 8 mph to the test's at 35 mph, linear in speed (**assumption**) |
//! | rigid barrier 14, 16, 20, 25, 30, 35 mph | must | the vehicle, the same restitution rule |
//! | 30° angled barrier, 25 mph | must (soft) | the vehicle at the longitudinal speed `v0 cos 30°` with `wn x 0.75` (**assumption**: one rail loaded) |
//! | centre pole, 20 mph | must (soft) | haversine over 110 ms, total dv `1.1 v0` (**assumption**: a soft start while the bumper wraps the pole) |
//! | offset deformable barrier, 40 mph | must (soft) | haversine over 130 ms, total dv `1.1 v0` (**assumption**: the deformable face's soft start) |
//! | rough road | no (misuse) | 3 g at 15 Hz plus 2 g at 40 Hz for the whole record (**assumption**) |
//! | pothole | no (misuse) | halfsine 10 g over 15 ms, then the wheel's 6 g re-acceleration over 25 ms (**assumption**) |
//! | curb strike | no (misuse) | halfsine 12 g over 20 ms, dv 1.5 m/s (**assumption**) |
//! | hammer blow | no (misuse) | halfsine 100 g over 1 ms at 20 ms, then a 400 Hz ring of 40 g decaying in 5 ms (**assumption**) |
//! | door slam | no (misuse) | 40 g at 150 Hz decaying in 10 ms (**assumption**) |
//!
//! # The requirement of each event (`--requirement field|unbelted`)
//!
//! `field` (the default) gives each event the occupant the field judges
//! that crash by, in the matrix's `occupant` column (sources in
//! docs/method.md section 8.1):
//!
//! | events | occupant | source |
//! |---|---|---|
//! | rigid barrier 14 to 25 mph, 30° angled 25 mph | unbelted | FMVSS 208 S5.1.2 / S14 / S15: unbelted rigid barrier 32 to 40 km/h (20 to 25 mph), head-on and at ±30°; 14 and 16 mph, below its range, judged as its lowest (**assumption**); the one angled event stands for +30° and -30° (a longitudinal sensor sees the same pulse) |
//! | may-fire barriers 10 to 13 mph | unbelted | as the low-speed must-fire events (**assumption**) |
//! | rigid barrier 30, 35 mph | belted, [`FIELD_BELTED`] | FMVSS 208 S5.1.1 / S14.5: belted rigid barrier up to 56 km/h; US NCAP: 56 km/h (35 mph) full frontal, belted |
//! | offset deformable barrier 40 mph | belted | IIHS moderate overlap and Euro NCAP ODB: 64 km/h (40 mph), belted |
//! | centre pole 20 mph | unbelted | no regulation; a development test at the unbelted tests' speed, judged as they are (**assumption**) |
//! | no-fire barriers, misuse | none (blank) | a no-fire event has no requirement |
//!
//! The belted occupant's restraint is an **assumption**: the Camry driver's,
//! identified on NHTSA 10146 (`rttf-sim occupant v10146.EV5 --until 80ms`:
//! slack 0 mm at its bound, pretensioned; 7.847 Hz; damping not fitted),
//! written `belted:slack=0m,frequency=7.85Hz,damping=0`. The matrix file says so in
//! its header. `unbelted` writes today's matrix, byte for byte: no
//! `occupant` column, every event judged by the command's `--occupant`.
//!
//! The misuse speeds in the matrix are 0 (they are classed by the matrix,
//! not by speed). Every record is 300 ms at 10 kHz from time zero (3000
//! samples), SAE J211 signs, written as canonical CSV with its parameters.

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::{Path, PathBuf};

use anyhow::Context as _;
use rttf_core::models::{Model, ModelKind, PulseModel};
use rttf_core::units::{G0, MPH};

use super::class::Class;
use crate::occupant_spec::OccupantSpec;

/// The belted occupant of the field requirement, as `--occupant` writes it
/// (an assumption: the Camry driver's restraint, module docs).
pub const FIELD_BELTED: &str = "belted:slack=0m,frequency=7.85Hz,damping=0";

/// What the matrix's header says of the field requirement.
pub const FIELD_NOTE: &str = "requirement: field practice (docs/method.md section 8.1): unbelted rigid barrier to 25 mph at 0 and 30 deg (FMVSS 208 unbelted, 32-40 km/h), belted at 30 and 35 mph full frontal (FMVSS 208 belted to 56 km/h, US NCAP 56 km/h) and the 40 mph ODB (IIHS / Euro NCAP 64 km/h); no-fire and misuse events have none";

/// What the header says of the belted restraint.
pub const FIELD_BELTED_NOTE: &str = "belted = belted:slack=0m,frequency=7.85Hz,damping=0, an assumption: the Camry driver's restraint identified on NHTSA 10146 (rttf-sim occupant v10146.EV5 --until 80ms: slack 0 mm, 7.847 Hz, damping not fitted)";

/// The requirement a standard matrix gives its events (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum RequirementSet {
    /// Each event's occupant as the field judges that crash.
    #[default]
    Field,
    /// No `occupant` column: every event the command's `--occupant`
    /// (today's matrix).
    Unbelted,
}

/// The occupant the field requirement gives `event` (module docs): `None`
/// for a no-fire event.
pub fn field_occupant(event: &StandardEvent) -> Option<OccupantSpec> {
    if event.class == Class::No {
        return None;
    }
    let belted =
        event.mode == "odb" || (event.mode == "barrier" && event.impact_speed_mps > 25.5 * MPH);
    Some(if belted {
        FIELD_BELTED.parse().unwrap_or_default()
    } else {
        OccupantSpec::Unbelted
    })
}

/// Gives each event its occupant under `set`.
pub fn apply_requirement(events: &mut [StandardEvent], set: RequirementSet) {
    for e in events {
        e.occupant = match set {
            RequirementSet::Field => field_occupant(e),
            RequirementSet::Unbelted => None,
        };
    }
}

/// NHTSA 10146, read by `rttf-sim evaluate` (rear-seat crossmember):
/// impact speed, m/s.
pub const CAMRY_V0_MPS: f64 = 15.858;
/// ... dynamic crush, m.
pub const CAMRY_CRUSH_M: f64 = 0.7508;
/// ... time of dynamic crush, s.
pub const CAMRY_TM_S: f64 = 0.07417;
/// ... restitution.
pub const CAMRY_RESTITUTION: f64 = 0.158;
/// ... the real pulse's RTTF (127 mm, 30 ms), s.
pub const CAMRY_RTTF_S: f64 = 0.01734;

/// Restitution of the 8 mph no-fire barrier (assumption, module docs).
pub const LOW_SPEED_RESTITUTION: f64 = 0.30;

/// A vehicle's front structure (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vehicle {
    /// Natural frequency of the loading element, rad/s.
    pub wn: f64,
    /// Damping factor of the loading element.
    pub z: f64,
    /// Restitution at 35 mph.
    pub restitution: f64,
    /// Restitution at 8 mph.
    pub low_speed_restitution: f64,
}

impl Vehicle {
    /// The default: fitted to NHTSA 10146 (module docs).
    pub fn camry_10146() -> Self {
        Self::from_barrier(CAMRY_V0_MPS, CAMRY_CRUSH_M, CAMRY_TM_S, CAMRY_RESTITUTION).unwrap_or(
            Self {
                wn: CAMRY_V0_MPS / CAMRY_CRUSH_M,
                z: 0.0,
                restitution: CAMRY_RESTITUTION,
                low_speed_restitution: LOW_SPEED_RESTITUTION,
            },
        )
    }

    /// The Kelvin fit of a barrier test: impact speed (m/s), dynamic crush
    /// (m) and its time (s), and the test's restitution.
    pub fn from_barrier(v0: f64, c: f64, tm: f64, restitution: f64) -> anyhow::Result<Self> {
        if !(v0 > 0.0 && c > 0.0 && tm > 0.0 && v0.is_finite() && c.is_finite() && tm.is_finite()) {
            anyhow::bail!("the barrier test needs positive v0, crush and tm");
        }
        check_restitution(restitution)?;
        let r = c / (v0 * tm);
        let ratio = |z: f64| {
            let s = (1.0 - z * z).sqrt();
            s * (-z * z.acos() / s).exp() / z.acos()
        };
        let (z, wn) = if r >= 2.0 / PI {
            (0.0, v0 / c)
        } else if r <= 1.0 / std::f64::consts::E + 1e-6 {
            anyhow::bail!(
                "tc/tm = {r:.3} is below 1/e = 0.368: no Kelvin element has so rear-loaded a crush"
            );
        } else {
            // ratio falls monotonically from 2/pi at z = 0 towards 1/e.
            let (mut lo, mut hi) = (0.0_f64, 1.0 - 1e-12);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if ratio(mid) > r {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let z = 0.5 * (lo + hi);
            (z, z.acos() / (tm * (1.0 - z * z).sqrt()))
        };
        Ok(Self {
            wn,
            z,
            restitution,
            low_speed_restitution: LOW_SPEED_RESTITUTION,
        })
    }

    /// From structural parameters: natural frequency (Hz), damping factor.
    pub fn from_structure(frequency_hz: f64, z: f64, restitution: f64) -> anyhow::Result<Self> {
        if !(frequency_hz > 0.0 && frequency_hz.is_finite() && (0.0..1.0).contains(&z)) {
            anyhow::bail!("a structure needs a positive frequency and a damping factor in [0, 1)");
        }
        check_restitution(restitution)?;
        Ok(Self {
            wn: 2.0 * PI * frequency_hz,
            z,
            restitution,
            low_speed_restitution: LOW_SPEED_RESTITUTION,
        })
    }

    /// The restitution at impact speed `v0` (m/s): linear in speed from
    /// the low-speed value at 8 mph to the test's at 35 mph, held beyond.
    pub fn restitution_at(&self, v0: f64) -> f64 {
        let f = ((v0 / MPH - 8.0) / (35.0 - 8.0)).clamp(0.0, 1.0);
        self.low_speed_restitution + (self.restitution - self.low_speed_restitution) * f
    }

    /// The rigid-barrier pulse at impact speed `v0` (m/s).
    pub fn barrier(&self, v0: f64) -> BarrierPulse {
        BarrierPulse::new(v0, self.wn, self.z, self.restitution_at(v0))
    }
}

fn check_restitution(e: f64) -> anyhow::Result<()> {
    if !(e > 0.0 && e <= 1.0) {
        anyhow::bail!("restitution must be in (0, 1], not {e}");
    }
    Ok(())
}

/// A Kelvin loading and elastic unloading pulse (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BarrierPulse {
    /// Impact speed, m/s.
    pub v0: f64,
    wn: f64,
    z: f64,
    wd: f64,
    /// Time of dynamic crush, s.
    pub tm: f64,
    /// Dynamic crush, m.
    pub crush: f64,
    d_m: f64,
    wu: f64,
    /// End of the pulse (the vehicle leaves the barrier), s.
    pub t_end: f64,
    /// Restitution.
    pub restitution: f64,
}

impl BarrierPulse {
    /// The pulse at `v0` of the element `(wn, z)` unloading to restitution `e`.
    pub fn new(v0: f64, wn: f64, z: f64, e: f64) -> Self {
        let wd = wn * (1.0 - z * z).sqrt();
        let tm = z.acos() / wd;
        let crush = v0 / wd * (-z * wn * tm).exp() * (wd * tm).sin();
        let d_m = wn * wn * crush;
        let wu = d_m / (e * v0);
        Self {
            v0,
            wn,
            z,
            wd,
            tm,
            crush,
            d_m,
            wu,
            t_end: tm + FRAC_PI_2 / wu,
            restitution: e,
        }
    }

    /// Deceleration at `t`, m/s^2 (positive slowing).
    pub fn decel(&self, t: f64) -> f64 {
        if t < 0.0 || t > self.t_end {
            0.0
        } else if t <= self.tm {
            let ex = (-self.z * self.wn * t).exp();
            let (s, c) = (self.wd * t).sin_cos();
            let x = self.v0 / self.wd * ex * s;
            let xd = self.v0 * ex * (c - self.z * self.wn / self.wd * s);
            self.wn * self.wn * x + 2.0 * self.z * self.wn * xd
        } else {
            self.d_m * (self.wu * (t - self.tm)).cos()
        }
    }
}

/// One event of the standard matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct StandardEvent {
    /// File name (in `events/`), without the folder.
    pub name: String,
    /// Mode.
    pub mode: &'static str,
    /// Impact speed, m/s (0 for misuse).
    pub impact_speed_mps: f64,
    /// Class.
    pub class: Class,
    /// What it is and where its parameters come from.
    pub note: String,
    /// Decelerations (positive slowing), m/s^2, from time zero.
    pub decel_mps2: Vec<f64>,
    /// The occupant of its requirement (the matrix's `occupant` cell);
    /// `None`: blank, the command's `--occupant`.
    pub occupant: Option<OccupantSpec>,
}

/// Speeds (mph) and classes of the barrier events.
pub const BARRIERS: [(f64, Class); 12] = [
    (8.0, Class::No),
    (9.0, Class::No),
    (10.0, Class::May),
    (11.0, Class::May),
    (12.0, Class::May),
    (13.0, Class::May),
    (14.0, Class::Must),
    (16.0, Class::Must),
    (20.0, Class::Must),
    (25.0, Class::Must),
    (30.0, Class::Must),
    (35.0, Class::Must),
];

/// Where the barrier pulses come from.
#[derive(Clone, Debug)]
pub enum BarrierSource {
    /// The vehicle model.
    Model,
    /// A recorded pulse scaled by speed as a linear structure: its
    /// decelerations from time zero (m/s^2), period (s), impact speed (m/s)
    /// and name.
    Recorded {
        /// Decelerations from time zero, m/s^2.
        decel_mps2: Vec<f64>,
        /// Period, s.
        period_s: f64,
        /// Impact speed, m/s.
        v0_mps: f64,
        /// The file.
        name: String,
    },
}

fn sample(n: usize, period: f64, f: impl Fn(f64) -> f64) -> Vec<f64> {
    (0..n).map(|i| f(i as f64 * period)).collect()
}

fn halfsine(t: f64, t0: f64, len: f64, peak: f64) -> f64 {
    if t >= t0 && t <= t0 + len {
        peak * (PI * (t - t0) / len).sin()
    } else {
        0.0
    }
}

fn model_decel(kind: ModelKind, dv: f64, duration: f64) -> anyhow::Result<Model> {
    Model::from_delta_v_duration(kind, dv, duration).map_err(|e| anyhow::anyhow!("{kind}: {e}"))
}

/// A misuse pulse's deceleration in time.
type Shape = Box<dyn Fn(f64) -> f64>;

/// The standard matrix's events for `vehicle`, `samples` at `period_s`.
pub fn events(
    vehicle: &Vehicle,
    barriers: &BarrierSource,
    samples: usize,
    period_s: f64,
) -> anyhow::Result<Vec<StandardEvent>> {
    let n = samples;
    let mut out = Vec::new();
    for (mph, class) in BARRIERS {
        let v0 = mph * MPH;
        let (decel, note) = match barriers {
            BarrierSource::Model => {
                let p = vehicle.barrier(v0);
                (
                    sample(n, period_s, |t| p.decel(t)),
                    format!(
                        "rigid barrier {mph} mph, vehicle model: c {:.1} mm at tm {:.2} ms, restitution {:.3}",
                        p.crush * 1e3,
                        p.tm * 1e3,
                        p.restitution
                    ),
                )
            }
            BarrierSource::Recorded {
                decel_mps2,
                period_s: rec_period,
                v0_mps,
                name,
            } => {
                let k = v0 / v0_mps;
                let decel = sample(n, period_s, |t| {
                    let pos = t / rec_period;
                    let i = pos.floor() as usize;
                    let f = pos - i as f64;
                    match (decel_mps2.get(i), decel_mps2.get(i + 1)) {
                        (Some(&a), Some(&b)) => k * (a + (b - a) * f),
                        (Some(&a), None) => k * a,
                        _ => 0.0,
                    }
                });
                (
                    decel,
                    format!(
                        "rigid barrier {mph} mph: {name} scaled by speed as a linear structure, a' = {k:.4} a"
                    ),
                )
            }
        };
        out.push(StandardEvent {
            name: format!("barrier_{mph:02}mph.csv"),
            mode: "barrier",
            impact_speed_mps: v0,
            class,
            note,
            decel_mps2: decel,
            occupant: None,
        });
    }
    // Soft must-fire crashes.
    let angle_v0 = 25.0 * MPH;
    let vx = angle_v0 * (PI / 6.0).cos();
    let angle = BarrierPulse::new(vx, vehicle.wn * 0.75, vehicle.z, vehicle.restitution_at(vx));
    out.push(StandardEvent {
        name: "angle30_25mph.csv".into(),
        mode: "angle",
        impact_speed_mps: vx,
        class: Class::Must,
        note: format!(
            "30 deg angled barrier 25 mph: longitudinal {vx:.3} m/s, the vehicle with wn x 0.75 (assumption)"
        ),
        decel_mps2: sample(n, period_s, |t| angle.decel(t)),
        occupant: None,
    });
    for (name, mode, mph, len, what) in [
        ("pole_20mph.csv", "pole", 20.0, 0.110, "centre pole 20 mph"),
        (
            "odb_40mph.csv",
            "odb",
            40.0,
            0.130,
            "offset deformable barrier 40 mph",
        ),
    ] {
        let v0 = mph * MPH;
        let m = model_decel(ModelKind::Haversine, 1.1 * v0, len)?;
        out.push(StandardEvent {
            name: name.into(),
            mode,
            impact_speed_mps: v0,
            class: Class::Must,
            note: format!(
                "{what}: haversine over {:.0} ms, dv 1.1 v0 (assumption)",
                len * 1e3
            ),
            decel_mps2: sample(n, period_s, |t| m.sampled_decel(t)),
            occupant: None,
        });
    }
    // Misuse.
    let g = G0;
    let misuse: [(&str, &str, Shape); 5] = [
        (
            "misuse_rough_road.csv",
            "rough road: 3 g at 15 Hz + 2 g at 40 Hz (assumption)",
            Box::new(move |t: f64| {
                3.0 * g * (2.0 * PI * 15.0 * t).sin() + 2.0 * g * (2.0 * PI * 40.0 * t).sin()
            }),
        ),
        (
            "misuse_pothole.csv",
            "pothole: halfsine 10 g / 15 ms, then -6 g / 25 ms (assumption)",
            Box::new(move |t: f64| {
                halfsine(t, 0.0, 0.015, 10.0 * g) - halfsine(t, 0.015, 0.025, 6.0 * g)
            }),
        ),
        (
            "misuse_curb_strike.csv",
            "curb strike: halfsine 12 g / 20 ms (assumption)",
            Box::new(move |t: f64| halfsine(t, 0.0, 0.020, 12.0 * g)),
        ),
        (
            "misuse_hammer_blow.csv",
            "hammer blow: halfsine 100 g / 1 ms at 20 ms, 40 g ring at 400 Hz, 5 ms decay (assumption)",
            Box::new(move |t: f64| {
                let ring = if t > 0.021 {
                    40.0 * g * (-(t - 0.021) / 0.005).exp() * (2.0 * PI * 400.0 * (t - 0.021)).sin()
                } else {
                    0.0
                };
                halfsine(t, 0.020, 0.001, 100.0 * g) - ring
            }),
        ),
        (
            "misuse_door_slam.csv",
            "door slam: 40 g at 150 Hz, 10 ms decay (assumption)",
            Box::new(move |t: f64| 40.0 * g * (-t / 0.010).exp() * (2.0 * PI * 150.0 * t).sin()),
        ),
    ];
    for (name, note, f) in misuse {
        out.push(StandardEvent {
            name: name.into(),
            mode: "misuse",
            impact_speed_mps: 0.0,
            class: Class::No,
            note: note.into(),
            decel_mps2: sample(n, period_s, f),
            occupant: None,
        });
    }
    Ok(out)
}

/// What a recorded test's header says of it as a `matrix --from` source.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum BarrierTest {
    /// A full-width rigid barrier test (EV5: `TSTCFN` `VTB`, no offset, no
    /// angle, a rigid flat or load-cell barrier where the header says).
    FullWidthRigid,
    /// The file does not say its test type (CSV, NHTSA TSV, ISO-MME).
    Unknown,
    /// Another test: what the header says instead.
    Other(String),
}

/// Reads the test type from a record's metadata (the EV5 `TEST` and
/// `BARRIER` fields).
pub fn barrier_test(metadata: &[(String, String)]) -> BarrierTest {
    let get = |k: &str| {
        metadata
            .iter()
            .find(|(key, _)| key == k)
            .map(|(_, v)| v.trim().to_ascii_uppercase())
            .filter(|v| !v.is_empty())
    };
    let Some(config) = get("TEST.TSTCFN") else {
        return BarrierTest::Unknown;
    };
    let number = |k: &str| get(k).and_then(|v| v.parse::<f64>().ok());
    let mut not = Vec::new();
    if config != "VTB" {
        not.push(format!(
            "test configuration TSTCFN {config} (a barrier test is VTB, vehicle into barrier)"
        ));
    }
    if let Some(o) = number("TEST.OFFSET").filter(|&o| o != 0.0) {
        not.push(format!("offset OFFSET {o} mm (not full width)"));
    }
    if let Some(a) = number("TEST.IMPANG").filter(|&a| a != 0.0 && a != 360.0) {
        not.push(format!("impact angle IMPANG {a} deg (not head-on)"));
    }
    if let Some(r) = get("BARRIER.BARRIG").filter(|r| r != "R") {
        not.push(format!("barrier rigidity BARRIG {r} (not R, rigid)"));
    }
    if let Some(b) = get("BARRIER.BARSHP").filter(|b| b != "LCB" && b != "FLB") {
        not.push(format!(
            "barrier shape BARSHP {b} (not LCB or FLB, a flat barrier)"
        ));
    }
    if not.is_empty() {
        BarrierTest::FullWidthRigid
    } else {
        BarrierTest::Other(not.join("; "))
    }
}

/// Writes `dir/matrix.csv` and `dir/events/*.csv`; returns the matrix path.
pub fn write(
    dir: &Path,
    events: &[StandardEvent],
    period_s: f64,
    vehicle_note: &str,
) -> anyhow::Result<PathBuf> {
    let ev_dir = dir.join("events");
    std::fs::create_dir_all(&ev_dir)
        .with_context(|| format!("cannot create {}", ev_dir.display()))?;
    let mut w = csv::Writer::from_writer(Vec::new());
    // The occupant column only where an event gives one (the unbelted
    // matrix is today's, byte for byte).
    let with_occupant = events.iter().any(|e| e.occupant.is_some());
    let mut header = vec!["file", "mode", "impact_speed_mps", "class"];
    if with_occupant {
        header.push("occupant");
    }
    header.push("note");
    w.write_record(header)?;
    for e in events {
        let samples: Vec<(String, f64)> = e
            .decel_mps2
            .iter()
            .enumerate()
            .map(|(i, d)| (crate::output::time_text(i as i64, period_s), -d / G0 + 0.0))
            .collect();
        let params = vec![
            ("event", e.note.clone()),
            ("vehicle", vehicle_note.to_string()),
            ("v0_mps", format!("{}", e.impact_speed_mps)),
            ("class", e.class.name().to_string()),
            ("rate_hz", crate::quantity::readable(1.0 / period_s)),
        ];
        // A misuse event has no impact speed to give the reader.
        let params: Vec<(&str, String)> = params
            .into_iter()
            .filter(|(k, _)| !(*k == "v0_mps" && e.impact_speed_mps == 0.0))
            .collect();
        crate::output::write_csv(&ev_dir.join(&e.name), &params, &samples)?;
        let mut record = vec![
            format!("events/{}", e.name),
            e.mode.to_string(),
            format!("{}", e.impact_speed_mps),
            e.class.name().to_string(),
        ];
        if with_occupant {
            record.push(e.occupant.map(|o| o.to_string()).unwrap_or_default());
        }
        record.push(e.note.clone());
        w.write_record(record)?;
    }
    let path = dir.join("matrix.csv");
    let body = w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut text = format!("# rttf-sim matrix: {vehicle_note}\n");
    if with_occupant {
        for line in [FIELD_NOTE, FIELD_BELTED_NOTE] {
            text.push_str("# ");
            text.push_str(line);
            text.push('\n');
        }
    }
    let mut text = text.into_bytes();
    text.extend(body);
    std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rttf_core::models::SpringMass;

    #[test]
    fn the_default_vehicle_is_the_camry_spring_mass() {
        let v = Vehicle::camry_10146();
        assert_eq!(v.z, 0.0);
        assert!((v.wn - CAMRY_V0_MPS / CAMRY_CRUSH_M).abs() < 1e-12);
        let p = v.barrier(CAMRY_V0_MPS);
        assert!((p.crush - CAMRY_CRUSH_M).abs() < 1e-9);
        // The loading phase is the spring-mass closed form.
        let sm = SpringMass::new(CAMRY_V0_MPS, CAMRY_CRUSH_M).unwrap();
        for t in [0.005, 0.02, 0.05, 0.07] {
            assert!((p.decel(t) - sm.decel(t)).abs() < 1e-9 * sm.decel(t));
        }
        // RTTF at the test's speed: 18.41 ms, 1.07 ms after the real 17.34 ms.
        let rttf = sm.required_time_to_fire(0.127, 0.030).unwrap();
        assert!((rttf - 0.01841).abs() < 0.05e-3, "{rttf}");
        assert!((rttf - CAMRY_RTTF_S - 1.07e-3).abs() < 0.05e-3);
    }

    #[test]
    fn unloading_returns_the_restitution_and_is_continuous() {
        let p = BarrierPulse::new(10.0, 20.0, 0.2, 0.25);
        let h = 1e-6;
        let dv: f64 = (0..=(p.t_end / h) as usize)
            .map(|i| p.decel(i as f64 * h) * h)
            .sum();
        assert!((dv - 1.25 * 10.0).abs() < 1e-3, "{dv}");
        assert!((p.decel(p.tm - 1e-9) - p.decel(p.tm + 1e-9)).abs() < 1e-3);
        // The Kelvin fit of this pulse's own c and tm gives its z and wn back.
        let v = Vehicle::from_barrier(10.0, p.crush, p.tm, 0.25).unwrap();
        assert!(
            (v.z - 0.2).abs() < 1e-6 && (v.wn - 20.0).abs() < 1e-4,
            "{v:?}"
        );
    }

    #[test]
    fn the_matrix_holds_the_issue_s_events() {
        let ev = events(&Vehicle::camry_10146(), &BarrierSource::Model, 3000, 1e-4).unwrap();
        assert_eq!(ev.len(), 12 + 3 + 5);
        let count = |c| ev.iter().filter(|e| e.class == c).count();
        assert_eq!(
            (count(Class::Must), count(Class::No), count(Class::May)),
            (9, 7, 4)
        );
        // The 8 mph no-fire barrier rebounds with e = 0.3: dv up to 1.3 v0.
        let dv: f64 = ev[0].decel_mps2.iter().sum::<f64>() * 1e-4;
        assert!((dv / (8.0 * MPH) - 1.3).abs() < 0.01, "{dv}");
        // Misuse pulses carry little velocity change.
        for e in ev.iter().filter(|e| e.mode == "misuse") {
            let dv: f64 = e.decel_mps2.iter().sum::<f64>() * 1e-4;
            assert!(dv.abs() < 1.6, "{}: {dv}", e.name);
        }
    }
}
