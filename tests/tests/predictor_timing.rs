//! The reference predictor's timing over the closed-form grid: what the
//! docs/core.md's timing table claims, held as a regression test.

use rttf_core::config::DEFAULT_FIRE_GATE_MPS;
use rttf_core::models::ModelKind;
use rttf_tests::{GRID_CLEARANCE, GRID_DELTA_V, GRID_DURATION, PredictorCase, predictor_case};

fn grid(gate: f32, mut f: impl FnMut(&PredictorCase)) {
    for kind in ModelKind::ALL {
        for &dv in &GRID_DELTA_V {
            for &t in &GRID_DURATION {
                for &c in &GRID_CLEARANCE {
                    f(&predictor_case(kind, dv, t, c, gate));
                }
            }
        }
    }
}

#[test]
fn default_gate_never_flags_a_no_fire_pulse_and_flags_every_must_fire_pulse() {
    grid(DEFAULT_FIRE_GATE_MPS, |case| {
        if case.delta_v_mps <= 3.6 {
            assert_eq!(case.flag_s, None, "no-fire pulse flagged: {case:?}");
        } else if case.rttf_s.is_some() {
            assert!(
                case.flag_s.is_some(),
                "must-fire pulse never flagged: {case:?}"
            );
        }
    });
}

/// How early (s) the flag without a gate may come, per family: the grid's
/// earliest flag (measured: sine and halfsine 12.63 ms, ESW 8.86, TESW
/// 20.87, haversine 21.60, front triangle 5.63, rear triangle 24.93 ms
/// before the RTTF) rounded up to the next half millisecond. The
/// projection holds the deceleration of the moment (and a ramp's jerk) over
/// the inflation time, so on a pulse that falls off before the RTTF it
/// projects too far and flags early: on the safe side for a must-fire
/// pulse, and the reason for the fire gate.
fn earliest_s(kind: ModelKind) -> f64 {
    match kind {
        ModelKind::Sine | ModelKind::Halfsine => 13.0e-3,
        ModelKind::Esw => 9.0e-3,
        ModelKind::Tesw => 21.0e-3,
        ModelKind::Haversine => 22.0e-3,
        ModelKind::FrontTriangle => 6.0e-3,
        ModelKind::RearTriangle => 25.0e-3,
        other => panic!("{other:?} is not a family of the grid"),
    }
}

#[test]
fn without_gate_the_flag_is_late_by_a_sample_at_most_but_haversines_and_early_bounded() {
    // Late: at most one sample (0.1 ms at 10 kHz; haversine 4.3 ms measured).
    let mut early_by_more_than_1_ms = 0;
    grid(0.0, |case| {
        let Some(late) = case.lateness_s() else {
            assert!(
                case.rttf_s.is_none(),
                "reachable clearance never flagged: {case:?}"
            );
            return;
        };
        let late_bound = if case.kind == ModelKind::Haversine {
            5.0e-3
        } else {
            1.0e-4 + 1.0e-9
        };
        assert!(late <= late_bound, "{:.2} ms late: {case:?}", late * 1e3);
        assert!(
            late >= -earliest_s(case.kind),
            "{:.2} ms early: {case:?}",
            -late * 1e3
        );
        if late < -1.0e-3 {
            early_by_more_than_1_ms += 1;
        }
    });
    // Early by more than 1 ms is common (453 cases of the grid): the
    // test of "within 1 ms" on both sides would not hold.
    assert_eq!(early_by_more_than_1_ms, 453);
}

#[test]
fn with_the_default_gate_the_flag_comes_when_the_gate_opens_or_in_time() {
    // The gate holds the flag until the velocity change exceeds it; from
    // then on the projection is as prompt as without a gate. So the flag
    // comes by the later of (RTTF + 1 ms) and (gate opening + 1 ms).
    use rttf_core::models::PulseModel;
    let gate = f64::from(DEFAULT_FIRE_GATE_MPS);
    grid(DEFAULT_FIRE_GATE_MPS, |case| {
        let (Some(rttf), Some(flag)) = (case.rttf_s, case.flag_s) else {
            return;
        };
        let model = rttf_tests::grid_model(case.kind, case.delta_v_mps, case.duration_s);
        let opens = (0..20_000)
            .map(|i| f64::from(i) * 1.0e-4)
            .find(|&t| model.delta_v(t) > gate)
            .expect("a must-fire pulse passes the gate");
        let bound = rttf.max(0.0).max(opens) + 1.0e-3;
        let haversine_slack = if case.kind == ModelKind::Haversine {
            4.0e-3
        } else {
            0.0
        };
        assert!(
            flag <= bound + haversine_slack,
            "flag {flag:.4} s, gate opens {opens:.4} s: {case:?}"
        );
    });
}
