//! Invariants of the impact models over random inputs.

use proptest::prelude::*;
use rttf_core::models::scaling::{scale_pulse, scaled_pulse_len};
use rttf_core::models::{Kelvin, Maxwell, PulseModel, SpringMass, StandardSolid, V2v};

/// Any f64, with the awkward values well represented.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>(),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-1.0),
        Just(0.0),
        Just(1.0 - 1e-12),
        -10.0..10.0f64,
        1e-7..2e3f64,
    ]
}

/// `s + x = v0 t`, `dv` non-decreasing up to `tm` and `s` non-decreasing,
/// `e` in (0, 1], `dv(ts) = (1 + e) v0`.
fn kinematic_invariants<M: PulseModel>(m: &M, tol: f64) -> Result<(), TestCaseError> {
    let v0 = m.impact_speed();
    let ts = m.duration();
    let e = m.restitution().unwrap();
    prop_assert!(e > 0.0 && e <= 1.0 + 1e-12, "e = {e}");
    prop_assert!((m.total_delta_v() - (1.0 + e) * v0).abs() <= 1e-9 * v0);
    let tm = m.t_dynamic_crush().unwrap();
    prop_assert!(tm > 0.0 && tm < ts);
    prop_assert!((m.delta_v(tm) - v0).abs() <= 1e-9 * v0);
    let (mut dv_prev, mut s_prev) = (0.0, 0.0);
    for i in 0..=60 {
        let t = 1.5 * ts * f64::from(i) / 60.0;
        let (x, s, dv) = (
            m.vehicle_displacement(t),
            m.sled_displacement(t),
            m.delta_v(t),
        );
        prop_assert!(
            (s + x - v0 * t).abs() <= tol * v0 * ts,
            "t {t}: {s} + {x} vs {}",
            v0 * t
        );
        prop_assert!(dv >= dv_prev - 1e-12 * v0, "dv falls at {t}");
        prop_assert!(s >= s_prev - 1e-12 * v0 * ts, "s falls at {t}");
        prop_assert!(m.decel(t) >= 0.0);
        dv_prev = dv;
        s_prev = s;
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn kelvin_invariants(v0 in 1.0..40.0f64, z in 0.0..0.99f64, f in 1.0..30.0f64) {
        let m = Kelvin::new(v0, z, f).unwrap();
        kinematic_invariants(&m, 1e-12)?;
        // Identification inverts the model.
        let back = Kelvin::from_barrier_test(v0, m.dynamic_crush().unwrap(), m.t_dynamic_crush().unwrap()).unwrap();
        prop_assert!((back.damping_ratio() - z).abs() < 1e-7, "{} vs {z}", back.damping_ratio());
        prop_assert!((back.frequency_hz() - f).abs() < 1e-7 * f);
    }

    #[test]
    fn maxwell_and_solid_invariants(
        v0 in 1.0..40.0f64,
        z in 0.0..0.95f64,
        f in 1.0..20.0f64,
        k1 in 1e4..1e6f64,
        k2 in 1e4..1e6f64,
        c in 1e3..1e5f64,
    ) {
        kinematic_invariants(&Maxwell::new(v0, z, f).unwrap(), 1e-12)?;
        if let Ok(m) = StandardSolid::from_elements(v0, 1500.0, k1, k2, c) {
            kinematic_invariants(&m, 1e-12)?;
        }
    }

    #[test]
    fn v2v_conserves_momentum_and_energy(
        m1 in 500.0..4000.0f64,
        m2 in 500.0..4000.0f64,
        z1 in 0.0..0.6f64,
        z2 in 0.0..0.6f64,
        f1 in 2.0..6.0f64,
        f2 in 2.0..6.0f64,
        vr in 5.0..40.0f64,
    ) {
        let a = Kelvin::new(10.0, z1, f1).unwrap();
        let b = Kelvin::new(10.0, z2, f2).unwrap();
        let v = V2v::new(m1, &a, m2, &b, vr).unwrap();
        let [p, q] = v.vehicles();
        prop_assert!((m1 * p.delta_v_mps - m2 * q.delta_v_mps).abs() <= 1e-9 * m1 * p.delta_v_mps);
        let ke = 0.5 * v.reduced_mass() * vr * vr;
        prop_assert!((p.energy_j + q.energy_j - ke).abs() <= 1e-8 * ke);
        let e = v.restitution();
        prop_assert!(e > 0.0 && e <= 1.0 + 1e-12);
        kinematic_invariants(&v.pulse1(), 1e-12)?;
        kinematic_invariants(&v.pulse2(), 1e-12)?;
    }

    #[test]
    fn spring_mass_mass_scaling(v0 in 1.0..40.0f64, c in 0.1..1.5f64, r in 0.1..10.0f64) {
        let m = SpringMass::new(v0, c).unwrap();
        let s = m.with_mass_ratio(r).unwrap();
        prop_assert!((s.dynamic_crush().unwrap() - c * r.sqrt()).abs() <= 1e-12 * c * r.sqrt());
        let tm = m.t_dynamic_crush().unwrap();
        prop_assert!((s.t_dynamic_crush().unwrap() - tm * r.sqrt()).abs() <= 1e-12 * tm * r.sqrt());
        prop_assert!((s.peak_decel() * r.sqrt() - m.peak_decel()).abs() <= 1e-12 * m.peak_decel());
    }

    #[test]
    fn models_never_panic(a in wild(), b in wild(), c in wild(), d in wild(), t in wild()) {
        if let Ok(m) = Kelvin::new(a, b, c) { let _ = (m.decel(t), m.time_to_travel(d), m.with_mass_ratio(d)); }
        if let Ok(m) = Kelvin::from_barrier_test(a, b, c) { let _ = m.sled_displacement(t); }
        if let Ok(m) = Maxwell::new(a, b, c) { let _ = (m.delta_v(t), m.time_to_travel(d)); }
        if let Ok(m) = StandardSolid::from_elements(a, 1500.0, b.abs() * 1e5, c.abs() * 1e5, d.abs() * 1e4) {
            let _ = (m.vehicle_displacement(t), m.time_to_travel(0.127));
        }
        let k = Kelvin::new(10.0, 0.2, 3.0).unwrap();
        if let Ok(v) = V2v::new(a, &k, b, &k, c) { let _ = v.pulse1().time_to_travel(d); }
        let n = scaled_pulse_len(16, a).unwrap_or(0).min(4096);
        let mut out = vec![0.0; n];
        let _ = scale_pulse(&[b; 16], a, c, &mut out);
    }
}
