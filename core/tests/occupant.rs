//! The streamed restrained occupant (`rttf_core::occupant`) against
//! independent values: the core's own free flight (bit for bit), the
//! closed form of `ridedown.rs` under an ESW, and a Runge-Kutta integration
//! written here, with event location, on a halfsine (damped and undamped).

use proptest::prelude::*;
use rttf_core::models::PulseModel;
use rttf_core::occupant::{RestrainedOccupant, Restraint};
use rttf_core::ridedown::Ridedown;
use rttf_core::{AccelUnit, Config, Evaluator, SignConvention};

const H: f64 = 1.0e-4;

fn occupant<const N: usize>(
    slack: f32,
    f: f32,
    zeta: f32,
    clearances: &[f32],
    v0: Option<f32>,
) -> RestrainedOccupant<N> {
    let r = Restraint::new(slack, f, zeta).unwrap();
    RestrainedOccupant::new(&r, H as f32, clearances, v0).unwrap()
}

/// A 15 m/s halfsine of 100 ms at 10 kHz, then rest, m/s^2.
fn halfsine(n: usize) -> Vec<f64> {
    let (dv, t_p) = (15.0_f64, 0.1_f64);
    let peak = dv * core::f64::consts::PI / (2.0 * t_p);
    (0..n)
        .map(|i| {
            let t = i as f64 * H;
            if t < t_p {
                peak * (core::f64::consts::PI * t / t_p).sin()
            } else {
                0.0
            }
        })
        .collect()
}

// ---------------------------------------------------------------- free flight

/// With infinite slack (and with a finite slack beyond any travel) the
/// occupant is the core's free flight bit for bit: the same `f32`
/// operations of `Kinematics::advance` and the same crossing solve.
#[test]
fn infinite_slack_is_the_cores_free_flight_bit_for_bit() {
    let config = Config::<2>::new(H as f32)
        .with_clearances(&[0.127, 0.1524])
        .with_unit(AccelUnit::MetrePerSecondSquared)
        .with_sign(SignConvention::DecelerationPositive)
        .with_event_end(1.0, 1.0);
    let samples: Vec<f32> = halfsine(3000).iter().map(|&d| d as f32).collect();
    for slack in [f32::INFINITY, 900.0] {
        let mut ev = Evaluator::new(&config).unwrap();
        let mut occ = occupant::<2>(slack, 8.0, 0.3, &[0.127, 0.1524], Some(15.0));
        ev.step(samples[0]);
        occ.reset(samples[0]);
        for &d in &samples[1..] {
            ev.step(d);
            occ.step(d);
            assert_eq!(occ.travel().to_bits(), ev.travel().to_bits());
            assert_eq!(occ.velocity().to_bits(), ev.delta_v().to_bits());
            assert_eq!(occ.vehicle_delta_v().to_bits(), ev.delta_v().to_bits());
            assert_eq!(occ.occupant_decel(), 0.0);
        }
        for i in 0..2 {
            let a = ev.clearance(i).unwrap().t_clearance_s.unwrap();
            let b = occ.crossing(i).unwrap().t_s.unwrap();
            assert_eq!(a.to_bits(), b.to_bits(), "clearance {i}");
        }
        assert!(occ.contact().is_none());
        assert_eq!(occ.ridedown_efficiency(), Some(0.0));
    }
}

// ------------------------------------------------------------------------ ESW

/// The ESW of `v0` 15 m/s and crush 0.6 m (`tm` = 80 ms = 800 samples),
/// sampled as an ideal sensor would (the mean at the end step), m/s^2.
fn esw(n: usize) -> (Vec<f32>, f64) {
    let (v0, crush) = (15.0_f64, 0.6_f64);
    let a = v0 * v0 / (2.0 * crush);
    let k_end = 800;
    let d = (0..n)
        .map(|k| match k.cmp(&k_end) {
            core::cmp::Ordering::Less => a as f32,
            core::cmp::Ordering::Equal => (0.5 * a) as f32,
            core::cmp::Ordering::Greater => 0.0,
        })
        .collect();
    (d, a)
}

/// Under an ESW the stream equals the closed form of `ridedown.rs`: contact
/// time and velocity, the deflection and occupant deceleration at every
/// sample, the peak, the release and the efficiency. The step is exact on
/// this pulse (piecewise constant, the end step sampled at its mean), so
/// what is left is `f32` rounding and the end step's first-order hold:
/// tolerances in [`ESW_TOLERANCE`].
#[test]
fn esw_matches_the_ridedown_closed_form() {
    // (slack m, frequency Hz): early contact, zero slack, a soft belt with
    // its peak after the stop, a stiff belt with two contacts before the
    // stop, a contact after the stop.
    for &(slack, f) in &[(0.1, 8.0), (0.0, 5.0), (0.05, 2.0), (0.1, 20.0), (0.7, 8.0)] {
        let r = Ridedown::from_crush(15.0, 0.6, slack, f).unwrap();
        let n = ((r.release_time() + 0.02) / H) as usize;
        let (d, _) = esw(n);
        let mut occ = occupant::<1>(slack as f32, f as f32, 0.0, &[0.127], Some(15.0));
        occ.reset(d[0]);
        let peak = r.peak().decel_mps2;
        let mut e = Errors::default();
        for (k, &dk) in d.iter().enumerate().skip(1) {
            occ.step(dk);
            let t = k as f64 * H;
            let dx = (f64::from(occ.deflection()) - r.restraint_deflection(t)).abs();
            let da = (f64::from(occ.occupant_decel()) - r.occupant_decel(t)).abs();
            // Relative to the peak deflection `a_max / w^2`.
            e.travel = e.travel.max(dx / (peak / (r.omega() * r.omega())));
            e.decel = e.decel.max(da / peak);
        }
        let c = occ.contact().unwrap();
        e.contact_t = (f64::from(c.t_s) - r.contact_time()).abs();
        e.contact_v = (f64::from(c.value) - r.contact_velocity()).abs();
        let p = occ.peak_decel();
        e.peak = (f64::from(p.value) - peak).abs() / peak;
        e.peak_t = (f64::from(p.t_s) - r.peak().time_s).abs();
        e.eta = (f64::from(occ.ridedown_efficiency().unwrap()) - r.efficiency()).abs();
        let release = f64::from(occ.release_s().unwrap());
        if r.release_time() > r.pulse().duration() {
            e.release = (release - r.release_time()).abs();
        } else {
            // No contact at or after the stop: the last release is before it.
            assert!(release < r.pulse().duration(), "{slack} {f}: {release}");
        }
        let tag = format!("ESW slack {slack} f {f}");
        eprintln!("{tag}: {e:?}");
        e.check(&ESW_TOLERANCE, &tag);
    }
}

/// The largest differences of one run against its reference.
#[derive(Clone, Copy, Debug, Default)]
struct Errors {
    /// Travel (or deflection), m.
    travel: f64,
    /// Relative velocity, m/s.
    velocity: f64,
    /// Occupant deceleration over its peak.
    decel: f64,
    /// Contact time, s.
    contact_t: f64,
    /// Contact velocity, m/s.
    contact_v: f64,
    /// Release time, s.
    release: f64,
    /// Clearance crossing time, s.
    cross_t: f64,
    /// Velocity at the clearance, m/s.
    cross_v: f64,
    /// Peak deceleration, relative.
    peak: f64,
    /// Peak time, s.
    peak_t: f64,
    /// Ridedown efficiency.
    eta: f64,
}

impl Errors {
    fn check(&self, tol: &Errors, tag: &str) {
        let pairs = [
            ("travel", self.travel, tol.travel),
            ("velocity", self.velocity, tol.velocity),
            ("decel", self.decel, tol.decel),
            ("contact time", self.contact_t, tol.contact_t),
            ("contact velocity", self.contact_v, tol.contact_v),
            ("release", self.release, tol.release),
            ("crossing time", self.cross_t, tol.cross_t),
            ("crossing velocity", self.cross_v, tol.cross_v),
            ("peak", self.peak, tol.peak),
            ("peak time", self.peak_t, tol.peak_t),
            ("efficiency", self.eta, tol.eta),
        ];
        for (name, got, max) in pairs {
            assert!(got <= max, "{tag}: {name} off by {got:e}, over {max:e}");
        }
    }
}

/// ESW tolerances: deflection 0.005% of its peak (`f32` accumulation over
/// up to 4000 steps), deceleration 0.01% of the peak, contact
/// time 0.5 us (the crossing solve on the exact cubic; a late contact after
/// 0.7 m of travel carries its `f32` accumulation, 3 um at 15 m/s), peak 0.01% (at a
/// sample: the peak between samples is higher by `(w h)^2 / 8` at most),
/// peak time one period, efficiency 2e-4 (the trapezoid rule), release
/// 1 us (the bracketed solve on the exact contact motion).
const ESW_TOLERANCE: Errors = Errors {
    travel: 5.0e-5,
    velocity: 1.0e-3,
    decel: 1.0e-4,
    contact_t: 5.0e-7,
    contact_v: 1.0e-3,
    release: 1.0e-6,
    cross_t: 0.0,
    cross_v: 0.0,
    peak: 1.0e-4,
    peak_t: H,
    eta: 2.0e-4,
};

// ---------------------------------------------------------- RK4 reference

/// The model integrated by classical RK4 at `H / 64` on the first-order
/// hold of the samples, each mode switch and clearance crossing located by
/// bisection on the RK4 sub-step (to 1e-13 s): an independent integration
/// of the same equations, in `f64`.
struct Reference {
    d: Vec<f64>,
    slack: f64,
    w2: f64,
    c: f64,
    v0: f64,
}

#[derive(Clone, Copy, Debug)]
struct State {
    t: f64,
    s: f64,
    u: f64,
    dv: f64,
    energy: f64,
    contact: bool,
}

#[derive(Debug, Default)]
struct Record {
    contact: Option<(f64, f64)>,
    release: Option<f64>,
    crossing: Vec<Option<(f64, f64)>>,
    peak: (f64, f64),
    samples: Vec<(f64, f64, f64)>,
}

impl Reference {
    fn decel(&self, t: f64) -> f64 {
        let x = t / H;
        let k = (x.floor() as usize).min(self.d.len() - 2);
        let f = x - k as f64;
        self.d[k] + f * (self.d[k + 1] - self.d[k])
    }

    fn pull(&self, s: f64, u: f64) -> f64 {
        self.w2 * (s - self.slack) + self.c * u
    }

    fn rate(&self, t: f64, y: [f64; 4], contact: bool) -> [f64; 4] {
        let a_o = if contact { self.pull(y[0], y[1]) } else { 0.0 };
        let v = (self.v0 - y[2]).max(0.0);
        [y[1], self.decel(t) - a_o, self.decel(t), a_o * v]
    }

    fn rk4(&self, st: State, k: f64) -> State {
        let y = [st.s, st.u, st.dv, st.energy];
        let add = |a: [f64; 4], b: [f64; 4], h: f64| core::array::from_fn(|i| a[i] + h * b[i]);
        let k1 = self.rate(st.t, y, st.contact);
        let k2 = self.rate(st.t + k / 2.0, add(y, k1, k / 2.0), st.contact);
        let k3 = self.rate(st.t + k / 2.0, add(y, k2, k / 2.0), st.contact);
        let k4 = self.rate(st.t + k, add(y, k3, k), st.contact);
        let y: [f64; 4] =
            core::array::from_fn(|i| y[i] + k / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        State {
            t: st.t + k,
            s: y[0],
            u: y[1],
            dv: y[2],
            energy: y[3],
            contact: st.contact,
        }
    }

    /// The mode switches at the end of a sub-step from `a` to `b`.
    fn switches(&self, a: &State, b: &State) -> bool {
        if a.contact {
            self.pull(b.s, b.u) <= 0.0
        } else if a.s - self.slack < 0.0 {
            b.s - self.slack > 0.0
        } else {
            b.s > self.slack && self.pull(b.s, b.u) > 0.0
        }
    }

    /// Bisects `[0, k]` for the first sub-step length where `pred` holds.
    fn locate(&self, st: State, k: f64, pred: impl Fn(&State) -> bool) -> State {
        let (mut lo, mut hi) = (0.0, k);
        while hi - lo > 1.0e-13 {
            let mid = 0.5 * (lo + hi);
            if pred(&self.rk4(st, mid)) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        self.rk4(st, hi)
    }

    fn run(&self, clearances: &[f64]) -> Record {
        let mut rec = Record {
            crossing: vec![None; clearances.len()],
            ..Record::default()
        };
        let mut st = State {
            t: 0.0,
            s: 0.0,
            u: 0.0,
            dv: 0.0,
            energy: 0.0,
            contact: false,
        };
        let sub = 64;
        let k = H / f64::from(sub);
        for n in 0..self.d.len() - 1 {
            for j in 0..sub {
                let t_end = n as f64 * H + f64::from(j + 1) * k;
                let mut guard = 0;
                while st.t < t_end - 1.0e-15 && guard < 8 {
                    guard += 1;
                    let len = t_end - st.t;
                    let next = self.rk4(st, len);
                    for (i, &c) in clearances.iter().enumerate() {
                        if rec.crossing[i].is_none() && next.s >= c {
                            let at = self.locate(st, len, |x| x.s >= c);
                            rec.crossing[i] = Some((at.t, at.u));
                        }
                    }
                    if self.switches(&st, &next) {
                        let mut at = self.locate(st, len, |x| self.switches(&st, x));
                        at.contact = !st.contact;
                        if at.contact {
                            if rec.contact.is_none() {
                                rec.contact = Some((at.t, at.u));
                            }
                        } else {
                            rec.release = Some(at.t);
                        }
                        st = at;
                    } else {
                        st = next;
                    }
                    let a_o = if st.contact {
                        self.pull(st.s, st.u)
                    } else {
                        0.0
                    };
                    if a_o > rec.peak.0 {
                        rec.peak = (a_o, st.t);
                    }
                }
            }
            let a_o = if st.contact {
                self.pull(st.s, st.u)
            } else {
                0.0
            };
            rec.samples.push((st.s, st.u, a_o));
        }
        // The energy: reported as the efficiency.
        rec.samples
            .push((st.energy / (0.5 * self.v0 * self.v0), 0.0, 0.0));
        rec
    }
}

/// On a halfsine, undamped and damped, slack and none, the stream agrees
/// with the RK4 reference at every sample and in its events, to
/// [`RK_TOLERANCE`].
#[test]
fn halfsine_matches_a_runge_kutta_integration() {
    let d = halfsine(1600);
    let clearances = [0.127, 0.1524];
    for &(slack, f, zeta) in &[
        (0.0, 7.8, 0.0),
        (0.03, 8.0, 0.0),
        (0.03, 8.0, 0.3),
        (0.0, 12.0, 0.6),
        (0.06, 5.0, 1.3),
    ] {
        let w = core::f64::consts::TAU * f64::from(f);
        let reference = Reference {
            d: d.iter().map(|&x| f64::from(x as f32)).collect(),
            slack: f64::from(slack),
            w2: w * w,
            c: 2.0 * f64::from(zeta) * w,
            v0: 15.0,
        };
        let rec = reference.run(&clearances);
        let mut occ = occupant::<2>(slack, f, zeta, &clearances.map(|c| c as f32), Some(15.0));
        occ.reset(d[0] as f32);
        let peak = rec.peak.0;
        let mut e = Errors::default();
        for (k, &dk) in d.iter().enumerate().skip(1) {
            occ.step(dk as f32);
            let (s, u, a) = rec.samples[k - 1];
            e.travel = e.travel.max((f64::from(occ.travel()) - s).abs());
            e.velocity = e.velocity.max((f64::from(occ.velocity()) - u).abs());
            e.decel = e
                .decel
                .max((f64::from(occ.occupant_decel()) - a).abs() / peak);
        }
        let tag = format!("halfsine slack {slack} f {f} zeta {zeta}");
        let (tc, vc) = rec.contact.unwrap();
        let c = occ.contact().unwrap();
        e.contact_t = (f64::from(c.t_s) - tc).abs();
        e.contact_v = (f64::from(c.value) - vc).abs();
        match (rec.release, occ.release_s()) {
            (Some(t), Some(got)) => e.release = (f64::from(got) - t).abs(),
            (None, None) => {}
            other => panic!("{tag}: release {other:?}"),
        }
        for (i, cross) in rec.crossing.iter().enumerate() {
            let got = occ.crossing(i).unwrap();
            match (cross, got.t_s, got.velocity_mps) {
                (Some((t, v)), Some(gt), Some(gv)) => {
                    e.cross_t = e.cross_t.max((f64::from(gt) - t).abs());
                    e.cross_v = e.cross_v.max((f64::from(gv) - v).abs());
                }
                (None, None, None) => {}
                other => panic!("{tag}: crossing {i} {other:?}"),
            }
        }
        let p = occ.peak_decel();
        e.peak = (f64::from(p.value) - peak).abs() / peak;
        e.peak_t = (f64::from(p.t_s) - rec.peak.1).abs();
        let eta = rec.samples.last().unwrap().0;
        e.eta = (f64::from(occ.ridedown_efficiency().unwrap()) - eta).abs();
        eprintln!("{tag}: {e:?}");
        e.check(&RK_TOLERANCE, &tag);
    }
}

/// Halfsine tolerances: the step is exact on the hold, so the differences
/// are the stream's `f32` accumulation over 1600 steps (as in the core's
/// free flight: travel 30 um, velocity 1 mm/s, times 2 us), deceleration
/// 0.05% of the peak, the peak 0.01% at a sample and within one period,
/// the efficiency 1e-4 (the trapezoid rule).
const RK_TOLERANCE: Errors = Errors {
    travel: 3.0e-5,
    velocity: 1.0e-3,
    decel: 5.0e-4,
    contact_t: 2.0e-6,
    contact_v: 1.0e-3,
    release: 2.0e-6,
    cross_t: 2.0e-6,
    cross_v: 1.0e-3,
    peak: 1.0e-4,
    peak_t: H,
    eta: 1.0e-4,
};

/// The Camry-like case (zero slack, 7.8 Hz) on a 15 m/s halfsine:
/// the belted occupant reaches 127 mm well after free flight does.
#[test]
fn the_belt_delays_the_clearance() {
    let d = halfsine(2000);
    let mut belted = occupant::<1>(0.0, 7.8, 0.0, &[0.127], Some(15.0));
    let mut free = occupant::<1>(f32::INFINITY, 7.8, 0.0, &[0.127], Some(15.0));
    belted.reset(d[0] as f32);
    free.reset(d[0] as f32);
    for &x in &d[1..] {
        belted.step(x as f32);
        free.step(x as f32);
    }
    let tb = belted.crossing(0).unwrap().t_s.unwrap();
    let tf = free.crossing(0).unwrap().t_s.unwrap();
    assert!(tb > tf + 0.005, "{tb} {tf}");
}

// ------------------------------------------------------------------ proptests

fn any_decel() -> impl Strategy<Value = f32> {
    prop_oneof![
        8 => -2000.0f32..2000.0,
        1 => -1.0e7f32..1.0e7,
        1 => Just(f32::NAN),
        1 => Just(f32::INFINITY),
        1 => Just(f32::NEG_INFINITY),
        1 => Just(0.0f32),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// No panic and a finite state on any input (non-finite samples held,
    /// huge ones clipped, a gap of any length), with a tension-only pull (`a_o >= 0`), a
    /// non-negative efficiency, a peak that bounds every sample, and
    /// crossing times in the order of the clearances.
    #[test]
    fn no_panic_and_bounded_state(
        samples in prop::collection::vec(any_decel(), 1..1500),
        slack in prop_oneof![Just(0.0f32), 0.0f32..0.5, Just(f32::INFINITY)],
        f in 0.5f32..100.0,
        zeta in prop_oneof![Just(0.0f32), 0.0f32..1.99],
        period in prop_oneof![Just(1.0e-4f32), 1.0e-5f32..1.0e-3],
        gap in prop_oneof![Just(0u32), 1u32..5000, Just(u32::MAX)],
    ) {
        let r = Restraint::new(slack, f, zeta).unwrap();
        let mut occ = RestrainedOccupant::<3>::new(&r, period, &[0.05, 0.127, 0.3], Some(15.0)).unwrap();
        occ.reset(samples[0]);
        for (i, &x) in samples.iter().enumerate() {
            if i == samples.len() / 2 {
                occ.hold(gap);
            }
            occ.step(x);
            prop_assert!(occ.travel().is_finite() && occ.velocity().is_finite());
            prop_assert!(occ.occupant_decel().is_finite() && occ.occupant_decel() >= 0.0);
            prop_assert!(occ.peak_decel().value >= occ.occupant_decel());
            prop_assert!(occ.deflection() >= 0.0 && occ.deflection().is_finite());
        }
        let eta = occ.ridedown_efficiency().unwrap();
        prop_assert!(eta.is_finite() && eta >= 0.0);
        let mut last = f32::NEG_INFINITY;
        for i in 0..3 {
            let c = occ.crossing(i).unwrap();
            if let Some(t) = c.t_s {
                prop_assert!(t.is_finite() && c.velocity_mps.unwrap().is_finite());
                // First passage of a higher level comes no earlier, to the
                // solves' tolerance (a few f32 ulps of the time). Not
                // through a held gap: over a segment that long the travel
                // may cross a level more than once, and the solve finds a
                // crossing, not always the first (`hold`'s docs).
                if gap == 0 {
                    prop_assert!(t >= last - 1.0e-6, "{} after {}", t, last);
                }
                last = t;
            } else {
                last = f32::INFINITY;
            }
        }
    }

    /// The restraint only pulls back: on any pulse the belted travel never
    /// exceeds free flight by more than rounding, so a clearance is never
    /// reached earlier than by the unbelted occupant.
    #[test]
    fn the_belt_never_beats_free_flight(
        samples in prop::collection::vec(-500.0f32..2000.0, 2..1500),
        slack in 0.0f32..0.3,
        f in 0.5f32..100.0,
        zeta in prop_oneof![Just(0.0f32), 0.0f32..1.99],
    ) {
        let r = Restraint::new(slack, f, zeta).unwrap();
        let mut belted = RestrainedOccupant::<1>::new(&r, 1.0e-4, &[0.05], None).unwrap();
        let mut free = RestrainedOccupant::<1>::new(&Restraint::FREE_FLIGHT, 1.0e-4, &[0.05], None).unwrap();
        belted.reset(samples[0]);
        free.reset(samples[0]);
        for &x in &samples[1..] {
            belted.step(x);
            free.step(x);
            let tol = 1.0e-5 * (1.0 + free.travel().abs());
            prop_assert!(belted.travel() <= free.travel() + tol, "{} {}", belted.travel(), free.travel());
        }
        if let Some(tb) = belted.crossing(0).unwrap().t_s {
            let tf = free.crossing(0).unwrap().t_s.unwrap();
            prop_assert!(tb >= tf - 1.0e-6, "{} {}", tb, tf);
        }
    }
}

/// A reported gap held at the last deceleration, as one long segment
/// (`hold`), equals stepping the held value sample by sample: in free
/// flight, in contact, and with the slack taken up inside the gap; the
/// step count and time advance by the gap. A gap of `u32::MAX` samples
/// stays finite.
#[test]
fn a_gap_is_the_held_deceleration_stepped() {
    let a = (20.0 * 9.806_65) as f32;
    for &(slack, zeta, before, gap) in &[
        (f32::INFINITY, 0.0, 100, 37),
        (0.0, 0.3, 200, 50),
        (0.0, 0.0, 200, 50),
        (0.05, 0.3, 100, 200),
    ] {
        let mut long = occupant::<1>(slack, 8.0, zeta, &[0.127], Some(15.0));
        let mut steps = long.clone();
        for o in [&mut long, &mut steps] {
            o.reset(a);
            for _ in 0..before {
                o.step(a);
            }
        }
        long.hold(gap);
        for _ in 0..gap {
            steps.step(f32::NAN); // a NaN is held: the same deceleration
        }
        let tag = format!("slack {slack} zeta {zeta}");
        assert_eq!(long.time_s(), steps.time_s(), "{tag}");
        assert!(
            (long.travel() - steps.travel()).abs() < 2.0e-6,
            "{tag}: {} {}",
            long.travel(),
            steps.travel()
        );
        assert!((long.velocity() - steps.velocity()).abs() < 1.0e-4, "{tag}");
        assert_eq!(long.in_contact(), steps.in_contact(), "{tag}");
        match (long.contact(), steps.contact()) {
            (Some(x), Some(y)) => assert!((x.t_s - y.t_s).abs() < 1.0e-6, "{tag}: {x:?} {y:?}"),
            (None, None) => {}
            other => panic!("{tag}: {other:?}"),
        }
    }
    let mut occ = occupant::<1>(0.0, 100.0, 0.0, &[0.127], Some(15.0));
    occ.reset(a);
    occ.step(a);
    occ.hold(u32::MAX);
    occ.step(a);
    assert!(occ.travel().is_finite() && occ.velocity().is_finite() && occ.time_s().is_finite());
}
