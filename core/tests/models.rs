//! Closed-form pulse models: kinematics against numerical integration of the
//! deceleration, the identities of docs/method.md section 4, the fits, the
//! solver and the errors.

use rttf_core::models::{
    Esw, FrontTriangle, Halfsine, Haversine, Model, ModelError, ModelKind, PulseModel,
    RearTriangle, SpringMass, Tesw,
};
use std::f64::consts::PI;

const MPH: f64 = 0.447_04;

/// Composite 5-point Gauss-Legendre quadrature of `f` over `[a, b]`.
fn gauss<F: Fn(f64) -> f64>(f: F, a: f64, b: f64, panels: usize) -> f64 {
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
    if b <= a {
        return 0.0;
    }
    let h = (b - a) / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let mid = a + (p as f64 + 0.5) * h;
        for (x, w) in X.iter().zip(W) {
            sum += w * f(mid + 0.5 * h * x);
        }
    }
    0.5 * h * sum
}

/// Every model kind, several parameter sets, and the impact-speed variants.
fn models() -> Vec<Model> {
    let dv = 14.0 * MPH;
    let t = 0.1;
    let mut v: Vec<Model> = ModelKind::ALL
        .iter()
        .flat_map(|&k| {
            [
                Model::from_delta_v_duration(k, dv, t).unwrap(),
                Model::from_delta_v_crush(k, 35.0 * MPH, 0.58).unwrap(),
            ]
        })
        .collect();
    v.push(Tesw::from_ratio(dv, t, 1.0 / 3.0).unwrap().into());
    v.push(Tesw::from_ratio(dv, t, 0.45).unwrap().into());
    v.push(Tesw::from_ratio(dv, t, 2.0 / 3.0).unwrap().into());
    v.push(
        Halfsine::new(dv, t)
            .unwrap()
            .with_impact_speed(0.8 * dv)
            .unwrap()
            .into(),
    );
    v.push(
        Halfsine::new(dv, t)
            .unwrap()
            .with_impact_speed(1.3 * dv)
            .unwrap()
            .into(),
    );
    v.push(
        Haversine::new(dv, t)
            .unwrap()
            .with_impact_speed(0.9 * dv)
            .unwrap()
            .into(),
    );
    v.push(
        FrontTriangle::new(dv, t)
            .unwrap()
            .with_impact_speed(0.7 * dv)
            .unwrap()
            .into(),
    );
    v.push(
        RearTriangle::new(dv, t)
            .unwrap()
            .with_impact_speed(0.95 * dv)
            .unwrap()
            .into(),
    );
    v
}

/// Times from before the pulse to well after it, including its ends.
fn times(m: &Model) -> Vec<f64> {
    let t = m.duration();
    let mut v: Vec<f64> = (-10..=150).map(|i| t * f64::from(i) / 100.0).collect();
    v.extend([
        1e-9 * t,
        1e-4 * t,
        t * (1.0 - 1e-12),
        t * (1.0 + 1e-12),
        3.0 * t,
    ]);
    v
}

#[test]
fn closed_forms_match_numerical_integration() {
    for m in models() {
        let t_end = m.duration();
        let v0 = m.impact_speed();
        let scale_v = m.total_delta_v();
        let scale_s = scale_v * t_end;
        for t in times(&m) {
            let upto = t.min(t_end);
            let dv = gauss(|u| m.decel(u), 0.0, upto, 400);
            let s = gauss(|u| (t - u) * m.decel(u), 0.0, upto, 400);
            let x = if t > 0.0 { v0 * t - s } else { 0.0 };
            let what = format!("{:?} at t = {t}", m.kind());
            assert!((m.delta_v(t) - dv).abs() <= 1e-13 * scale_v, "dv {what}");
            assert!(
                (m.sled_displacement(t) - s).abs() <= 1e-13 * scale_s,
                "s {what}"
            );
            assert!(
                (m.vehicle_displacement(t) - x).abs() <= 1e-13 * scale_s,
                "x {what}"
            );
            if t > t_end || t < 0.0 {
                assert_eq!(m.decel(t), 0.0, "{what}");
            }
        }
    }
}

#[test]
fn sled_plus_vehicle_displacement_is_v0_t() {
    for m in models() {
        let v0 = m.impact_speed();
        for t in times(&m) {
            let lhs = m.sled_displacement(t) + m.vehicle_displacement(t);
            let rhs = if t > 0.0 { v0 * t } else { 0.0 };
            assert!(
                (lhs - rhs).abs() <= 4.0 * f64::EPSILON * (v0 * t.abs() + 1e-300) + 1e-18,
                "{:?} at {t}: {lhs} vs {rhs}",
                m.kind()
            );
        }
    }
}

#[test]
fn time_to_travel_inverts_sled_displacement() {
    for m in models() {
        let t_end = m.duration();
        for t in times(&m).into_iter().filter(|&t| t > 0.0) {
            let s = m.sled_displacement(t);
            let back = m.time_to_travel(s).unwrap();
            // Near t = 0 the travel is flat (s ~ t^2 or t^3): invert in s.
            let s_back = m.sled_displacement(back);
            assert!(
                (s_back - s).abs() <= 1e-14 * m.sled_displacement(2.0 * t_end),
                "{:?} at {t}",
                m.kind()
            );
            if t > 0.05 * t_end {
                assert!(
                    (back - t).abs() <= 1e-12 * t_end,
                    "{:?} at {t}: {back}",
                    m.kind()
                );
            }
        }
        assert_eq!(m.time_to_travel(0.0), Some(0.0));
        assert_eq!(m.time_to_travel(-1e-3), None);
        assert_eq!(m.time_to_travel(f64::NAN), None);
        assert_eq!(m.time_to_travel(f64::INFINITY), None);
    }
}

#[test]
fn esw_time_to_clearance_is_tm_sqrt_delta_over_c() {
    let esw = Esw::new(35.0 * MPH, 0.6).unwrap();
    let tm = esw.duration();
    let c = esw.dynamic_crush().unwrap();
    assert!((tm - 2.0 * 0.6 / (35.0 * MPH)).abs() < 1e-15);
    assert!((esw.level() - (35.0 * MPH).powi(2) / 1.2).abs() < 1e-12);
    for i in 1..=100 {
        let delta = c * f64::from(i) / 100.0;
        let t = esw.time_to_travel(delta).unwrap();
        assert!((t - tm * (delta / c).sqrt()).abs() < 1e-15, "{delta}");
    }
    // Past c the occupant flies at v0 relative to the stopped vehicle.
    let t = esw.time_to_travel(c + 0.1).unwrap();
    assert!((t - (tm + 0.1 / (35.0 * MPH))).abs() < 1e-15);
    // From duration: the same pulse.
    let same = Esw::from_duration(35.0 * MPH, tm).unwrap();
    assert!((same.dynamic_crush().unwrap() - c).abs() < 1e-15);
}

#[test]
fn shapes_with_same_dv_and_duration() {
    let dv = 30.0 * MPH;
    let t = 0.09;
    let hs = Halfsine::new(dv, t).unwrap();
    let hv = Haversine::new(dv, t).unwrap();
    let ft = FrontTriangle::new(dv, t).unwrap();
    let rt = RearTriangle::new(dv, t).unwrap();
    let shapes: [&dyn PulseModel; 4] = [&hs, &hv, &ft, &rt];
    for m in shapes {
        let c = m.dynamic_crush().unwrap();
        // dv(T) = v0: at rest at T, and s(T) + c = v0 T.
        assert!((m.delta_v(t) - dv).abs() < 1e-14 * dv);
        assert_eq!(m.t_dynamic_crush(), Some(t));
        assert!((m.sled_displacement(t) + c - dv * t).abs() < 1e-15);
    }
    // The symmetric pulses: s(T) = c, tc/tm = 1/2.
    for m in [&hs as &dyn PulseModel, &hv] {
        let c = m.dynamic_crush().unwrap();
        assert!((m.sled_displacement(t) - c).abs() < 1e-15);
        assert!((c - dv * t / 2.0).abs() < 1e-15);
        assert!((m.centroid_ratio().unwrap() - 0.5).abs() < 1e-14);
    }
    // Front-loaded: least crush, most sled travel; rear-loaded the reverse.
    let c = |m: &dyn PulseModel| m.dynamic_crush().unwrap();
    let s = |m: &dyn PulseModel| m.sled_displacement(t);
    assert!(c(&ft) < c(&hs) && c(&hs) < c(&rt));
    assert!(c(&ft) < c(&hv) && c(&hv) < c(&rt));
    assert!(s(&ft) > s(&hs) && s(&hs) > s(&rt));
    assert!(s(&ft) > s(&hv) && s(&hv) > s(&rt));
    assert!((c(&ft) - dv * t / 3.0).abs() < 1e-15);
    assert!((c(&rt) - 2.0 * dv * t / 3.0).abs() < 1e-15);
    assert!((ft.centroid_ratio().unwrap() - 1.0 / 3.0).abs() < 1e-14);
    assert!((rt.centroid_ratio().unwrap() - 2.0 / 3.0).abs() < 1e-14);
    // Peak decelerations: D = pi dv/(2T), 2 dv/T.
    assert!((hs.peak_decel() - PI * dv / (2.0 * t)).abs() < 1e-12);
    for m in [&hv as &dyn PulseModel, &ft, &rt] {
        assert!((m.peak_decel() - 2.0 * dv / t).abs() < 1e-12);
    }
    // Every clearance is reached first with the front-loaded triangle.
    for i in 1..50 {
        let delta = s(&rt) * f64::from(i) / 50.0;
        let tf = ft.time_to_travel(delta).unwrap();
        let th = hs.time_to_travel(delta).unwrap();
        let tr = rt.time_to_travel(delta).unwrap();
        assert!(tf < th && th < tr, "{delta}");
    }
}

#[test]
fn from_crush_round_trips() {
    let dv = 14.0 * MPH;
    let c = 0.254;
    for k in ModelKind::ALL {
        let m = Model::from_delta_v_crush(k, dv, c).unwrap();
        assert_eq!(m.kind(), k);
        assert!((m.dynamic_crush().unwrap() - c).abs() < 1e-15, "{k}");
        assert!((m.vehicle_displacement(m.t_dynamic_crush().unwrap()) - c).abs() < 1e-15);
        assert!(
            (m.delta_v(m.t_dynamic_crush().unwrap()) - dv).abs() < 1e-14,
            "{k}"
        );
        assert!((m.t_centroid().unwrap() - c / dv).abs() < 1e-15, "{k}");
    }
    // The durations solved from c.
    let t = |k| {
        Model::from_delta_v_crush(k, dv, c)
            .unwrap()
            .t_dynamic_crush()
            .unwrap()
    };
    assert!((t(ModelKind::Halfsine) - 2.0 * c / dv).abs() < 1e-15);
    assert!((t(ModelKind::Haversine) - 2.0 * c / dv).abs() < 1e-15);
    assert!((t(ModelKind::FrontTriangle) - 3.0 * c / dv).abs() < 1e-15);
    assert!((t(ModelKind::RearTriangle) - 1.5 * c / dv).abs() < 1e-15);
    assert!((t(ModelKind::Esw) - 2.0 * c / dv).abs() < 1e-15);
    assert!((t(ModelKind::Tesw) - c / (0.6 * dv)).abs() < 1e-15);
    assert!((t(ModelKind::Sine) - PI / 2.0 * c / dv).abs() < 1e-15);
}

#[test]
fn from_duration_and_centroid_ratios() {
    let dv = 20.0 * MPH;
    let t = 0.08;
    for k in ModelKind::ALL {
        let m = Model::from_delta_v_duration(k, dv, t).unwrap();
        assert!((m.duration() - t).abs() < 1e-16, "{k}");
        assert_eq!(m.impact_speed(), dv);
        let total = if k == ModelKind::Sine { 2.0 * dv } else { dv };
        assert!((m.total_delta_v() - total).abs() < 1e-14, "{k}");
        assert!((m.delta_v(t) - total).abs() < 1e-13, "{k}");
        let expect = match k {
            ModelKind::Sine => 2.0 / PI,
            ModelKind::Esw | ModelKind::Halfsine | ModelKind::Haversine => 0.5,
            ModelKind::Tesw => 0.6,
            ModelKind::FrontTriangle => 1.0 / 3.0,
            ModelKind::RearTriangle => 2.0 / 3.0,
            ModelKind::Kelvin | ModelKind::Maxwell | ModelKind::StandardSolid => {
                unreachable!("not in ModelKind::ALL")
            }
        };
        assert!((m.centroid_ratio().unwrap() - expect).abs() < 1e-13, "{k}");
        // The peak is the largest sampled deceleration.
        let sampled = (0..=10_000)
            .map(|i| m.decel(t * f64::from(i) / 10_000.0))
            .fold(0.0, f64::max);
        assert!((m.peak_decel() - sampled).abs() <= 1e-6 * sampled, "{k}");
        assert_eq!(
            m.starts_with_step(),
            m.decel(0.0) > 1e-9 * m.peak_decel(),
            "{k}"
        );
        assert_eq!(
            m.ends_with_step(),
            m.decel(t) > 1e-9 * m.peak_decel(),
            "{k}"
        );
    }
    let steps: Vec<_> = ModelKind::ALL
        .into_iter()
        .filter(|&k| {
            Model::from_delta_v_duration(k, dv, t)
                .unwrap()
                .starts_with_step()
        })
        .collect();
    assert_eq!(
        steps,
        [ModelKind::Esw, ModelKind::Tesw, ModelKind::FrontTriangle]
    );
}

#[test]
fn spring_mass_rebounds() {
    let v0 = 14.0 * MPH;
    let m = SpringMass::new(v0, 0.254).unwrap();
    let w = v0 / 0.254;
    assert!((m.omega() - w).abs() < 1e-14);
    let end = m.duration();
    assert!((end - PI / w).abs() < 1e-16);
    // At rest at tm = pi/(2w), leaves the barrier at -v0 at pi/w.
    let tm = m.t_dynamic_crush().unwrap();
    assert!((tm - PI / (2.0 * w)).abs() < 1e-16);
    assert!(m.vehicle_velocity(tm).abs() < 1e-14);
    assert!((m.vehicle_velocity(end) + v0).abs() < 1e-14);
    assert!(m.vehicle_displacement(end).abs() < 1e-15);
    assert!((m.vehicle_displacement(end + 0.01) + v0 * 0.01).abs() < 1e-15);
    assert!((m.t_centroid().unwrap() - 1.0 / w).abs() < 1e-16);
    // x/c + s/c = p.
    for i in 0..=30 {
        let p = f64::from(i) * 0.1;
        let t = p / w;
        let sum = (m.vehicle_displacement(t) + m.sled_displacement(t)) / 0.254;
        assert!((sum - p).abs() < 1e-14, "{p}");
    }
    let same = SpringMass::from_tm(v0, tm).unwrap();
    assert!((same.omega() - w).abs() < 1e-12);
    let same = SpringMass::from_pulse_duration(v0, end).unwrap();
    assert!((same.omega() - w).abs() < 1e-12);
}

#[test]
fn tesw_fits_and_limits() {
    let v0 = 35.0 * MPH;
    let tm = 0.075;
    // r = 1/2 is the ESW.
    let t = Tesw::from_ratio(v0, tm, 0.5).unwrap();
    let e = Esw::from_duration(v0, tm).unwrap();
    assert!((t.d0() - e.level()).abs() < 1e-12 && (t.d1() - e.level()).abs() < 1e-12);
    for i in -5..=150 {
        let s = tm * f64::from(i) / 100.0;
        assert!((t.decel(s) - e.decel(s)).abs() <= 1e-12 * e.level());
        assert!((t.delta_v(s) - e.delta_v(s)).abs() <= 1e-14 * v0);
        assert!((t.sled_displacement(s) - e.sled_displacement(s)).abs() <= 1e-15);
        assert!((t.vehicle_displacement(s) - e.vehicle_displacement(s)).abs() <= 1e-15);
    }
    for delta in [1e-4, 0.05, 0.2, 0.5, 1.5] {
        let (a, b) = (
            t.time_to_travel(delta).unwrap(),
            e.time_to_travel(delta).unwrap(),
        );
        assert!((a - b).abs() < 1e-15, "{delta}");
    }
    // d0, d1 from r; c = r v0 tm.
    let r = 0.55;
    let t = Tesw::from_ratio(v0, tm, r).unwrap();
    assert!((t.d0() - v0 / tm * (4.0 - 6.0 * r)).abs() < 1e-12);
    assert!((t.d1() - v0 / tm * (6.0 * r - 2.0)).abs() < 1e-12);
    assert!((t.dynamic_crush().unwrap() - r * v0 * tm).abs() < 1e-15);
    assert!((t.delta_v(tm) - v0).abs() < 1e-13);
    let via_c = Tesw::new(v0, r * v0 * tm, tm).unwrap();
    assert!((via_c.ratio() - r).abs() < 1e-15);
    // The ends of the range are the triangles.
    let ft = FrontTriangle::new(v0, tm).unwrap();
    let rt = RearTriangle::new(v0, tm).unwrap();
    let t3 = Tesw::from_ratio(v0, tm, 1.0 / 3.0).unwrap();
    let t23 = Tesw::from_ratio(v0, tm, 2.0 / 3.0).unwrap();
    assert_eq!(t3.d1(), 0.0);
    assert_eq!(t23.d0(), 0.0);
    assert!(t3.starts_with_step() && !t3.ends_with_step());
    assert!(!t23.starts_with_step() && t23.ends_with_step());
    for i in 0..=100 {
        let s = tm * f64::from(i) / 100.0;
        assert!((t3.sled_displacement(s) - ft.sled_displacement(s)).abs() < 1e-15);
        assert!((t23.sled_displacement(s) - rt.sled_displacement(s)).abs() < 1e-15);
    }
    // Outside [1/3, 2/3]: an error.
    for bad in [
        0.3,
        0.333,
        0.667,
        0.7,
        1.0,
        0.0,
        -0.5,
        f64::NAN,
        f64::INFINITY,
    ] {
        assert_eq!(
            Tesw::from_ratio(v0, tm, bad),
            Err(ModelError::CentroidRatio),
            "{bad}"
        );
    }
    assert_eq!(
        Tesw::new(v0, 0.3 * v0 * tm, tm),
        Err(ModelError::CentroidRatio)
    );
    assert_eq!(
        Tesw::new(v0, 0.7 * v0 * tm, tm),
        Err(ModelError::CentroidRatio)
    );
    assert_eq!(
        Tesw::from_crush_ratio(v0, 0.5, 0.2),
        Err(ModelError::CentroidRatio)
    );
    // A ratio off by rounding only is accepted and clamped.
    assert!(Tesw::from_ratio(v0, tm, 2.0 / 3.0 + 1e-15).is_ok());
}

#[test]
fn other_impact_speeds() {
    let dv = 20.0 * MPH;
    let t = 0.1;
    let v0 = 0.8 * dv;
    let shapes: [Model; 4] = [
        Halfsine::new(dv, t)
            .unwrap()
            .with_impact_speed(v0)
            .unwrap()
            .into(),
        Haversine::new(dv, t)
            .unwrap()
            .with_impact_speed(v0)
            .unwrap()
            .into(),
        FrontTriangle::new(dv, t)
            .unwrap()
            .with_impact_speed(v0)
            .unwrap()
            .into(),
        RearTriangle::new(dv, t)
            .unwrap()
            .with_impact_speed(v0)
            .unwrap()
            .into(),
    ];
    for m in shapes {
        let tm = m.t_dynamic_crush().unwrap();
        assert!(tm < t);
        assert!((m.delta_v(tm) - v0).abs() < 1e-13, "{:?}", m.kind());
        let c = m.dynamic_crush().unwrap();
        assert!((m.vehicle_displacement(tm) - c).abs() < 1e-15);
        // c is the largest displacement: the vehicle rebounds after tm.
        for i in 0..=300 {
            let s = 1.5 * t * f64::from(i) / 300.0;
            assert!(m.vehicle_displacement(s) <= c + 1e-15, "{:?} {s}", m.kind());
        }
        assert!(m.vehicle_velocity(t) < 0.0);
        // The sled displacement does not depend on v0.
        let base = Model::from_delta_v_duration(m.kind(), dv, t).unwrap();
        assert_eq!(m.sled_displacement(0.05), base.sled_displacement(0.05));
    }
    // Halfsine: tm = (2/w) asin(sqrt(v0/dv)).
    let hs = Halfsine::new(dv, t).unwrap().with_impact_speed(v0).unwrap();
    assert!((hs.t_dynamic_crush().unwrap() - 2.0 * t / PI * (0.8_f64).sqrt().asin()).abs() < 1e-15);
    // Never at rest when v0 > dv.
    let fast = Haversine::new(dv, t)
        .unwrap()
        .with_impact_speed(1.2 * dv)
        .unwrap();
    assert_eq!(fast.dynamic_crush(), None);
    assert_eq!(fast.t_dynamic_crush(), None);
    assert_eq!(fast.t_centroid(), None);
    assert_eq!(fast.centroid_ratio(), None);
    assert!((fast.vehicle_velocity(2.0 * t) - 0.2 * dv).abs() < 1e-13);
    assert_eq!(
        Halfsine::new(dv, t).unwrap().with_impact_speed(-1.0),
        Err(ModelError::Speed)
    );
}

#[test]
fn time_conventions() {
    for m in models() {
        assert_eq!(m.decel(-1e-9), 0.0);
        assert_eq!(m.delta_v(-1.0), 0.0);
        assert_eq!(m.sled_displacement(-1.0), 0.0);
        assert_eq!(m.vehicle_displacement(f64::NEG_INFINITY), 0.0);
        assert!(m.decel(f64::NAN).is_nan());
        assert!(m.delta_v(f64::NAN).is_nan());
        assert!(m.sled_displacement(f64::NAN).is_nan());
        assert!(m.vehicle_displacement(f64::NAN).is_nan());
        assert_eq!(m.decel(f64::INFINITY), 0.0);
        assert_eq!(m.delta_v(f64::INFINITY), m.total_delta_v());
        assert_eq!(m.sled_displacement(f64::INFINITY), f64::INFINITY);
        assert!(!m.vehicle_displacement(f64::INFINITY).is_nan());
        assert_eq!(m.required_time_to_fire(0.127, f64::NAN), None);
        let rttf = m.required_time_to_fire(0.127, 0.03).unwrap();
        assert!((rttf + 0.03 - m.time_to_travel(0.127).unwrap()).abs() < 1e-15);
    }
}

#[test]
fn invalid_parameters_are_errors() {
    use ModelError::{Crush, Duration, Overdetermined, Speed};
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e-9, 2e3] {
        assert_eq!(SpringMass::new(bad, 0.25), Err(Speed), "{bad}");
        assert_eq!(Esw::new(bad, 0.25), Err(Speed));
        assert_eq!(Halfsine::new(bad, 0.1), Err(Speed));
        assert_eq!(RearTriangle::from_crush(bad, 0.25), Err(Speed));
        assert_eq!(Tesw::new(bad, 0.25, 0.1), Err(Speed));
    }
    for bad in [0.0, -1.0, f64::NAN, f64::NEG_INFINITY, 1e-9, 2e3] {
        assert_eq!(SpringMass::new(6.0, bad), Err(Crush), "{bad}");
        assert_eq!(Esw::new(6.0, bad), Err(Crush));
        assert_eq!(Haversine::from_crush(6.0, bad), Err(Crush));
        assert_eq!(SpringMass::from_tm(6.0, bad), Err(Duration));
        assert_eq!(Esw::from_duration(6.0, bad), Err(Duration));
        assert_eq!(FrontTriangle::new(6.0, bad), Err(Duration));
        assert_eq!(Tesw::new(6.0, 0.25, bad), Err(Duration));
    }
    // A derived duration outside the range.
    assert_eq!(Halfsine::from_crush(1e-6, 900.0), Err(Duration));
    assert_eq!(
        Model::from_delta_v_crush_duration(ModelKind::Esw, 6.0, 0.25, 0.1),
        Err(Overdetermined)
    );
    let t = Model::from_delta_v_crush_duration(ModelKind::Tesw, 6.0, 0.25, 0.1).unwrap();
    assert!((t.centroid_ratio().unwrap() - 0.25 / 0.6).abs() < 1e-15);
    assert_eq!("nope".parse::<ModelKind>(), Err(ModelError::UnknownKind));
    assert_eq!(
        "Front-Triangle".parse::<ModelKind>(),
        Ok(ModelKind::FrontTriangle)
    );
    let names: Vec<_> = ModelKind::ALL.iter().map(|k| k.name()).collect();
    assert_eq!(
        names,
        [
            "sine",
            "esw",
            "tesw",
            "halfsine",
            "haversine",
            "front-triangle",
            "rear-triangle"
        ]
    );
}
