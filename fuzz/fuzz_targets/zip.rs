//! A `.zip` of a test (ISO-MME, EV5 or CSV inside, the seeds hold one of
//! each): the zip bundle and whichever reader its contents call. A pulse is
//! sound; errors name the archive (or `archive.zip/entry`); nothing past
//! the entry limit is inflated (the input is far smaller, so an entry that
//! claims more is refused).
#![no_main]

use libfuzzer_sys::fuzz_target;
use rttf_sim::input::{ReadOptions, read_pulse};

mod common;

fuzz_target!(|data: &[u8]| {
    let dir = common::scratch("zip");
    let z = dir.join("test.zip");
    std::fs::write(&z, data).unwrap();
    match read_pulse(&z, &ReadOptions::default()) {
        Ok(p) => common::check_pulse(&p),
        Err(e) => common::check_error(&e, &z),
    }
});
