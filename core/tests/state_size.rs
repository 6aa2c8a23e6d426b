//! The evaluator's state size (docs/performance.md quotes it). The target is
//! 128 bytes for one clearance on the host for the free-flight state; the
//! belted occupant's state (`Option<RestrainedOccupant<N>>`, present in
//! every evaluator, used when a restraint is configured) comes on top, with
//! the per-clearance fields the requirement adds.

use rttf_core::Evaluator;
use rttf_core::occupant::RestrainedOccupant;

#[test]
fn evaluator_state_fits_the_budget() {
    let one = core::mem::size_of::<Evaluator<1>>();
    let two = core::mem::size_of::<Evaluator<2>>();
    let occ = core::mem::size_of::<Option<RestrainedOccupant<1>>>();
    println!(
        "size_of::<Evaluator<1>>() = {one} bytes, Evaluator<2> = {two} bytes, of which the occupant {occ}"
    );
    assert!(one - occ <= 136, "free-flight state {} bytes", one - occ);
    assert!(one <= 272, "{one} bytes");
    assert!(two <= one + 48);
}
