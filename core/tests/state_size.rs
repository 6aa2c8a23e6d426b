//! The evaluator's state size (docs/performance.md quotes it; the target is 128 bytes
//! for one clearance on the host).

#[test]
fn evaluator_state_fits_the_budget() {
    let one = core::mem::size_of::<rttf_core::Evaluator<1>>();
    let two = core::mem::size_of::<rttf_core::Evaluator<2>>();
    println!("size_of::<Evaluator<1>>() = {one} bytes, Evaluator<2> = {two} bytes");
    assert!(one <= 128, "{one} bytes");
    assert!(two <= one + 16);
}
