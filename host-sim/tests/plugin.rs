//! The C plug-in ABI end to end: `ffi/examples/plugin/window_plugin.c` is
//! built as a shared library with the system C compiler at test time, loaded
//! by `rttf_sim::plugin`, and must give exactly the fire step of rttf-core's
//! `window` on closed-form pulses; and the loader's errors are clear.

use std::path::PathBuf;

use rttf_core::sensing::{Algorithm, Sensor};
use rttf_core::{Config, Evaluator};
use rttf_sim::plugin::{ABI_VERSION, Plugin, PluginError, parse_lib_spec};

mod common;
use common::{build_so, window_plugin};

/// Closed-form pulses, in g (SAE J211, deceleration negative), 10 kHz.
fn pulses() -> Vec<(&'static str, Vec<f32>)> {
    let n = 2000;
    let t = |i: usize| i as f64 * 1e-4;
    let g = 9.806_65;
    // Halfsine 56 km/h over 90 ms; ESW 30 mph / 24 in (the 30 g plateau);
    // spring-mass 14 mph / 10 in; a 20 g square wave.
    let halfsine = |i| {
        let (dv, tt) = (56.0 / 3.6, 0.090);
        let d = if t(i) <= tt {
            dv * std::f64::consts::PI / (2.0 * tt) * (std::f64::consts::PI * t(i) / tt).sin()
        } else {
            0.0
        };
        (-d / g) as f32
    };
    let esw = |i| {
        let (v0, c) = (30.0 * 0.447_04, 24.0 * 0.0254);
        let a = v0 * v0 / (2.0 * c);
        let d = if t(i) <= 2.0 * c / v0 { a } else { 0.0 };
        (-d / g) as f32
    };
    let spring = |i| {
        let (v0, c) = (14.0 * 0.447_04, 10.0 * 0.0254);
        let w = v0 / c;
        let d = if w * t(i) <= std::f64::consts::PI {
            v0 * w * (w * t(i)).sin()
        } else {
            0.0
        };
        (-d / g) as f32
    };
    vec![
        ("halfsine 56 km/h 90 ms", (0..n).map(halfsine).collect()),
        ("ESW 30 mph 24 in", (0..n).map(esw).collect()),
        ("spring-mass 14 mph 10 in", (0..n).map(spring).collect()),
        ("square 20 g", vec![-20.0; n]),
    ]
}

#[test]
fn c_window_plugin_fires_at_the_step_of_the_rust_window() {
    let dir = tempfile::tempdir().unwrap();
    let plugin = Plugin::load(&window_plugin(dir.path())).unwrap();
    assert_eq!(plugin.name(), "c-window");
    for (window, threshold) in [
        (0.010f32, 1.0f32),
        (0.005, 0.5),
        (0.020, 2.5),
        (0.0005, 0.05),
        (0.0254, 3.0),
    ] {
        let rust: Algorithm = format!("window:window={window},threshold={threshold}")
            .parse()
            .unwrap();
        for (name, pulse) in pulses() {
            let config = Config::<1>::new(1.0e-4);
            let mut ev = Evaluator::new(&config).unwrap();
            let mut c_sensor = Sensor::new(plugin.instance(&[window, threshold]).unwrap());
            let mut r_sensor = Sensor::new(rust.clone());
            for &x in &pulse {
                ev.step(x);
                assert_eq!(
                    c_sensor.update(&ev),
                    r_sensor.update(&ev),
                    "{name} W={window}"
                );
            }
            assert!(r_sensor.fire_step().is_some(), "{name}: never fired");
            assert_eq!(
                c_sensor.fire_step(),
                r_sensor.fire_step(),
                "{name} W={window} T={threshold}"
            );
        }
    }
    // Defaults: the same as the Rust defaults.
    let mut ev = Evaluator::new(&Config::<1>::new(1.0e-4)).unwrap();
    let mut c = Sensor::new(plugin.instance(&[]).unwrap());
    let mut r = Sensor::new(Algorithm::new(rttf_core::sensing::AlgorithmKind::Window));
    for _ in 0..300 {
        ev.step(-20.0);
        c.update(&ev);
        r.update(&ev);
    }
    assert_eq!(c.fire_step(), r.fire_step());
    // Refused parameters are an error, not a crash.
    assert!(matches!(
        plugin.instance(&[1.0, 1.0]),
        Err(PluginError::Refused { .. })
    ));
    assert!(matches!(
        plugin.instance(&[0.01]),
        Err(PluginError::Refused { .. })
    ));
}

#[test]
fn loader_errors_are_clear() {
    let dir = tempfile::tempdir().unwrap();
    // Not found.
    let e = Plugin::load(&dir.path().join("nope.so")).unwrap_err();
    assert!(matches!(e, PluginError::NotFound(_)));
    assert!(
        e.to_string().contains("no such fire-algorithm library"),
        "{e}"
    );
    // Not a library.
    let junk = dir.path().join("junk.so");
    std::fs::write(&junk, b"not an ELF").unwrap();
    assert!(matches!(Plugin::load(&junk), Err(PluginError::Load { .. })));
    // A library without the entry symbol.
    let src = dir.path().join("empty.c");
    std::fs::write(&src, "int rttf_something_else(void) { return 1; }\n").unwrap();
    let e = Plugin::load(&build_so(dir.path(), "empty", &src)).unwrap_err();
    assert!(matches!(e, PluginError::MissingSymbol { .. }), "{e}");
    assert!(e.to_string().contains("rttf_algorithm_entry"), "{e}");
    // Another ABI version.
    let src = dir.path().join("v99.c");
    std::fs::write(
        &src,
        "#include \"rttf_algorithm.h\"\n\
         static const rttf_algorithm_vtable V = { 99u, \"future\", 0, 0, 0, 0 };\n\
         const rttf_algorithm_vtable *rttf_algorithm_entry(void) { return &V; }\n",
    )
    .unwrap();
    let e = Plugin::load(&build_so(dir.path(), "v99", &src)).unwrap_err();
    assert!(matches!(e, PluginError::Version { got: 99, .. }), "{e}");
    assert!(
        e.to_string()
            .contains(&format!("this rttf-sim speaks version {ABI_VERSION}")),
        "{e}"
    );
    // A NULL function.
    let src = dir.path().join("nulls.c");
    std::fs::write(
        &src,
        "#include \"rttf_algorithm.h\"\n\
         static const rttf_algorithm_vtable V = { RTTF_ALGORITHM_ABI_VERSION, \"half\", 0, 0, 0, 0 };\n\
         const rttf_algorithm_vtable *rttf_algorithm_entry(void) { return &V; }\n",
    )
    .unwrap();
    let e = Plugin::load(&build_so(dir.path(), "nulls", &src)).unwrap_err();
    assert!(
        matches!(
            e,
            PluginError::MissingFunction {
                function: "init",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn lib_specs() {
    assert_eq!(
        parse_lib_spec("a.so").unwrap(),
        (PathBuf::from("a.so"), vec![])
    );
    assert_eq!(
        parse_lib_spec("lib/a.so:0.01,1.5").unwrap(),
        (PathBuf::from("lib/a.so"), vec![0.01, 1.5])
    );
    assert!(parse_lib_spec("a.so:fast").is_err());
}
