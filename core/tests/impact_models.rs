//! The lumped-parameter impact models (docs/method.md section 7) against an
//! independent fixed-step RK4 integration of their ODEs written here (1e-6 s
//! step, contact end found on the integrated force), against the check
//! values of docs/method.md, and their limits and errors.

use rttf_core::models::scaling::{scale_pulse, scaled_pulse_len};
use rttf_core::models::{
    Kelvin, Maxwell, Model, ModelError, ModelKind, PulseModel, SpringMass, StandardSolid, V2v,
    kelvin_centroid_ratio,
};
use std::f64::consts::PI;

const MPH: f64 = 0.447_04;
const INCH: f64 = 0.0254;
const H: f64 = 1.0e-6;

/// The RK4 oracle's record: states `[x, x', w, dv, s]` every 100 steps,
/// and the deceleration at each (`decels[i]` at `samples[i].0`).
struct Rk4 {
    t_sep: f64,
    v_sep: f64,
    dv_sep: f64,
    t_rest: Option<f64>,
    x_rest: f64,
    peak: f64,
    t_127: Option<f64>,
    samples: Vec<(f64, [f64; 5])>,
    decels: Vec<f64>,
}

/// Fixed-step RK4 of `z' = rhs(z)` from `[0, v0, 0, 0, 0]` until the
/// deceleration `decel(z)` falls to zero (crossings by linear interpolation
/// between steps).
fn rk4<R, D>(v0: f64, rhs: R, decel: D, t_max: f64) -> Rk4
where
    R: Fn(&[f64; 5]) -> [f64; 5],
    D: Fn(&[f64; 5]) -> f64,
{
    let add = |a: &[f64; 5], b: &[f64; 5], h: f64| {
        let mut c = *a;
        for (ci, bi) in c.iter_mut().zip(b) {
            *ci += h * bi;
        }
        c
    };
    let mut z = [0.0, v0, 0.0, 0.0, 0.0];
    let mut out = Rk4 {
        t_sep: f64::NAN,
        v_sep: f64::NAN,
        dv_sep: f64::NAN,
        t_rest: None,
        x_rest: f64::NAN,
        peak: decel(&z),
        t_127: None,
        samples: vec![(0.0, z)],
        decels: vec![decel(&z)],
    };
    let n = (t_max / H) as usize;
    for k in 1..=n {
        let k1 = rhs(&z);
        let k2 = rhs(&add(&z, &k1, H / 2.0));
        let k3 = rhs(&add(&z, &k2, H / 2.0));
        let k4 = rhs(&add(&z, &k3, H));
        let mut next = z;
        for i in 0..5 {
            next[i] += H / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let t = k as f64 * H;
        let (d0, d1) = (decel(&z), decel(&next));
        if out.t_rest.is_none() && next[1] <= 0.0 {
            let f = z[1] / (z[1] - next[1]);
            out.t_rest = Some(t - H + f * H);
            out.x_rest = z[0] + f * (next[0] - z[0]);
        }
        if out.t_127.is_none() && next[4] >= 0.127 {
            let f = (0.127 - z[4]) / (next[4] - z[4]);
            out.t_127 = Some(t - H + f * H);
        }
        if d1 <= 0.0 && t > 10.0 * H {
            let f = d0 / (d0 - d1);
            out.t_sep = t - H + f * H;
            out.v_sep = z[1] + f * (next[1] - z[1]);
            out.dv_sep = z[3] + f * (next[3] - z[3]);
            return out;
        }
        out.peak = out.peak.max(d1);
        z = next;
        if k % 100 == 0 {
            out.samples.push((t, z));
            out.decels.push(decel(&z));
        }
    }
    out
}

/// Largest differences between a model and its RK4 oracle: `dv` (from the
/// velocity state and from the integrated deceleration), `x`, `s` (each
/// relative to its own scale over the contact), the separation time,
/// restitution, tm and peak (relative), and the deceleration `d` along the
/// contact (relative to the model's peak).
fn compare<M: PulseModel>(m: &M, o: &Rk4) -> [f64; 9] {
    let v0 = m.impact_speed();
    let scale_d = m.peak_decel();
    let scale_x = o
        .samples
        .iter()
        .map(|(_, z)| z[0].abs())
        .fold(0.0, f64::max);
    let scale_s = o
        .samples
        .iter()
        .map(|(_, z)| z[4].abs())
        .fold(0.0, f64::max);
    let mut err = [0.0_f64; 9];
    for ((t, z), d) in o.samples.iter().zip(&o.decels) {
        if *t >= m.duration() {
            break;
        }
        err[8] = err[8].max((m.decel(*t) - d).abs() / scale_d);
        let d_ref = v0 - z[1]; // dv from the velocity state
        err[0] = err[0].max((m.delta_v(*t) - d_ref).abs() / v0);
        err[1] = err[1].max((m.delta_v(*t) - z[3]).abs() / v0);
        err[2] = err[2].max((m.vehicle_displacement(*t) - z[0]).abs() / scale_x);
        err[3] = err[3].max((m.sled_displacement(*t) - z[4]).abs() / scale_s);
    }
    err[4] = (m.duration() - o.t_sep).abs() / o.t_sep;
    err[5] = (m.restitution().unwrap() - (-o.v_sep / v0)).abs();
    err[6] = match (m.t_dynamic_crush(), o.t_rest) {
        (Some(a), Some(b)) => (a - b).abs() / b,
        (None, None) => 0.0,
        _ => 1.0,
    };
    err[7] = (m.peak_decel() - o.peak).abs() / o.peak;
    err
}

fn kelvin_oracle(m: &Kelvin) -> Rk4 {
    let (wn, z) = (m.omega_n(), m.damping_ratio());
    let d = move |s: &[f64; 5]| wn * wn * s[0] + 2.0 * z * wn * s[1];
    rk4(
        m.impact_speed(),
        move |s| [s[1], -d(s), 0.0, d(s), s[3]],
        d,
        10.0 * m.duration(),
    )
}

#[test]
fn kelvin_matches_rk4_over_a_damping_and_frequency_grid() {
    let mut worst = [0.0_f64; 9];
    for z in [0.0, 1e-6, 0.05, 0.2835, 0.5, 0.7, 0.9, 0.99] {
        for f in [2.0, 5.0, 12.0] {
            let m = Kelvin::new(15.0, z, f).unwrap();
            let o = kelvin_oracle(&m);
            let e = compare(&m, &o);
            for (w, e) in worst.iter_mut().zip(e) {
                *w = w.max(e);
            }
            // The closed-form time to 127 mm against the oracle's.
            if let (Some(a), Some(b)) = (m.time_to_travel(0.127), o.t_127) {
                assert!((a - b).abs() < 1e-9, "z {z} f {f}: {a} vs {b}");
            }
        }
    }
    println!("Kelvin vs RK4, worst [dv(v), dv, x, s, ts, e, tm, peak, d]: {worst:?}");
    for (i, w) in worst.iter().enumerate() {
        assert!(*w < 1e-8, "quantity {i}: {w:e}");
    }
}

#[test]
fn kelvin_check_values_of_method_md() {
    let m = Kelvin::from_barrier_test(35.0 * MPH, 0.600, 0.075).unwrap();
    assert!(
        (m.damping_ratio() - 0.2835).abs() < 5e-5,
        "{}",
        m.damping_ratio()
    );
    assert!(
        (m.frequency_hz() - 2.840).abs() < 5e-4,
        "{}",
        m.frequency_hz()
    );
    let e = m.restitution().unwrap();
    assert!((e - 0.468).abs() < 5e-4, "{e}");
    assert!((m.total_delta_v() - 22.97).abs() < 5e-3);
    let t = m.time_to_travel(0.127).unwrap();
    assert!((t * 1e3 - 36.56).abs() < 5e-3, "{}", t * 1e3);
    // Its own identification is consistent: C and tm come back.
    assert!((m.dynamic_crush().unwrap() - 0.600).abs() < 1e-12);
    assert!((m.t_dynamic_crush().unwrap() - 0.075).abs() < 1e-14);
    assert!((m.separation_time().unwrap() - 0.150).abs() < 1e-13);
    assert!((m.centroid_ratio().unwrap() - 0.6 / (35.0 * MPH * 0.075)).abs() < 1e-13);
    // e and the rebound velocity from the model's own kinematics.
    let v_end = m.vehicle_velocity(m.duration());
    assert!((v_end + e * 35.0 * MPH).abs() < 1e-12);
    // Through the by-name constructor.
    let by_name = Model::from_delta_v_crush_duration(ModelKind::Kelvin, 35.0 * MPH, 0.6, 0.075);
    assert_eq!(by_name, Ok(Model::Kelvin(m)));
}

#[test]
fn kelvin_with_z_to_zero_is_the_spring_mass_model() {
    let v0 = 14.0 * MPH;
    let c = 10.0 * INCH;
    let sm = SpringMass::new(v0, c).unwrap();
    let f = v0 / c / (2.0 * PI);
    for z in [0.0, 1e-9, 1e-6] {
        let k = Kelvin::new(v0, z, f).unwrap();
        let t = k.time_to_travel(5.0 * INCH).unwrap();
        assert!((t * 1e3 - 60.77).abs() < 5e-3, "z {z}: {}", t * 1e3);
        let tol = 1e-12 + 10.0 * z;
        assert!((t - sm.time_to_travel(5.0 * INCH).unwrap()).abs() < tol * 0.1);
        assert!((k.restitution().unwrap() - 1.0).abs() <= 4.0 * z + 1e-15);
        assert!((k.duration() - sm.duration()).abs() < tol * sm.duration());
        for i in 0..=50 {
            let t = i as f64 * 0.004;
            assert!((k.sled_displacement(t) - sm.sled_displacement(t)).abs() < tol * 0.2);
            assert!((k.decel(t) - sm.decel(t)).abs() < tol * 1e3, "{t}");
        }
    }
    // A barrier test with tc/tm = 2/pi exactly identifies z = 0.
    let k = Kelvin::from_barrier_test(v0, c, sm.t_dynamic_crush().unwrap()).unwrap();
    assert!(k.damping_ratio() < 1e-12);
    assert_eq!(sm.restitution(), Some(1.0));
    assert_eq!(sm.separation_time(), Some(sm.duration()));
}

#[test]
fn kelvin_centroid_ratio_spans_the_underdamped_range() {
    assert!((kelvin_centroid_ratio(0.0) - 2.0 / PI).abs() < 1e-15);
    assert!((kelvin_centroid_ratio(1.0 - 1e-9) - (-1.0f64).exp()).abs() < 1e-4);
    let mut prev = f64::INFINITY;
    for i in 0..=1000 {
        let r = kelvin_centroid_ratio(i as f64 / 1000.0 * (1.0 - 1e-9));
        assert!(r < prev);
        prev = r;
    }
    // Identification round trip over the range.
    for z in [0.01, 0.1, 0.3, 0.6, 0.9, 0.99] {
        let m = Kelvin::new(10.0, z, 4.0).unwrap();
        let back = Kelvin::from_barrier_test(
            10.0,
            m.dynamic_crush().unwrap(),
            m.t_dynamic_crush().unwrap(),
        )
        .unwrap();
        assert!(
            (back.damping_ratio() - z).abs() < 1e-9 * (1.0 + 1.0 / (1.0 - z)),
            "{z}"
        );
        assert!((back.frequency_hz() - 4.0).abs() < 1e-8);
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    use ModelError::*;
    let v0 = 35.0 * MPH;
    // tc/tm outside (0.368, 0.637]: 0.30 (too front-loaded) and 0.70.
    assert_eq!(
        Kelvin::from_barrier_test(v0, 0.30 * v0 * 0.075, 0.075),
        Err(KelvinCentroidRatio)
    );
    assert_eq!(
        Kelvin::from_barrier_test(v0, 0.70 * v0 * 0.075, 0.075),
        Err(KelvinCentroidRatio)
    );
    assert_eq!(
        Kelvin::from_barrier_test(v0, 0.5 * v0 * 0.075, f64::NAN),
        Err(Duration)
    );
    assert!(KelvinCentroidRatio.to_string().contains("0.368, 0.637"));
    assert_eq!(Kelvin::new(v0, 1.0, 3.0), Err(DampingRatio));
    assert_eq!(Kelvin::new(v0, -0.1, 3.0), Err(DampingRatio));
    assert_eq!(Kelvin::new(v0, 0.2, 0.0), Err(Frequency));
    assert_eq!(Kelvin::new(-1.0, 0.2, 3.0), Err(Speed));
    assert_eq!(Kelvin::from_elements(v0, -1500.0, 1e5, 1e3), Err(Mass));
    assert_eq!(Kelvin::from_elements(v0, 1500.0, -1e5, 1e3), Err(Stiffness));
    assert_eq!(
        Kelvin::from_elements(v0, 1500.0, 1e5, -1e3),
        Err(DampingCoefficient)
    );
    assert_eq!(Kelvin::from_elements(v0, 1.0, 1.0, 2.0), Err(DampingRatio));
    assert_eq!(Maxwell::new(v0, 1.0, 3.0), Err(DampingRatio));
    assert_eq!(
        Maxwell::from_elements(v0, 1500.0, 1e5, 0.0),
        Err(DampingCoefficient)
    );
    assert_eq!(
        StandardSolid::from_elements(v0, 0.0, 1e5, 1e5, 1e4),
        Err(Mass)
    );
    // A standard solid too heavily damped to separate in the horizon.
    assert_eq!(
        StandardSolid::from_elements(v0, 1500.0, 0.0, 1e6, 1e3),
        Err(NoSeparation)
    );
    let k = Kelvin::new(v0, 0.2, 3.0).unwrap();
    assert_eq!(V2v::new(-1.0, &k, 1000.0, &k, 20.0), Err(Mass));
    assert_eq!(V2v::new(1000.0, &k, 1000.0, &k, f64::INFINITY), Err(Speed));
    assert_eq!(k.with_mass_ratio(0.01), Err(DampingRatio)); // z' = 0.2/0.1 = 2
    assert_eq!(k.with_mass_ratio(-2.0), Err(Ratio));
    for kind in ModelKind::IMPACT {
        assert_eq!(
            Model::from_delta_v_duration(kind, 10.0, 0.1),
            Err(Overdetermined)
        );
        assert_eq!(
            Model::from_delta_v_crush(kind, 10.0, 0.5),
            Err(Overdetermined)
        );
    }
    assert_eq!(
        Model::from_delta_v_crush_duration(ModelKind::Maxwell, 10.0, 0.5, 0.1),
        Err(Overdetermined)
    );
    let mut out = [0.0; 3];
    assert_eq!(scale_pulse(&[1.0; 10], 2.0, 1.0, &mut out), Err(Buffer));
}

fn maxwell_oracle(m: &Maxwell) -> Rk4 {
    let (wn, z) = (m.omega_n(), m.damping_ratio());
    // m x'' = -k q, q' = x' - (k/c) q, k/c = 2 z wn; d = wn^2 q.
    let d = move |s: &[f64; 5]| wn * wn * s[2];
    rk4(
        m.impact_speed(),
        move |s| [s[1], -d(s), s[1] - 2.0 * z * wn * s[2], d(s), s[3]],
        d,
        10.0 * m.duration(),
    )
}

#[test]
fn maxwell_matches_rk4_and_its_closed_forms() {
    let mut worst = [0.0_f64; 9];
    let mut worst_closed = 0.0_f64;
    for z in [0.0, 1e-6, 0.1, 0.3, 0.6, 0.9] {
        for f in [3.0, 8.0] {
            let m = Maxwell::new(15.0, z, f).unwrap();
            let o = maxwell_oracle(&m);
            for (w, e) in worst.iter_mut().zip(compare(&m, &o)) {
                *w = w.max(e);
            }
            // Closed forms: ts = pi/wd, e = exp(-pi z/sqrt(1-z^2)),
            // tm = (pi - acos z)/wd, peak = v0 wn exp(-z wn tp), wd tp = acos z.
            let wd = m.omega_n() * (1.0 - z * z).sqrt();
            let tp = z.acos() / wd;
            let closed = [
                (m.duration() - m.separation_closed_form()).abs() / m.duration(),
                (m.restitution().unwrap() - m.restitution_closed_form()).abs(),
                (m.t_dynamic_crush().unwrap() - (PI - z.acos()) / wd).abs() / m.duration(),
                (m.peak_decel() - 15.0 * m.omega_n() * (-z * m.omega_n() * tp).exp()).abs()
                    / m.peak_decel(),
            ];
            for c in closed {
                worst_closed = worst_closed.max(c);
            }
            assert!(!m.starts_with_step());
            assert!(m.residual_crush() >= -1e-12);
        }
    }
    println!(
        "Maxwell vs RK4 [dv(v), dv, x, s, ts, e, tm, peak, d]: {worst:?}; vs closed forms {worst_closed:.2e}"
    );
    for (i, w) in worst.iter().enumerate() {
        assert!(*w < 1e-8, "quantity {i}: {w:e}");
    }
    assert!(worst_closed < 1e-12, "{worst_closed:e}");
    // z = 0: the spring-mass model.
    let m = Maxwell::new(10.0, 0.0, 4.0).unwrap();
    let sm = SpringMass::from_tm(10.0, PI / 2.0 / (8.0 * PI)).unwrap();
    assert!((m.time_to_travel(0.127).unwrap() - sm.time_to_travel(0.127).unwrap()).abs() < 1e-13);
    assert!((m.restitution().unwrap() - 1.0).abs() < 1e-12);
}

fn solid_oracle(v0: f64, mass: f64, k1: f64, k2: f64, c: f64) -> Rk4 {
    let d = move |s: &[f64; 5]| (k1 * s[0] + k2 * s[2]) / mass;
    rk4(
        v0,
        move |s| [s[1], -d(s), s[1] - k2 / c * s[2], d(s), s[3]],
        d,
        3.0,
    )
}

#[test]
fn standard_solid_matches_rk4_and_its_limits() {
    let mut worst = [0.0_f64; 9];
    let mass = 1500.0;
    for (k1, k2, c) in [
        (4.0e5, 4.0e5, 3.0e4),
        (1.0e5, 8.0e5, 1.0e4),
        (6.0e5, 2.0e5, 1.0e5),
        (2.0e5, 2.0e6, 2.0e5),
        (1.0e4, 6.0e5, 5.0e4),
    ] {
        let m = StandardSolid::from_elements(15.0, mass, k1, k2, c).unwrap();
        let o = solid_oracle(15.0, mass, k1, k2, c);
        let e = compare(&m, &o);
        for (w, e) in worst.iter_mut().zip(e) {
            *w = w.max(e);
        }
        let e = m.restitution().unwrap();
        assert!(e > 0.0 && e <= 1.0, "{e}");
    }
    println!("standard solid vs RK4 [dv(v), dv, x, s, ts, e, tm, peak, d]: {worst:?}");
    for (i, w) in worst.iter().enumerate() {
        assert!(*w < 1e-8, "quantity {i}: {w:e}");
    }
    // k1 = 0: the Maxwell model.
    let (k, c) = (6.0e5, 3.0e4);
    let sls = StandardSolid::from_elements(15.0, mass, 0.0, k, c).unwrap();
    let mx = Maxwell::from_elements(15.0, mass, k, c).unwrap();
    assert!((sls.duration() - mx.duration()).abs() < 1e-12);
    assert!((sls.time_to_travel(0.127).unwrap() - mx.time_to_travel(0.127).unwrap()).abs() < 1e-12);
    // A rigid Maxwell spring (k2 -> inf at fixed c): the Kelvin model (k1, c).
    let (k1, c) = (5.0e5, 2.0e4);
    let sls = StandardSolid::from_elements(15.0, mass, k1, 1.0e11, c).unwrap();
    let kv = Kelvin::from_elements(15.0, mass, k1, c).unwrap();
    assert!((sls.restitution().unwrap() - kv.restitution().unwrap()).abs() < 1e-4);
    assert!((sls.time_to_travel(0.127).unwrap() - kv.time_to_travel(0.127).unwrap()).abs() < 1e-6);
}

fn check_v2v() -> V2v {
    let front1 = Kelvin::from_barrier_test(35.0 * MPH, 0.600, 0.075).unwrap();
    let front2 = Kelvin::from_barrier_test(35.0 * MPH, 0.550, 0.070).unwrap();
    V2v::new(1500.0, &front1, 2200.0, &front2, 90.0 / 3.6).unwrap()
}

#[test]
fn v2v_check_values_of_method_md() {
    let v = check_v2v();
    let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol;
    assert!(close(v.restitution(), 0.4569, 5e-5), "{}", v.restitution());
    assert!(close(v.separation_time() * 1e3, 146.0, 0.05));
    let [a, b] = v.vehicles();
    assert!(close(a.delta_v_mps, 21.66, 5e-3), "{}", a.delta_v_mps);
    assert!(close(b.delta_v_mps, 14.77, 5e-3), "{}", b.delta_v_mps);
    assert!(
        close(a.peak_decel_mps2, 220.2, 0.05),
        "{}",
        a.peak_decel_mps2
    );
    assert!(
        close(b.peak_decel_mps2, 150.1, 0.05),
        "{}",
        b.peak_decel_mps2
    );
    let r1 = v.pulse1().required_time_to_fire(0.127, 0.030).unwrap();
    let r2 = v.pulse2().required_time_to_fire(0.127, 0.030).unwrap();
    assert!(close(r1 * 1e3, 6.65, 5e-3), "{}", r1 * 1e3);
    assert!(close(r2 * 1e3, 13.96, 5e-3), "{}", r2 * 1e3);
    // Momentum, energy, crush shares.
    assert!((a.mass_kg * a.delta_v_mps - b.mass_kg * b.delta_v_mps).abs() < 1e-9);
    let ke = 0.5 * v.reduced_mass() * (90.0f64 / 3.6).powi(2);
    assert!(
        ((a.energy_j + b.energy_j) - ke).abs() < 1e-9 * ke,
        "{} {}",
        a.energy_j + b.energy_j,
        ke
    );
    assert!((a.crush_share + b.crush_share - 1.0).abs() < 1e-12);
    assert!((a.crush_m + b.crush_m - v.max_approach()).abs() < 1e-12);
    // The resultant Kelvin element: close, not exact (c1/k1 != c2/k2).
    let res = v.resultant().unwrap();
    assert!(res.restitution_error.abs() < 1e-3 && res.restitution_error != 0.0);
    println!(
        "V2V: e {:.5}, ts {:.3} ms, dv {:.4} {:.4}, peak {:.3} {:.3}, RTTF {:.4} {:.4} ms, \
         umax {:.4} m at {:.3} ms, crush {:.4} {:.4} m, E {:.0} {:.0} J, EBS {:.3} {:.3} m/s, \
         resultant e {:.5} (error {:.2e}), dv errors {:.2e} {:.2e}",
        v.restitution(),
        v.separation_time() * 1e3,
        a.delta_v_mps,
        b.delta_v_mps,
        a.peak_decel_mps2,
        b.peak_decel_mps2,
        r1 * 1e3,
        r2 * 1e3,
        v.max_approach(),
        v.t_max_approach() * 1e3,
        a.crush_m,
        b.crush_m,
        a.energy_j,
        b.energy_j,
        a.ebs_mps,
        b.ebs_mps,
        res.restitution,
        res.restitution_error,
        res.delta_v_error_mps[0],
        res.delta_v_error_mps[1],
    );
}

#[test]
fn v2v_matches_rk4_of_the_series_elements() {
    let front1 = Kelvin::from_barrier_test(35.0 * MPH, 0.600, 0.075).unwrap();
    let front2 = Kelvin::from_barrier_test(35.0 * MPH, 0.550, 0.070).unwrap();
    let mut worst = [0.0_f64; 9];
    for (m1, m2, vr) in [
        (1500.0, 2200.0, 25.0),
        (900.0, 3000.0, 15.0),
        (2000.0, 2000.0, 30.0),
    ] {
        let v = V2v::new(m1, &front1, m2, &front2, vr).unwrap();
        let [(k1, c1), (k2, c2)] = v.elements();
        let mu = v.reduced_mass();
        let force = move |s: &[f64; 5]| {
            let u1d = (k2 * s[0] - (k1 + k2) * s[2] + c2 * s[1]) / (c1 + c2);
            (k1 * s[2] + c1 * u1d, u1d)
        };
        let o = rk4(
            vr,
            move |s| {
                let (f, u1d) = force(s);
                [s[1], -f / mu, u1d, f / mu, s[3]]
            },
            move |s| force(s).0 / mu,
            1.0,
        );
        for (w, e) in worst.iter_mut().zip(compare(&v.relative(), &o)) {
            *w = w.max(e);
        }
        // Each vehicle's travel to 127 mm against the scaled oracle.
        for p in [v.pulse1(), v.pulse2()] {
            let t = p.time_to_travel(0.127).unwrap();
            let target = 0.127 / p.scale();
            let i = o.samples.iter().position(|(_, z)| z[4] >= target).unwrap();
            let (ta, za) = o.samples[i - 1];
            let (tb, zb) = o.samples[i];
            let t_ref = ta + (target - za[4]) / (zb[4] - za[4]) * (tb - ta);
            assert!((t - t_ref).abs() < 1e-6, "{t} vs {t_ref}");
        }
    }
    println!("V2V vs RK4 [dv(v), dv, x, s, ts, e, tm, peak, d]: {worst:?}");
    for (i, w) in worst.iter().enumerate() {
        assert!(*w < 1e-8, "quantity {i}: {w:e}");
    }
}

#[test]
fn v2v_limits_reproduce_barrier_pulses() {
    // Same wn and z (k1/k2 = m1/m2, c1/k1 = c2/k2): each vehicle's V2V pulse
    // is its own barrier pulse at the impact speed vr mu/m_i.
    let front = Kelvin::new(10.0, 0.25, 3.0).unwrap();
    let (m1, m2, vr) = (1200.0, 2500.0, 22.0);
    let v = V2v::new(m1, &front, m2, &front, vr).unwrap();
    let mu = v.reduced_mass();
    for (p, m) in [(v.pulse1(), m1), (v.pulse2(), m2)] {
        let barrier = front.with_impact_speed(vr * mu / m).unwrap();
        assert!((p.total_delta_v() - barrier.total_delta_v()).abs() < 1e-10);
        assert!((p.duration() - barrier.duration()).abs() < 1e-12);
        for i in 0..=40 {
            let t = i as f64 * 0.005;
            assert!(
                (p.decel(t) - barrier.decel(t)).abs() < 1e-9 * barrier.peak_decel(),
                "{t}"
            );
            assert!((p.sled_displacement(t) - barrier.sled_displacement(t)).abs() < 1e-12);
        }
        let rt = p.time_to_travel(0.127).unwrap();
        assert!((rt - barrier.time_to_travel(0.127).unwrap()).abs() < 1e-12);
    }
    let res = v.resultant().unwrap();
    assert!(res.restitution_error.abs() < 1e-12);
    // One mass -> infinity, its element rigid: the Kelvin barrier.
    let k1 = front.stiffness(m1);
    let c1 = front.damping_coefficient(m1);
    let v = V2v::from_elements(m1, k1, c1, 1e15, 1e9 * k1, 1e9 * c1, vr).unwrap();
    let barrier = front.with_impact_speed(vr).unwrap();
    let p = v.pulse1();
    assert!((p.restitution().unwrap() - barrier.restitution().unwrap()).abs() < 1e-8);
    assert!((p.duration() - barrier.duration()).abs() < 1e-9);
    assert!((p.peak_decel() - barrier.peak_decel()).abs() < 1e-6 * barrier.peak_decel());
    assert!(
        (p.time_to_travel(0.127).unwrap() - barrier.time_to_travel(0.127).unwrap()).abs() < 1e-9
    );
    assert!((v.vehicle1().crush_m - barrier.dynamic_crush().unwrap()).abs() < 1e-8);
}

#[test]
fn scaling_of_models_and_recorded_pulses() {
    // Spring-mass under a mass ratio r: C' = C sqrt(r), tm' = tm sqrt(r).
    let sm = SpringMass::new(15.0, 0.6).unwrap();
    for r in [0.5, 1.3, 2.0] {
        let s = sm.with_mass_ratio(r).unwrap();
        let sr: f64 = r.sqrt();
        assert!((s.dynamic_crush().unwrap() - 0.6 * sr).abs() < 1e-14);
        assert!((s.t_dynamic_crush().unwrap() - sm.t_dynamic_crush().unwrap() * sr).abs() < 1e-15);
        assert!((s.peak_decel() - sm.peak_decel() / sr).abs() < 1e-10);
        // The recorded-pulse scaling of a sampled spring-mass pulse is the
        // scaled model up to the linear interpolation.
        let period = 1e-4;
        let n = (sm.duration() / period) as usize + 1;
        let samples: Vec<f64> = (0..n).map(|i| sm.decel(i as f64 * period)).collect();
        let len = scaled_pulse_len(n, r).unwrap();
        let mut out = vec![0.0; len + 3];
        assert_eq!(scale_pulse(&samples, r, 1.0, &mut out), Ok(len));
        for (k, a) in out[..len].iter().enumerate() {
            let t = k as f64 * period;
            assert!((a - s.decel(t)).abs() < 2e-3 * s.peak_decel(), "{r} {t}");
        }
        // Kelvin: same k, c at mass r m.
        let kv = Kelvin::new(15.0, 0.2, 3.0).unwrap();
        let ks = kv.with_mass_ratio(r).unwrap();
        assert!((ks.damping_ratio() - 0.2 / sr).abs() < 1e-15);
        assert!((ks.stiffness(1000.0 * r) - kv.stiffness(1000.0)).abs() < 1e-8);
        assert!((ks.damping_coefficient(1000.0 * r) - kv.damping_coefficient(1000.0)).abs() < 1e-9);
    }
    // Speed ratio: the amplitude scales, the times do not.
    let mut out = [0.0; 4];
    assert_eq!(
        scale_pulse(&[0.0, 1.0, 2.0, 3.0], 1.0, 1.5, &mut out),
        Ok(4)
    );
    assert_eq!(out, [0.0, 1.5, 3.0, 4.5]);
    assert_eq!(scale_pulse(&[], 2.0, 1.0, &mut out), Ok(0));
}
