//! The NHTSA EV5 reader: a test folder (`T.EV5` header and `T.001`
//! curve, the input's two parts split at `\n--8<--\n`) read from disk. A
//! pulse is sound; errors name a file of the test.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rttf_sim::input::{ReadOptions, read_pulse};

mod common;

fuzz_target!(|data: &[u8]| {
    let parts = common::split(data, 2);
    let dir = common::scratch("ev5");
    let t = dir.join("T");
    std::fs::create_dir_all(&t).unwrap();
    std::fs::write(t.join("T.EV5"), parts[0]).unwrap();
    std::fs::write(t.join("T.001"), parts[1]).unwrap();
    match read_pulse(&t, &ReadOptions::default()) {
        Ok(p) => common::check_pulse(&p),
        Err(e) => common::check_error(&e, &t),
    }
    // The curve file named directly is read through its header.
    match read_pulse(t.join("T.001"), &ReadOptions::default()) {
        Ok(p) => common::check_pulse(&p),
        Err(e) => common::check_error(&e, &t),
    }
});
