//! The CSV reader on arbitrary bytes: a pulse it accepts is sound (two or
//! more finite samples, a positive period), its errors name the file, and
//! it reads the same bytes the same way twice.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use rttf_sim::input::ReadOptions;
use rttf_sim::input::csv::parse_csv;

mod common;

fuzz_target!(|data: &[u8]| {
    let path = Path::new("fuzz/pulse.csv");
    let first = parse_csv(path, data, &ReadOptions::default());
    match &first {
        Ok(p) => common::check_pulse(p),
        Err(e) => common::check_error(e, path),
    }
    let again = parse_csv(path, data, &ReadOptions::default());
    match (&first, &again) {
        (Ok(a), Ok(b)) => {
            assert_eq!(a.samples_mps2.len(), b.samples_mps2.len());
            assert!(
                a.samples_mps2
                    .iter()
                    .zip(&b.samples_mps2)
                    .all(|(x, y)| x.to_bits() == y.to_bits())
            );
        }
        (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
        _ => panic!("the same bytes read two ways"),
    }
});
