//! The NHTSA EV5 reader: a test (`T.EV5` header and `T.001` curve, the
//! input's two parts split at `\n--8<--\n`) read from memory with
//! `read_pulse_from_memory`, by default and as curve 1 (what naming the
//! curve file `T.001` asks for). A pulse is sound; errors name a file of the
//! test.
//!
//! The folder on disk: one input in [`DISK_EVERY`] (by a hash of its
//! bytes, so an input always takes the same path) is also written to a
//! scratch folder and read with `read_pulse`, which must give the same
//! pulse or the same error as from memory; its curve file is then read by
//! its own path (a pulse sound, an error naming a file of the test; not
//! compared, since a curve named alone is first told apart from other
//! formats by its bytes). Memory and folder share everything after the
//! listing; the disk adds the listing, the bounded read and the curve's
//! format sniffing (about 300 edges). Writing and reading a folder costs
//! some ms an input, ten times a memory read: one in 32 on disk cost a
//! third of the executions; one in 128 costs a tenth to a quarter (45 s
//! runs from the campaign's corpus: 1 610 and 2 098 exec/s, 2 223 and
//! 2 314 with none).
#![no_main]

use libfuzzer_sys::fuzz_target;
use rttf_sim::input::{ReadOptions, read_pulse, read_pulse_from_memory};

mod common;

/// One input in this many is also read from a folder on disk.
const DISK_EVERY: u64 = 128;

fuzz_target!(|data: &[u8]| {
    let parts = common::split(data, 2);
    // Named as the scratch folder, which only the disk reads write.
    let t = common::scratch("ev5").join("T");
    let files = [("T.EV5", parts[0]), ("T.001", parts[1])];
    let mem = read_pulse_from_memory(&t, files, &ReadOptions::default());
    let curve_1 = ReadOptions::with_channel("1");
    for read in [&mem, &read_pulse_from_memory(&t, files, &curve_1)] {
        match read {
            Ok(p) => common::check_pulse(p),
            Err(e) => common::check_error(e, &t),
        }
    }
    if common::one_in(data, DISK_EVERY) {
        common::write_files(&t, &files);
        common::same_read(&read_pulse(&t, &ReadOptions::default()), &mem);
        match read_pulse(t.join("T.001"), &ReadOptions::default()) {
            Ok(p) => common::check_pulse(&p),
            Err(e) => common::check_error(&e, &t),
        }
    }
});
