//! The ISO-MME reader: a channel file alone (from its bytes), and a test
//! (`T.mme`, `Channel/T.chn`, `Channel/T.001`, the input's three parts
//! split at `\n--8<--\n`) read from memory with `read_pulse_from_memory`.
//! A channel file accepted has exactly `Number of samples` finite values; a
//! pulse is sound; errors name a file of the test.
//!
//! The folder on disk: one input in [`DISK_EVERY`] (by a hash of its
//! bytes, so an input always takes the same path) is also written to a
//! scratch folder and read with `read_pulse`, and must give the same pulse
//! or the same error as from memory. Memory and folder share everything
//! after the listing; the disk adds the listing, `open_regular` and the
//! bounded read (about 200 edges). Writing and reading a folder costs some
//! ms an input, ten times a memory read: one in 32 on disk cost a quarter
//! of the executions; one in 128 is within the noise (45 s runs from the
//! campaign's corpus: 2 502 and 2 740 exec/s, 2 086 and 3 130 with none).
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use rttf_sim::input::isomme::parse_channel_file;
use rttf_sim::input::{ReadOptions, read_pulse, read_pulse_from_memory};

mod common;

/// One input in this many is also read from a folder on disk.
const DISK_EVERY: u64 = 128;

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
    // Named as the scratch folder, which only the disk reads write.
    let t = common::scratch("isomme").join("T");
    let files = [
        ("T.mme", parts[0]),
        ("Channel/T.chn", parts[1]),
        ("Channel/T.001", parts[2]),
    ];
    let mem = read_pulse_from_memory(&t, files, &ReadOptions::default());
    match &mem {
        Ok(p) => common::check_pulse(p),
        Err(e) => common::check_error(e, &t),
    }
    if common::one_in(data, DISK_EVERY) {
        common::write_files(&t, &files);
        common::same_read(&read_pulse(&t, &ReadOptions::default()), &mem);
    }
});
