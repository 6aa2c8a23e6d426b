//! The core `Evaluator` on arbitrary `f32` streams (raw bits: NaN,
//! infinities, subnormals, huge values) mixed with gaps, resets and fire
//! commands, under a configuration chosen by the input. Two evaluators get
//! the same operations, one sample by sample (`step`), the other in blocks
//! (`step_block`); checked after every operation:
//! * the two are in the same state (bit for bit: phase, steps, dv, travel,
//!   every clearance result, fire step, faults, events) and their outcomes
//!   are equal;
//! * the travel `s` and `dv` are finite;
//! * no counter goes down except at a reset (they saturate, never wrap).
#![no_main]

use libfuzzer_sys::fuzz_target;
use rttf_core::{Config, Evaluator, FaultCounters, SignConvention, StepOutcome, TimeOrigin};

fn state(ev: &Evaluator<3>) -> Vec<u64> {
    let opt_f = |x: Option<f32>| x.map_or(u64::MAX, |v| u64::from(v.to_bits()));
    let opt_u = |x: Option<u32>| x.map_or(u64::MAX, u64::from);
    let c = ev.faults();
    let mut v = vec![
        ev.phase() as u64,
        u64::from(ev.step_index()),
        u64::from(ev.delta_v().to_bits()),
        u64::from(ev.travel().to_bits()),
        u64::from(ev.kinematics().decel.to_bits()),
        opt_u(ev.fire_step()),
        u64::from(ev.reached_mask()),
        u64::from(ev.fire_required_mask()),
        u64::from(ev.degraded()),
        u64::from(ev.events()),
        u64::from(c.nan),
        u64::from(c.infinite),
        u64::from(c.saturated),
        u64::from(c.gaps),
        u64::from(c.missing_samples),
    ];
    for i in 0..ev.clearance_count() {
        let r = ev.clearance(i).expect("in range");
        v.extend([
            opt_f(r.t_clearance_s),
            opt_f(r.rttf_s),
            opt_u(r.known_step),
            opt_u(r.fire_required_step),
            opt_f(r.margin_s),
        ]);
    }
    v
}

fn counters_not_lower(now: &FaultCounters, before: &FaultCounters) -> bool {
    now.nan >= before.nan
        && now.infinite >= before.infinite
        && now.saturated >= before.saturated
        && now.gaps >= before.gaps
        && now.missing_samples >= before.missing_samples
}

struct Input<'a>(&'a [u8]);

impl Input<'_> {
    fn byte(&mut self) -> Option<u8> {
        let (&b, rest) = self.0.split_first()?;
        self.0 = rest;
        Some(b)
    }
    fn f32(&mut self) -> Option<f32> {
        let b = [self.byte()?, self.byte()?, self.byte()?, self.byte()?];
        Some(f32::from_le_bytes(b))
    }
}

fuzz_target!(|data: &[u8]| {
    let mut input = Input(data);
    let Some(flags) = input.byte() else { return };
    let rate = [1_000.0, 10_000.0, 20_000.0, 100_000.0][usize::from(flags & 3)];
    let mut config = Config::<3>::from_rate_hz(rate).with_clearances(&[0.127, 0.05, 0.3]);
    if flags & 4 != 0 {
        config = config.with_origin(TimeOrigin::Threshold);
    }
    if flags & 8 != 0 {
        config = config.with_sign(SignConvention::DecelerationPositive);
    }
    if flags & 16 != 0 {
        config = config.with_full_scale(200.0);
    }
    if flags & 32 != 0 {
        config = config.with_impact_speed(15.0);
    }
    if flags & 64 != 0 {
        // Short events and quiet: many event ends and re-arms.
        config = config.with_event_end(1.0e-3, 5.0e-3);
    }
    let Ok(mut one) = Evaluator::new(&config) else {
        return;
    };
    let mut block = one.clone();
    let mut samples: Vec<f32> = Vec::new();
    while let Some(op) = input.byte() {
        let before = *one.faults();
        let events_before = one.events();
        let (a, b): (StepOutcome, StepOutcome);
        let mut reset = false;
        match op % 8 {
            // A run of samples: raw bits, or a scaled byte (pulses).
            0..=3 => {
                let n = 1 + usize::from(op >> 3);
                samples.clear();
                for _ in 0..n {
                    let x = if op % 4 == 0 {
                        match input.f32() {
                            Some(x) => x,
                            None => break,
                        }
                    } else {
                        match input.byte() {
                            Some(v) => -f32::from(v) * 0.25,
                            None => break,
                        }
                    };
                    samples.push(x);
                }
                let mut sa = StepOutcome::default();
                for &x in &samples {
                    sa |= one.step(x);
                }
                a = sa;
                b = block.step_block(&samples);
            }
            4 => {
                let missing = match input.byte() {
                    Some(255) => u32::MAX,
                    Some(v) => u32::from(v),
                    None => 0,
                };
                a = one.report_gap(missing);
                b = block.report_gap(missing);
            }
            5 => {
                one.reset();
                block.reset();
                reset = true;
                a = StepOutcome::default();
                b = a;
            }
            _ => {
                let (x, y) = (one.command_fire(), block.command_fire());
                assert_eq!(x, y);
                a = StepOutcome::default();
                b = a;
            }
        }
        assert_eq!(a, b, "step and step_block outcomes differ");
        assert_eq!(
            state(&one),
            state(&block),
            "step and step_block states differ"
        );
        assert!(one.travel().is_finite() && one.delta_v().is_finite());
        if !reset {
            assert!(
                counters_not_lower(one.faults(), &before),
                "a counter went down"
            );
            assert!(one.events() >= events_before, "the event counter went down");
        }
    }
});
