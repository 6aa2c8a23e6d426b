//! Unit tests: the exported functions called from Rust, and the header.
#![allow(
    unsafe_code,
    clippy::undocumented_unsafe_blocks,
    clippy::borrow_as_ptr,
    clippy::ref_as_ptr,
    clippy::type_complexity
)]

use crate::api::*;
use crate::types::rttf_status as S;
use crate::*;
use core::ptr::{null, null_mut};

fn storage() -> Box<rttf_evaluator_storage> {
    Box::new(rttf_evaluator_storage {
        opaque: [0; RTTF_EVALUATOR_WORDS],
    })
}

fn init(storage: &mut rttf_evaluator_storage, config: &rttf_config) -> *mut rttf_evaluator {
    let mut ev = null_mut();
    let code = unsafe {
        rttf_init(
            (storage as *mut rttf_evaluator_storage).cast(),
            RTTF_EVALUATOR_SIZE,
            config,
            &mut ev,
        )
    };
    assert_eq!(code, S::RTTF_OK);
    assert_eq!(ev.cast(), storage as *mut rttf_evaluator_storage);
    ev
}

fn status(ev: *const rttf_evaluator) -> rttf_evaluator_status {
    let mut st = core::mem::MaybeUninit::uninit();
    assert_eq!(unsafe { rttf_get_status(ev, st.as_mut_ptr()) }, S::RTTF_OK);
    unsafe { st.assume_init() }
}

#[test]
fn header_is_up_to_date() {
    let dir = env!("CARGO_MANIFEST_DIR");
    let config = cbindgen::Config::from_file(format!("{dir}/cbindgen.toml")).unwrap();
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .expect("cbindgen failed")
        .write(&mut generated);
    let path = format!("{dir}/include/rttf.h");
    if std::env::var_os("RTTF_FFI_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "include/rttf.h is out of date with src/: run scripts/gen-header.sh and commit it"
    );
}

#[test]
fn sizes_fit_on_this_target() {
    println!(
        "size_of::<rttf_evaluator>() = {}, align = {}; reserved {} / {}",
        size_of::<rttf_evaluator>(),
        align_of::<rttf_evaluator>(),
        RTTF_EVALUATOR_SIZE,
        RTTF_EVALUATOR_ALIGN
    );
    assert!(size_of::<rttf_evaluator>() <= RTTF_EVALUATOR_SIZE);
}

#[test]
fn default_config_is_the_core_default() {
    let c = rttf_config_default(10_000.0);
    let core = convert::core_config(&c).unwrap();
    assert_eq!(
        core,
        rttf_core::Config::<RTTF_MAX_CLEARANCES>::from_rate_hz(10_000.0)
    );
    assert_eq!(unsafe { rttf_config_validate(&c) }, S::RTTF_OK);
}

#[test]
fn every_config_error_has_its_code() {
    let base = rttf_config_default(10_000.0);
    // Without the flag the restraint fields are not read.
    let mut c = base;
    c.restraint_damping = f32::NAN;
    assert_eq!(unsafe { rttf_config_validate(&c) }, S::RTTF_OK);
    let cases: [(fn(&mut rttf_config), S); 20] = [
        (|c| c.has_restraint = 2, S::RTTF_E_RESTRAINT_SLACK),
        (
            |c| {
                c.has_restraint = 1;
                c.restraint_frequency_hz = 7.8;
                c.restraint_slack_m = -0.01;
            },
            S::RTTF_E_RESTRAINT_SLACK,
        ),
        // `has_restraint` 1 with the default zeros: no frequency given.
        (|c| c.has_restraint = 1, S::RTTF_E_RESTRAINT_FREQUENCY),
        (
            |c| {
                c.has_restraint = 1;
                c.restraint_frequency_hz = 7.8;
                c.restraint_damping = 2.0;
            },
            S::RTTF_E_RESTRAINT_DAMPING,
        ),
        (|c| c.unit = 7, S::RTTF_E_UNIT),
        (|c| c.sign = 2, S::RTTF_E_SIGN),
        (|c| c.origin = u32::MAX, S::RTTF_E_ORIGIN),
        (|c| c.has_impact_speed = 2, S::RTTF_E_IMPACT_SPEED),
        (|c| c.sample_period_s = f32::NAN, S::RTTF_E_SAMPLE_PERIOD),
        (|c| c.sample_period_s = 0.01, S::RTTF_E_SAMPLE_PERIOD),
        (|c| c.clearance_count = 0, S::RTTF_E_CLEARANCE),
        (|c| c.clearances_m[0] = -0.1, S::RTTF_E_CLEARANCE),
        (|c| c.clearance_count = 5, S::RTTF_E_TOO_MANY_CLEARANCES),
        (
            |c| c.clearance_count = u32::MAX,
            S::RTTF_E_TOO_MANY_CLEARANCES,
        ),
        (|c| c.inflation_s = 2.0, S::RTTF_E_INFLATION_TIME),
        (|c| c.full_scale = 0.0, S::RTTF_E_FULL_SCALE),
        (
            |c| {
                c.has_impact_speed = 1;
                c.impact_speed_mps = 200.0;
            },
            S::RTTF_E_IMPACT_SPEED,
        ),
        (|c| c.event_threshold_mps2 = -1.0, S::RTTF_E_EVENT_THRESHOLD),
        (|c| c.debounce_s = 1.0, S::RTTF_E_EVENT_TIMING),
        (|c| c.fire_gate_mps = f32::INFINITY, S::RTTF_E_FIRE_GATE),
    ];
    for (i, (edit, code)) in cases.iter().enumerate() {
        let mut c = base;
        edit(&mut c);
        assert_eq!(unsafe { rttf_config_validate(&c) }, *code, "case {i}");
        let mut st = storage();
        let p: *mut rttf_evaluator_storage = &mut *st;
        let got = unsafe { rttf_init(p.cast(), RTTF_EVALUATOR_SIZE, &c, null_mut()) };
        assert_eq!(got, *code, "case {i}");
        // Nothing was written: the storage is still not initialised.
        let mut out = core::mem::MaybeUninit::uninit();
        let got = unsafe { rttf_get_status(p.cast(), out.as_mut_ptr()) };
        assert_eq!(got, S::RTTF_E_NOT_INITIALISED);
    }
}

/// The belted occupant through the C interface is rttf-core's, bit for
/// bit: the configuration carried, every clearance result (the belted
/// requirement and free flight beside it) and the occupant's figures.
#[test]
fn belted_occupant_is_the_cores() {
    let mut c = rttf_config_default(10_000.0);
    c.clearance_count = 2;
    c.clearances_m[1] = 0.1524;
    c.has_impact_speed = 1;
    c.impact_speed_mps = 15.0;
    c.has_restraint = 1;
    c.restraint_slack_m = 0.05;
    c.restraint_frequency_hz = 5.0;
    c.restraint_damping = 0.2;
    let converted = convert::core_config(&c).unwrap();
    let r = rttf_core::occupant::Restraint::new(0.05, 5.0, 0.2).unwrap();
    assert_eq!(converted.occupant, Some(r));
    assert_eq!(convert::c_config(&converted), c);
    let mut rust = rttf_core::Evaluator::<RTTF_MAX_CLEARANCES>::new(&converted).unwrap();
    let mut st = storage();
    let ev = init(&mut st, &c);
    // A 30 g halfsine of 100 ms at 10 kHz (J211: negative), then rest.
    let samples: Vec<f32> = (0..2000)
        .map(|k| {
            let t = f64::from(k) * 1.0e-4;
            if t < 0.1 {
                (-30.0 * (core::f64::consts::PI * t / 0.1).sin()) as f32
            } else {
                0.0
            }
        })
        .collect();
    for chunk in samples.chunks(37) {
        let mut out = rttf_outcome::default();
        let code = unsafe { rttf_step_block(ev, chunk.as_ptr(), chunk.len(), &mut out) };
        assert_eq!(code, S::RTTF_OK);
        let want = rust.step_block(chunk);
        assert_eq!(out, convert::outcome(want));
    }
    let got = status(ev);
    let o = rust.occupant().unwrap();
    assert!(got.has_occupant);
    assert_eq!(got.occupant_travel_m.to_bits(), o.travel().to_bits());
    assert_eq!(got.occupant_peak_decel_mps2, o.peak_decel().value);
    assert_eq!(got.occupant_contact_s, o.contact().unwrap().t_s);
    assert_eq!(got.ridedown_efficiency, o.ridedown_efficiency().unwrap());
    for i in 0..2 {
        let want = rust.clearance(i).unwrap();
        let cl = got.clearances[i];
        // Debug text: NaN (no margin) compares unequal as a value.
        assert_eq!(
            format!("{cl:?}"),
            format!("{:?}", convert::clearance(&want))
        );
        assert!(cl.has_rttf && cl.has_free_flight);
        assert_eq!(cl.t_clearance_s, want.t_clearance_s.unwrap());
        assert_eq!(cl.contact_velocity_mps, want.contact_velocity_mps.unwrap());
        assert_eq!(cl.t_free_flight_s, want.free_flight_t_s.unwrap());
        assert!(cl.t_clearance_s > cl.t_free_flight_s);
    }
    // Unbelted: no occupant, NaN figures, free flight is the requirement.
    let mut st2 = storage();
    let ev2 = init(&mut st2, &rttf_config_default(10_000.0));
    let plain = status(ev2);
    assert!(!plain.has_occupant && plain.occupant_travel_m.is_nan());
    assert!(plain.ridedown_efficiency.is_nan());
}

#[test]
fn pointer_errors() {
    let c = rttf_config_default(10_000.0);
    let mut st = storage();
    let p: *mut rttf_evaluator_storage = &mut *st;
    unsafe {
        let size = RTTF_EVALUATOR_SIZE;
        assert_eq!(rttf_init(null_mut(), size, &c, null_mut()), S::RTTF_E_NULL);
        assert_eq!(
            rttf_init(p.cast(), size, null(), null_mut()),
            S::RTTF_E_NULL
        );
        assert_eq!(
            rttf_init(p.cast(), size - 1, &c, null_mut()),
            S::RTTF_E_STORAGE_SIZE
        );
        let odd = p.cast::<u8>().add(4);
        assert_eq!(
            rttf_init(odd.cast(), size, &c, null_mut()),
            S::RTTF_E_ALIGNMENT
        );
        assert_eq!(rttf_step(null_mut(), 0.0, null_mut()), S::RTTF_E_NULL);
        assert_eq!(rttf_step(odd.cast(), 0.0, null_mut()), S::RTTF_E_ALIGNMENT);
        assert_eq!(
            rttf_step(p.cast(), 0.0, null_mut()),
            S::RTTF_E_NOT_INITIALISED
        );
        assert_eq!(rttf_command_fire(p.cast()), S::RTTF_E_NOT_INITIALISED);
        assert_eq!(rttf_reset(p.cast()), S::RTTF_E_NOT_INITIALISED);
        assert_eq!(rttf_config_validate(null()), S::RTTF_E_NULL);
    }
    let ev = init(&mut st, &c);
    unsafe {
        assert_eq!(rttf_get_status(ev, null_mut()), S::RTTF_E_NULL);
        let mut r = core::mem::MaybeUninit::uninit();
        assert_eq!(
            rttf_clearance_result(ev, 1, r.as_mut_ptr()),
            S::RTTF_E_RANGE
        );
        assert_eq!(rttf_clearance_result(ev, 0, r.as_mut_ptr()), S::RTTF_OK);
        assert_eq!(rttf_step_block(ev, null(), 3, null_mut()), S::RTTF_E_NULL);
        assert_eq!(rttf_step_block(ev, null(), 0, null_mut()), S::RTTF_OK);
        let x = [0.0_f32; 2];
        #[allow(clippy::cast_ptr_alignment)] // misaligned on purpose
        let odd = x.as_ptr().cast::<u8>().add(1).cast::<f32>();
        assert_eq!(rttf_step_block(ev, odd, 1, null_mut()), S::RTTF_E_ALIGNMENT);
        assert_eq!(
            rttf_step_block(ev, x.as_ptr(), usize::MAX, null_mut()),
            S::RTTF_E_RANGE
        );
        assert_eq!(rttf_command_fire(ev), S::RTTF_E_NO_EVENT);
        // Nothing above fed a sample.
        assert_eq!(
            status(ev).phase,
            rttf_phase::RTTF_PHASE_AWAITING_FIRST_SAMPLE
        );
    }
}

/// One clean sample, a NaN, an infinite, a saturated (full scale 100) and
/// two blocks (a NaN and a saturated sample; a saturated one), each with
/// its warning: 2 NaN, 1 infinite, 3 saturated samples.
fn step_each_fault(ev: *mut rttf_evaluator) {
    let block = [-1.0, -150.0, f32::NAN, -1.0];
    // SAFETY: `ev` is initialised in storage the caller owns; `block`
    // holds 4 floats.
    unsafe {
        assert_eq!(rttf_step(ev, -1.0, null_mut()), S::RTTF_OK);
        assert_eq!(rttf_step(ev, f32::NAN, null_mut()), S::RTTF_W_NON_FINITE);
        assert_eq!(
            rttf_step(ev, f32::NEG_INFINITY, null_mut()),
            S::RTTF_W_NON_FINITE
        );
        assert_eq!(rttf_step(ev, -100.0, null_mut()), S::RTTF_W_SATURATED);
        assert_eq!(
            rttf_step_block(ev, block.as_ptr(), 4, null_mut()),
            S::RTTF_W_NON_FINITE
        );
        assert_eq!(
            rttf_step_block(ev, block.as_ptr(), 2, null_mut()),
            S::RTTF_W_SATURATED
        );
    }
}

#[test]
fn warnings_for_sample_faults() {
    let mut c = rttf_config_default(10_000.0);
    c.full_scale = 100.0;
    let mut st = storage();
    let ev = init(&mut st, &c);
    step_each_fault(ev);
    unsafe {
        assert_eq!(rttf_report_gap(ev, 3, null_mut()), S::RTTF_OK);
    }
    let s = status(ev);
    assert_eq!(
        s.faults,
        rttf_faults {
            nan: 2,
            infinite: 1,
            saturated: 3,
            gaps: 1,
            missing_samples: 3
        }
    );
    assert!(s.degraded);
}

/// Sets the fault counters of the evaluator behind `ev` to `f`, as if that
/// many faults had been counted: the `u32::MAX` of a long-running ECU
/// without 4.3e9 steps. The counters are where `Evaluator::faults` points.
fn set_faults(ev: *mut rttf_evaluator, f: rttf_core::FaultCounters) {
    // SAFETY: `ev` is an initialised handle from `init`, whose storage the
    // test owns and no one else accesses. `inner` is derived from it;
    // `faults()` returns a reference to a field of that same evaluator, so
    // `offset` lands on the field, aligned, inside the storage; a
    // `FaultCounters` is plain `u32`s, valid for any values.
    unsafe {
        let inner = &raw mut (*ev).inner;
        let offset = core::ptr::from_ref((*inner).faults()).byte_offset_from(inner);
        inner
            .byte_offset(offset)
            .cast::<rttf_core::FaultCounters>()
            .write(f);
    }
}

/// Every fault counter at `u32::MAX`: stopped counting.
const ALL_SATURATED: rttf_core::FaultCounters = rttf_core::FaultCounters {
    nan: u32::MAX,
    infinite: u32::MAX,
    saturated: u32::MAX,
    gaps: u32::MAX,
    missing_samples: u32::MAX,
};

/// The warnings go on once the counters have saturated at `u32::MAX` and
/// stopped counting (the old warnings, read from a counter changing,
/// stopped there: `RTTF_OK` for a NaN).
#[test]
fn warnings_go_on_after_the_counters_saturate() {
    let mut c = rttf_config_default(10_000.0);
    c.full_scale = 100.0;
    let all_max = |f: rttf_faults| {
        [f.nan, f.infinite, f.saturated, f.gaps, f.missing_samples] == [u32::MAX; 5]
    };
    let mut st = storage();
    let ev = init(&mut st, &c);
    set_faults(ev, ALL_SATURATED);
    assert!(all_max(status(ev).faults));
    step_each_fault(ev);
    let clean = [-1.0_f32; 3];
    // SAFETY: `ev` is initialised in storage this test owns; `clean` holds
    // 3 floats.
    unsafe {
        assert_eq!(
            rttf_step(ev, f32::INFINITY, null_mut()),
            S::RTTF_W_NON_FINITE
        );
        assert_eq!(rttf_step(ev, 1.0e30, null_mut()), S::RTTF_W_SATURATED);
        assert_eq!(
            rttf_step_block(ev, clean.as_ptr(), 3, null_mut()),
            S::RTTF_OK
        );
    }
    // The faults were counted as far as a counter can: not at all.
    assert!(all_max(status(ev).faults));
    // One counter saturated, the others counting: a NaN with `nan` full
    // (the infinite counter does not move either).
    let mut st = storage();
    let ev = init(&mut st, &c);
    set_faults(
        ev,
        rttf_core::FaultCounters {
            nan: u32::MAX,
            ..Default::default()
        },
    );
    // SAFETY: as above.
    unsafe {
        assert_eq!(rttf_step(ev, f32::NAN, null_mut()), S::RTTF_W_NON_FINITE);
        let nan = [f32::NAN; 3];
        assert_eq!(
            rttf_step_block(ev, nan.as_ptr(), 3, null_mut()),
            S::RTTF_W_NON_FINITE
        );
    }
    assert_eq!(status(ev).faults.nan, u32::MAX);
    assert_eq!(status(ev).faults.infinite, 0);
}

/// Counter states: none counted, one short of saturating, each sample
/// counter saturated alone, all saturated.
fn counter_states() -> [rttf_core::FaultCounters; 6] {
    use rttf_core::FaultCounters;
    let max = u32::MAX;
    [
        FaultCounters::default(),
        FaultCounters {
            nan: max - 1,
            infinite: max - 1,
            saturated: max - 1,
            ..Default::default()
        },
        FaultCounters {
            nan: max,
            ..Default::default()
        },
        FaultCounters {
            infinite: max,
            ..Default::default()
        },
        FaultCounters {
            saturated: max,
            ..Default::default()
        },
        ALL_SATURATED,
    ]
}

/// Samples on both sides of a full scale `fs` and of every fault.
fn edge_samples(fs: f32) -> [f32; 18] {
    let below = f32::from_bits(fs.to_bits() - 1);
    [
        0.0,
        -0.0,
        -1.0,
        f32::MIN_POSITIVE,
        below,
        -below,
        fs,
        -fs,
        f32::from_bits(fs.to_bits() + 1),
        1.0e6,
        -1.0e6,
        f32::MAX,
        f32::MIN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NAN,
        -f32::NAN,
        f32::from_bits(0x7FC0_1234),
    ]
}

/// The warning `samples` should give: the evaluator's classification of
/// each (`Evaluator::sample_fault`), non-finite before saturated.
fn classified(ev: *const rttf_evaluator, samples: &[f32]) -> rttf_status {
    use rttf_core::SampleFault;
    // SAFETY: an initialised handle from `init`, not in use by a call.
    let ev = unsafe { &(*ev).inner };
    let faults: Vec<_> = samples.iter().map(|&x| ev.sample_fault(x)).collect();
    if faults.contains(&Some(SampleFault::NonFinite)) {
        S::RTTF_W_NON_FINITE
    } else if faults.contains(&Some(SampleFault::Saturated)) {
        S::RTTF_W_SATURATED
    } else {
        S::RTTF_OK
    }
}

/// Whatever the counters hold, the warning of a step is the evaluator's
/// classification of its sample, and the warning of a block is its
/// samples' (non-finite before saturated): over the edge values of three
/// full scales, six counter states and blocks drawn from those values.
#[test]
fn warning_is_the_classification_whatever_the_counters() {
    // In g: 100 g; none (the evaluator's 10^6 m/s^2, 101 972 g); in m/s^2:
    // 500 m/s^2.
    let mut configs = [rttf_config_default(10_000.0); 3];
    configs[0].full_scale = 100.0;
    configs[1].full_scale = f32::INFINITY;
    configs[2].unit = RTTF_UNIT_MPS2;
    configs[2].full_scale = 500.0;
    let mut seen = [0_u32; 3];
    let mut rng = 0x2545_F491_4F6C_DD1D_u64;
    for c in &configs {
        let fs = if c.full_scale.is_finite() {
            c.full_scale
        } else {
            1.0e6 / 9.806_65
        };
        let values = edge_samples(fs);
        for state in counter_states() {
            let mut st = storage();
            let ev = init(&mut st, c);
            for &x in &values {
                set_faults(ev, state);
                let want = classified(ev, &[x]);
                // SAFETY: `ev` is initialised in storage this test owns.
                assert_eq!(unsafe { rttf_step(ev, x, null_mut()) }, want, "{x:e}");
                seen[want as usize] += 1;
            }
            for _ in 0..64 {
                let mut block = [0.0_f32; 6];
                for x in &mut block {
                    rng ^= rng << 13;
                    rng ^= rng >> 7;
                    rng ^= rng << 17;
                    // Mostly clean samples, so that many blocks are clean.
                    *x = if rng.is_multiple_of(3) {
                        values[(rng >> 8) as usize % values.len()]
                    } else {
                        -1.0
                    };
                }
                set_faults(ev, state);
                let want = classified(ev, &block);
                // SAFETY: as above; `block` holds `block.len()` floats.
                let got = unsafe { rttf_step_block(ev, block.as_ptr(), block.len(), null_mut()) };
                assert_eq!(got, want, "{block:?} at {state:?}");
                seen[want as usize] += 1;
            }
        }
    }
    // Every outcome was met, many times.
    assert!(seen.iter().all(|&n| n > 50), "{seen:?}");
}

/// A 20 g square wave: the FFI gives exactly what the core gives.
#[test]
fn results_equal_the_core() {
    let mut c = rttf_config_default(10_000.0);
    c.clearance_count = 2;
    c.clearances_m[1] = 0.1524;
    let mut st = storage();
    let ev = init(&mut st, &c);
    let mut core_ev = rttf_core::Evaluator::new(&convert::core_config(&c).unwrap()).unwrap();
    let samples = [-20.0_f32; 2000];
    let mut reached = 0;
    for chunk in samples.chunks(7) {
        let mut o = rttf_outcome::default();
        unsafe { rttf_step_block(ev, chunk.as_ptr(), chunk.len(), &mut o) };
        reached |= o.reached_mask;
        if o.fire_required_mask != 0 {
            assert_eq!(unsafe { rttf_command_fire(ev) }, S::RTTF_OK);
        }
        let co = core_ev.step_block(chunk);
        if co.fire_required != 0 {
            core_ev.command_fire();
        }
    }
    assert_eq!(reached, 0b11);
    let s = status(ev);
    assert_eq!(s.clearance_count, 2);
    assert_eq!(s.step_index, core_ev.step_index());
    assert_eq!(s.travel_m, core_ev.travel());
    for i in 0..2 {
        let r = core_ev.clearance(i).unwrap();
        let got = s.clearances[i];
        assert_eq!(got, convert::clearance(&r));
        assert_eq!(got.rttf_s, r.rttf_s.unwrap());
        assert_eq!(got.known_step, r.known_step.unwrap());
        assert_eq!(got.fire_required_step, r.fire_required_step.unwrap());
        assert!(got.has_margin && got.margin_s == r.margin_s.unwrap());
    }
    assert!(s.clearances[2].known_step == RTTF_NO_STEP && s.clearances[2].rttf_s.is_nan());
    assert!((s.clearances[0].t_clearance_s - 0.035_987).abs() < 1e-5);
}

#[test]
fn every_code_has_a_message() {
    let unknown = c"unknown status code";
    let mut known = 0;
    for code in -100..100 {
        if types::message(code) != unknown {
            known += 1;
        }
    }
    assert_eq!(known, 32);
    let p = rttf_status_message(S::RTTF_E_NULL as i32);
    let s = unsafe { core::ffi::CStr::from_ptr(p) };
    assert_eq!(s, c"a required pointer is NULL");
}

/// The worked cases of docs/method.md: 14 mph, c = 10 in, spring-mass model.
#[test]
fn spring_mass_worked_cases() {
    let (v0, c) = (14.0 * 0.447_04, 10.0 * 0.0254);
    let mut t = 0.0;
    let mut rttf = 0.0;
    unsafe {
        assert_eq!(
            rttf_model_time_to_travel(RTTF_MODEL_SPRING_MASS, v0, c, 0.127, &mut t),
            S::RTTF_OK
        );
        assert_eq!(
            rttf_model_required_time_to_fire(
                RTTF_MODEL_SPRING_MASS,
                v0,
                c,
                0.1524,
                0.030,
                &mut rttf
            ),
            S::RTTF_OK
        );
    }
    assert!((t - 0.0608).abs() < 1e-4, "{t}");
    assert!((rttf - 0.0349).abs() < 1e-4, "{rttf}");
    // ESW: t = tm sqrt(delta / c).
    unsafe {
        assert_eq!(
            rttf_model_time_to_travel(RTTF_MODEL_ESW, v0, c, 0.127, &mut t),
            S::RTTF_OK
        );
    }
    assert!((t - 2.0 * c / v0 * (0.5_f64).sqrt()).abs() < 1e-12);
    let mut s = 0.0;
    unsafe {
        assert_eq!(
            rttf_model_sled_displacement(RTTF_MODEL_ESW, v0, c, t, &mut s),
            S::RTTF_OK
        );
    }
    assert!((s - 0.127).abs() < 1e-12);
}

#[test]
fn model_errors() {
    let mut t = 0.0;
    unsafe {
        assert_eq!(
            rttf_model_time_to_travel(7, 6.0, 0.25, 0.127, &mut t),
            S::RTTF_E_MODEL_KIND
        );
        assert_eq!(
            rttf_model_time_to_travel(0, -6.0, 0.25, 0.127, &mut t),
            S::RTTF_E_MODEL_SPEED
        );
        assert_eq!(
            rttf_model_time_to_travel(1, 6.0, f64::NAN, 0.127, &mut t),
            S::RTTF_E_MODEL_CRUSH
        );
        assert_eq!(
            rttf_model_time_to_travel(1, 6.0, 0.25, -1.0, &mut t),
            S::RTTF_E_RANGE
        );
        assert_eq!(
            rttf_model_time_to_travel(1, 6.0, 0.25, 0.127, null_mut()),
            S::RTTF_E_NULL
        );
        assert_eq!(
            rttf_model_required_time_to_fire(1, 6.0, 0.25, 0.127, f64::NAN, &mut t),
            S::RTTF_E_RANGE
        );
        assert_eq!(
            rttf_model_sled_displacement(1, 6.0, 0.25, f64::INFINITY, &mut t),
            S::RTTF_E_RANGE
        );
    }
    assert_eq!(t, 0.0);
}

#[test]
fn every_core_model_is_offered_and_matches_the_core() {
    use rttf_core::models::{Model, ModelKind, PulseModel};
    let kinds = [
        (crate::types::RTTF_MODEL_SPRING_MASS, ModelKind::Sine),
        (crate::types::RTTF_MODEL_ESW, ModelKind::Esw),
        (crate::types::RTTF_MODEL_TESW, ModelKind::Tesw),
        (crate::types::RTTF_MODEL_HALFSINE, ModelKind::Halfsine),
        (crate::types::RTTF_MODEL_HAVERSINE, ModelKind::Haversine),
        (
            crate::types::RTTF_MODEL_FRONT_TRIANGLE,
            ModelKind::FrontTriangle,
        ),
        (
            crate::types::RTTF_MODEL_REAR_TRIANGLE,
            ModelKind::RearTriangle,
        ),
    ];
    for (code, kind) in kinds {
        let mut t = 0.0;
        let got = unsafe { rttf_model_time_to_travel(code, 6.0, 0.25, 0.127, &mut t) };
        assert_eq!(got, S::RTTF_OK, "{kind}");
        let want = Model::from_delta_v_crush(kind, 6.0, 0.25)
            .unwrap()
            .time_to_travel(0.127)
            .unwrap();
        assert_eq!(t, want, "{kind}");
    }
}

#[test]
#[allow(clippy::too_many_lines)] // one scenario, read top to bottom
fn sensor_in_c_storage_matches_the_core_sensor() {
    use crate::sensor::*;
    use rttf_core::sensing::{Algorithm, AlgorithmKind, Sensor};
    let mut evs = rttf_evaluator_storage {
        opaque: [0; crate::RTTF_EVALUATOR_WORDS],
    };
    let mut ss = crate::rttf_sensor_storage {
        opaque: [0; crate::RTTF_SENSOR_WORDS],
    };
    let mut n = 0usize;
    for kind in AlgorithmKind::ALL {
        let code = u32::from(kind.code());
        assert_eq!(
            unsafe { rttf_algorithm_param_count(code, &raw mut n) },
            S::RTTF_OK
        );
        assert_eq!(n, kind.params().len());
        let cfg = rttf_config_default(10_000.0);
        let mut ev = core::ptr::null_mut();
        assert_eq!(
            unsafe {
                rttf_init(
                    (&raw mut evs).cast(),
                    size_of_val(&evs),
                    &raw const cfg,
                    &raw mut ev,
                )
            },
            S::RTTF_OK
        );
        let mut sensor = core::ptr::null_mut();
        assert_eq!(
            unsafe {
                rttf_sensor_init(
                    (&raw mut ss).cast(),
                    size_of_val(&ss),
                    code,
                    core::ptr::null(),
                    0,
                    &raw mut sensor,
                )
            },
            S::RTTF_OK
        );
        let mut core_ev =
            rttf_core::Evaluator::<4>::new(&convert::core_config(&cfg).unwrap()).unwrap();
        let mut core_sensor = Sensor::new(Algorithm::new(kind));
        let mut fired = false;
        for _ in 0..800 {
            unsafe { rttf_step(ev, -20.0, core::ptr::null_mut()) };
            assert_eq!(
                unsafe { rttf_sensor_update(sensor, ev, &raw mut fired) },
                S::RTTF_OK
            );
            core_ev.step(-20.0);
            assert_eq!(fired, core_sensor.update(&core_ev));
        }
        let mut step = 0u32;
        assert_eq!(
            unsafe { rttf_sensor_fire_step(sensor, &raw mut step) },
            S::RTTF_OK
        );
        assert_eq!(Some(step), core_sensor.fire_step(), "{kind}");
        // The input C sees is the core's, field for field.
        let mut input = crate::rttf_sensing_input::default();
        let st = unsafe { rttf_sensing_input_get(ev, &raw mut input) };
        match core_ev.sensing_input() {
            Some(i) => {
                assert_eq!(st, S::RTTF_OK);
                assert_eq!(rttf_core::sensing::SensingInput::from(&input), i);
            }
            None => assert_eq!(st, S::RTTF_E_NO_EVENT),
        }
    }
    // Parameters by name and index, checked against the table.
    let mut sensor = core::ptr::null_mut();
    let params = [0.02f32, 1.5];
    assert_eq!(
        unsafe {
            rttf_sensor_init(
                (&raw mut ss).cast(),
                size_of_val(&ss),
                2,
                params.as_ptr(),
                2,
                &raw mut sensor,
            )
        },
        S::RTTF_OK
    );
    let mut v = 0.0f32;
    assert_eq!(
        unsafe { rttf_sensor_get_param(sensor, 1, &raw mut v) },
        S::RTTF_OK
    );
    assert_eq!(v, 1.5);
    assert_eq!(
        unsafe { rttf_sensor_set_param(sensor, c"threshold".as_ptr(), 2.0) },
        S::RTTF_OK
    );
    assert_eq!(
        unsafe { rttf_sensor_get_param(sensor, 1, &raw mut v) },
        S::RTTF_OK
    );
    assert_eq!(v, 2.0);
    assert_eq!(
        unsafe { rttf_sensor_set_param(sensor, c"speed".as_ptr(), 2.0) },
        S::RTTF_E_ALGORITHM_PARAM
    );
    assert_eq!(
        unsafe { rttf_sensor_set_param(sensor, c"threshold".as_ptr(), f32::NAN) },
        S::RTTF_E_ALGORITHM_RANGE
    );
    assert_eq!(
        unsafe { rttf_sensor_set_param_index(sensor, 2, 1.0) },
        S::RTTF_E_ALGORITHM_PARAM
    );
    assert_eq!(
        unsafe { rttf_sensor_set_param_index(sensor, 0, 0.005) },
        S::RTTF_OK
    );
    // Errors.
    assert_eq!(
        unsafe {
            rttf_sensor_init(
                (&raw mut ss).cast(),
                size_of_val(&ss),
                9,
                core::ptr::null(),
                0,
                core::ptr::null_mut(),
            )
        },
        S::RTTF_E_ALGORITHM_KIND
    );
    assert_eq!(
        unsafe {
            rttf_sensor_init(
                (&raw mut ss).cast(),
                size_of_val(&ss),
                2,
                params.as_ptr(),
                1,
                core::ptr::null_mut(),
            )
        },
        S::RTTF_E_ALGORITHM_PARAM
    );
    assert_eq!(
        unsafe {
            rttf_sensor_init(
                (&raw mut ss).cast(),
                16,
                2,
                core::ptr::null(),
                0,
                core::ptr::null_mut(),
            )
        },
        S::RTTF_E_STORAGE_SIZE
    );
    let mut blank = crate::rttf_sensor_storage {
        opaque: [0; crate::RTTF_SENSOR_WORDS],
    };
    assert_eq!(
        unsafe { rttf_sensor_reset((&raw mut blank).cast()) },
        S::RTTF_E_NOT_INITIALISED
    );
}

#[test]
fn impact_models_give_the_method_s_check_values() {
    // docs/method.md section 7: a 35 mph barrier test with C = 600 mm at
    // tm = 75 ms is a Kelvin front with z 0.2835, f 2.840 Hz, e 0.468, and
    // t(127 mm) 36.56 ms (RTTF 6.56 ms).
    let v0 = 35.0 * 0.447_04;
    let mut k = rttf_impact_model::default();
    assert_eq!(
        unsafe { rttf_model_kelvin_from_barrier_test(v0, 0.600, 0.075, &mut k) },
        S::RTTF_OK
    );
    assert!((k.damping_ratio - 0.2835).abs() < 1e-4, "{k:?}");
    assert!((k.frequency_hz - 2.840).abs() < 1e-3);
    assert!((k.restitution - 0.468).abs() < 1e-3);
    assert!((k.crush_m - 0.600).abs() < 1e-9 && (k.t_crush_s - 0.075).abs() < 1e-9);
    assert!(
        (k.t_separation_s - 0.150).abs() < 1e-9,
        "separation at 2 tm"
    );
    let (mut m, mut rttf) = (rttf_impact_model::default(), 0.0);
    assert_eq!(
        unsafe {
            rttf_model_lumped(
                0,
                v0,
                k.damping_ratio,
                k.frequency_hz,
                0.127,
                0.030,
                &mut m,
                &mut rttf,
            )
        },
        S::RTTF_OK
    );
    assert!((rttf - 0.006_56).abs() < 0.01e-3, "{rttf}");
    assert_eq!(m.restitution, k.restitution);
    // Maxwell with the same z and f: its own closed form e = exp(-pi z / sqrt(1 - z^2)).
    assert_eq!(
        unsafe { rttf_model_lumped(1, v0, 0.35, 3.2, 0.127, 0.030, &mut m, &mut rttf) },
        S::RTTF_OK
    );
    let e = (-core::f64::consts::PI * 0.35 / (1.0f64 - 0.35 * 0.35).sqrt()).exp();
    assert!((m.restitution - e).abs() < 1e-9, "{m:?}");

    // The head-on check: 1500 kg (that front) against 2200 kg (35 mph,
    // C 550 mm, tm 70 ms) at 90 km/h.
    let mut k2 = rttf_impact_model::default();
    assert_eq!(
        unsafe { rttf_model_kelvin_from_barrier_test(v0, 0.550, 0.070, &mut k2) },
        S::RTTF_OK
    );
    let mut r = rttf_v2v_result::default();
    assert_eq!(
        unsafe {
            rttf_model_v2v(
                1500.0,
                k.damping_ratio,
                k.frequency_hz,
                2200.0,
                k2.damping_ratio,
                k2.frequency_hz,
                25.0,
                0.127,
                0.030,
                &mut r,
            )
        },
        S::RTTF_OK
    );
    assert!((r.restitution - 0.4569).abs() < 1e-4, "{r:?}");
    assert!((r.t_separation_s - 0.1460).abs() < 0.1e-3);
    assert!((r.delta_v_mps[0] - 21.66).abs() < 0.01 && (r.delta_v_mps[1] - 14.77).abs() < 0.01);
    assert!(
        (r.peak_decel_mps2[0] - 220.2).abs() < 0.1 && (r.peak_decel_mps2[1] - 150.1).abs() < 0.1
    );
    assert!((r.rttf_s[0] - 0.006_65).abs() < 0.01e-3 && (r.rttf_s[1] - 0.013_96).abs() < 0.01e-3);
    // Momentum: m1 dv1 = m2 dv2.
    assert!((1500.0 * r.delta_v_mps[0] - 2200.0 * r.delta_v_mps[1]).abs() < 1e-6);
}

#[test]
fn impact_model_errors() {
    let v0 = 15.0;
    let mut k = rttf_impact_model::default();
    // tc/tm = C / (v0 tm) = 0.9: no Kelvin element gives it.
    assert_eq!(
        unsafe { rttf_model_kelvin_from_barrier_test(v0, 0.9 * v0 * 0.08, 0.08, &mut k) },
        S::RTTF_E_MODEL_CENTROID_RATIO
    );
    assert_eq!(
        unsafe { rttf_model_kelvin_from_barrier_test(v0, 0.6, 0.075, null_mut()) },
        S::RTTF_E_NULL
    );
    let mut t = 0.0;
    // An overdamped structure (z >= 1) is out of range.
    assert_eq!(
        unsafe { rttf_model_lumped(0, v0, 1.0, 3.0, 0.127, 0.03, &mut k, &mut t) },
        S::RTTF_E_RANGE
    );
    assert_eq!(
        unsafe { rttf_model_lumped(0, v0, 0.3, 3.0, -0.1, 0.03, &mut k, &mut t) },
        S::RTTF_E_RANGE
    );
    let mut r = rttf_v2v_result::default();
    assert_eq!(
        unsafe { rttf_model_v2v(-1.0, 0.3, 3.0, 1000.0, 0.3, 3.0, 20.0, 0.127, 0.03, &mut r) },
        S::RTTF_E_RANGE
    );
}

/// The C texts of the configuration errors are core's `Display`, one each.
#[test]
fn config_error_texts_are_cores() {
    for e in rttf_core::ConfigError::ALL {
        let status = rttf_status::from(e);
        let p = rttf_status_message(status as i32);
        let s = unsafe { core::ffi::CStr::from_ptr(p) };
        assert_eq!(s.to_str().unwrap(), e.to_string(), "{e:?}");
    }
}
