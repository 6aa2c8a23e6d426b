//! The ISO-MME reader: a channel file alone (from its bytes), and a test
//! folder (`T.mme`, `Channel/T.chn`, `Channel/T.001`, the input's three
//! parts split at `\n--8<--\n`) read from disk. A channel file accepted has
//! exactly `Number of samples` finite values; a pulse is sound; errors name
//! a file of the test.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use rttf_sim::input::isomme::parse_channel_file;
use rttf_sim::input::{ReadOptions, read_pulse};

mod common;

fuzz_target!(|data: &[u8]| {
    let parts = common::split(data, 3);
    let ch_path = Path::new("fuzz/T.001");
    match parse_channel_file(ch_path, parts[2]) {
        Ok(cf) => {
            assert!(cf.values.iter().all(|v| v.is_finite()));
            let n = cf
                .header
                .iter()
                .find(|h| h.key.eq_ignore_ascii_case("Number of samples"))
                .and_then(|h| h.value.parse::<u64>().ok());
            assert_eq!(
                n,
                Some(cf.values.len() as u64),
                "values vs Number of samples"
            );
            assert!(cf.sample_period_s.is_finite() && cf.sample_period_s > 0.0);
        }
        Err(e) => common::check_error(&e, ch_path),
    }
    let dir = common::scratch("isomme");
    let t = dir.join("T");
    std::fs::create_dir_all(t.join("Channel")).unwrap();
    std::fs::write(t.join("T.mme"), parts[0]).unwrap();
    std::fs::write(t.join("Channel/T.chn"), parts[1]).unwrap();
    std::fs::write(t.join("Channel/T.001"), parts[2]).unwrap();
    match read_pulse(&t, &ReadOptions::default()) {
        Ok(p) => common::check_pulse(&p),
        Err(e) => common::check_error(&e, &t),
    }
});
