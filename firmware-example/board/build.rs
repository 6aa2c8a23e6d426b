//! Generates the self-test pulse (compiled into flash) with its closed-form
//! RTTF and the fire step of the self-test's fire algorithm computed here on
//! the host (with the same `rttf-core`), and passes the linker script on the
//! target.

use std::env;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::fs;
use std::path::PathBuf;

/// 14 mph rigid-barrier test, dynamic crush c = 10 in, spring-mass model
/// (`docs/method.md`, section 4, check values).
const V0_MPS: f64 = 14.0 * 0.447_04;
const CRUSH_M: f64 = 10.0 * 0.0254;
const G0: f64 = 9.806_65;
const PERIOD_S: f64 = 1.0e-4;
/// 160 ms: the 127.5 ms halfsine and the 20 ms of quiet that end the event.
const SAMPLES: usize = 1600;
const INFLATION_S: f64 = 0.030;
const CLEARANCES_M: [f64; 2] = [5.0 * 0.0254, 6.0 * 0.0254];
/// The self-test's fire algorithm: `window` with its table defaults
/// (10 ms, 1.0 m/s).
const ALGORITHM_SPEC: &str = "window";

/// The fire step of [`ALGORITHM_SPEC`] on `pulse_g`, computed on the host:
/// the evaluator as the self-test configures it (its full scale, 200 g, is
/// never reached by this 16 g pulse; a host test checks the two agree),
/// the sensor latched, first fire of the event.
fn host_fire_step(pulse_g: &[f32]) -> u32 {
    use rttf_core::sensing::{Algorithm, Sensor};
    let clearances = CLEARANCES_M.map(|c| c as f32);
    let config = rttf_core::Config::<2>::new(PERIOD_S as f32).with_clearances(&clearances);
    let mut ev = rttf_core::Evaluator::new(&config).expect("self-test configuration");
    let algorithm: Algorithm = ALGORITHM_SPEC.parse().expect("self-test algorithm");
    let mut sensor = Sensor::new(algorithm);
    for &x in pulse_g {
        ev.step(x);
        sensor.update(&ev);
    }
    sensor
        .fire_step()
        .expect("the self-test algorithm fires on the pulse")
}

/// `p - sin p = target` for p in (0, 2 pi), by Newton from a bracketed start.
fn solve_p(target: f64) -> f64 {
    let mut p = (6.0 * target).cbrt().max(0.1);
    for _ in 0..60 {
        let f = p - p.sin() - target;
        let fp = 1.0 - p.cos();
        p -= f / fp;
    }
    p
}

fn main() {
    let out = PathBuf::from(env::var("OUT_DIR").expect("OUT_DIR"));
    let w = V0_MPS / CRUSH_M;
    let mut src = String::new();
    writeln!(
        src,
        "/// Sample period of [`PULSE_G`], s.\npub const PERIOD_S: f32 = {PERIOD_S:e};"
    )
    .unwrap();
    writeln!(
        src,
        "/// Impact speed, m/s.\npub const V0_MPS: f32 = {V0_MPS:?};"
    )
    .unwrap();
    writeln!(
        src,
        "/// Dynamic crush, m.\npub const CRUSH_M: f32 = {CRUSH_M:?};"
    )
    .unwrap();
    let mut expected = Vec::new();
    for delta in CLEARANCES_M {
        // s/c = p - sin p, p = w t (valid through the rebound, p < pi).
        let p = solve_p(delta / CRUSH_M);
        assert!(p < PI, "clearance reached after the pulse");
        expected.push(p / w - INFLATION_S);
    }
    // The worked cases of docs/method.md (section 4): 30.8 ms at 5 in, 34.9 ms at 6 in.
    assert!((expected[0] - 0.0308).abs() < 0.05e-3, "{expected:?}");
    assert!((expected[1] - 0.0349).abs() < 0.05e-3, "{expected:?}");
    writeln!(
        src,
        "/// Clearances, m (5 in and 6 in).\npub const CLEARANCES_M: [f32; 2] = [{:?}, {:?}];",
        CLEARANCES_M[0] as f32, CLEARANCES_M[1] as f32
    )
    .unwrap();
    writeln!(
        src,
        "/// Closed-form RTTF at each clearance, s (`t_delta - 30 ms`).\npub const EXPECTED_RTTF_S: [f32; 2] = [{:?}, {:?}];",
        expected[0] as f32, expected[1] as f32
    )
    .unwrap();
    writeln!(
        src,
        "/// The pulse, vehicle x acceleration in g (SAE J211: negative), {SAMPLES} samples at 10 kHz.\npub static PULSE_G: [f32; {SAMPLES}] = ["
    )
    .unwrap();
    let mut pulse = Vec::with_capacity(SAMPLES);
    for i in 0..SAMPLES {
        let t = i as f64 * PERIOD_S;
        // Halfsine deceleration v0 w sin(w t) until the vehicle leaves the
        // barrier at w t = pi, then nothing.
        let d = if w * t <= PI {
            V0_MPS * w * (w * t).sin()
        } else {
            0.0
        };
        let a_g = (-d / G0) as f32;
        pulse.push(a_g);
        write!(src, "{a_g:?},").unwrap();
        if i % 8 == 7 {
            src.push('\n');
        }
    }
    src.push_str("];\n");
    writeln!(
        src,
        "/// The self-test's fire algorithm (`NAME[:k=v,...]`, SI).\npub const ALGORITHM_SPEC: &str = {ALGORITHM_SPEC:?};"
    )
    .unwrap();
    writeln!(
        src,
        "/// Its latched fire step on [`PULSE_G`], computed on the host by the build script.\npub const EXPECTED_FIRE_STEP: u32 = {};",
        host_fire_step(&pulse)
    )
    .unwrap();
    // The firmware builds the algorithm from its code and the parameter
    // values (no text parsing on the target: the float parser alone is
    // 20 KB of flash).
    let algorithm: rttf_core::sensing::Algorithm =
        ALGORITHM_SPEC.parse().expect("self-test algorithm");
    writeln!(
        src,
        "/// [`ALGORITHM_SPEC`]'s kind code (`AlgorithmKind::code`).\npub const ALGORITHM_CODE: u8 = {};",
        algorithm.kind().code()
    )
    .unwrap();
    writeln!(
        src,
        "/// [`ALGORITHM_SPEC`]'s parameter values, in table order, SI.\npub const ALGORITHM_PARAMS: [f32; {}] = {:?};",
        algorithm.param_values().len(),
        algorithm.param_values()
    )
    .unwrap();
    fs::write(out.join("pulse.rs"), src).expect("write pulse.rs");

    // The linker script, on the target only.
    if env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("none") {
        fs::copy("memory.x", out.join("memory.x")).expect("copy memory.x");
        println!("cargo:rustc-link-search={}", out.display());
        println!("cargo:rustc-link-arg-bins=-Tlink.x");
        // defmt's linker script (its interned strings and the logger's
        // symbols), only with the `defmt` feature: the plain binaries link
        // exactly as before.
        if env::var_os("CARGO_FEATURE_DEFMT").is_some() {
            println!("cargo:rustc-link-arg-bins=-Tdefmt.x");
        }
    }
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=../../core/src");
}
