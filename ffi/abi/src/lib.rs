//! # rttf-c-abi
//!
//! The C types that two sides of rttf's C boundary share, declared once:
//! the C library (`rttf-ffi`, which re-exports them and from whose sources
//! cbindgen writes `ffi/include/rttf.h`) and the host's loader of fire
//! algorithms written in C (`rttf-sim`'s `plugin.rs`, the other end of
//! `ffi/include/rttf_algorithm.h`).
//!
//! * [`rttf_sensing_input`]: what a fire algorithm sees at one step,
//!   rttf-core's [`SensingInput`] field for field, with the one conversion
//!   each way.
//! * [`rttf_algorithm_vtable`], [`RTTF_ALGORITHM_ABI_VERSION`],
//!   [`RTTF_ALGORITHM_ENTRY_SYMBOL`]: the plug-in ABI that
//!   `rttf_algorithm.h` declares for C.
//!
//! Every type is `#[repr(C)]`, and its layout is checked at compile time
//! against the numbers the C headers assert. `no_std`, no `unsafe`: the
//! calls through these types are the users' (each with its `// SAFETY:`
//! line).
#![no_std]
#![forbid(unsafe_code)]
// The types keep their C names, as the headers spell them.
#![allow(non_camel_case_types)]

use core::ffi::{c_char, c_int, c_void};

use rttf_core::sensing::SensingInput;

/// What a fire algorithm sees at one step of an event: rttf-core's
/// `SensingInput`, field for field, SI units, deceleration positive when
/// the vehicle slows. The same struct is the plug-in ABI's
/// (`rttf_algorithm.h`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct rttf_sensing_input {
    /// Sample index from time zero (0 at time zero); increases by one a
    /// sample, by more over a reported gap.
    pub step: u32,
    /// Time from time zero, s (`step * period_s`).
    pub t_s: f32,
    /// Sample period, s.
    pub period_s: f32,
    /// Conditioned deceleration at this step, m/s^2.
    pub decel_mps2: f32,
    /// Velocity change since time zero, m/s.
    pub delta_v_mps: f32,
    /// Unbelted occupant travel relative to the vehicle since time zero, m.
    pub travel_m: f32,
    /// Events started since the evaluator was built or reset: a different
    /// value from the last input means a new event.
    pub event: u32,
    /// 1 when a fault (non-finite or saturated sample, gap) touched this
    /// event, else 0 (read as "non-zero" from C).
    pub degraded: u8,
}

// The layout both headers assert (rttf_algorithm.h's static asserts), on
// every target this crate is built for.
const _: () = {
    use core::mem::{align_of, offset_of, size_of};
    type I = rttf_sensing_input;
    assert!(size_of::<I>() == 32 && align_of::<I>() == 4);
    assert!(offset_of!(I, step) == 0 && offset_of!(I, t_s) == 4 && offset_of!(I, period_s) == 8);
    assert!(offset_of!(I, decel_mps2) == 12 && offset_of!(I, delta_v_mps) == 16);
    assert!(offset_of!(I, travel_m) == 20 && offset_of!(I, event) == 24);
    assert!(offset_of!(I, degraded) == 28);
};

/// rttf-core's `SensingInput` as C sees it: the one conversion (the C
/// library's `rttf_sensing_input_get` and the host's plug-in loader both
/// call it). Destructured without `..`: a field added to `SensingInput`
/// breaks the build here until the C struct (and so the header and the
/// plug-in ABI, whose version it then bumps) has it too.
impl From<&SensingInput> for rttf_sensing_input {
    fn from(i: &SensingInput) -> Self {
        let SensingInput {
            step,
            t_s,
            period_s,
            decel_mps2,
            delta_v_mps,
            travel_m,
            event,
            degraded,
        } = *i;
        Self {
            step,
            t_s,
            period_s,
            decel_mps2,
            delta_v_mps,
            travel_m,
            event,
            degraded: u8::from(degraded),
        }
    }
}

/// The C struct back (`rttf_sensor_observe`): any bytes C left in it are a
/// valid value, `degraded` is non-zero or not. Destructured without `..`,
/// like the way there.
impl From<&rttf_sensing_input> for SensingInput {
    fn from(i: &rttf_sensing_input) -> Self {
        let rttf_sensing_input {
            step,
            t_s,
            period_s,
            decel_mps2,
            delta_v_mps,
            travel_m,
            event,
            degraded,
        } = *i;
        Self {
            step,
            t_s,
            period_s,
            decel_mps2,
            delta_v_mps,
            travel_m,
            event,
            degraded: degraded != 0,
        }
    }
}

/// The plug-in ABI version these types describe: `rttf_algorithm.h`'s
/// `RTTF_ALGORITHM_ABI_VERSION`. A change of any struct or function of the
/// ABI bumps it; the host refuses a library of another version.
///
/// cbindgen:ignore
pub const RTTF_ALGORITHM_ABI_VERSION: u32 = 1;

/// The symbol a plug-in library exports (`RTTF_ALGORITHM_ENTRY_SYMBOL`),
/// of type [`rttf_algorithm_entry_fn`].
///
/// cbindgen:ignore
pub const RTTF_ALGORITHM_ENTRY_SYMBOL: &str = "rttf_algorithm_entry";

/// `rttf_algorithm_entry`: returns the library's vtable (static storage,
/// never NULL by the ABI; the host checks).
pub type rttf_algorithm_entry_fn = unsafe extern "C" fn() -> *const rttf_algorithm_vtable;

/// `init`: a new instance from `n_params` floats at `params` (SI, the
/// plug-in's documented order; 0 asks for its defaults), or NULL to refuse
/// them. Reads at most `n_params` floats and keeps no pointer to them.
pub type rttf_algorithm_init_fn = unsafe extern "C" fn(*const f32, usize) -> *mut c_void;

/// `reset`: forgets the event (the state before time zero).
pub type rttf_algorithm_reset_fn = unsafe extern "C" fn(*mut c_void);

/// `decide`: whether to fire at this step, non-zero fires. Called once a
/// step of an event, in increasing `input->step` order; keeps no pointer to
/// the input.
pub type rttf_algorithm_decide_fn =
    unsafe extern "C" fn(*mut c_void, *const rttf_sensing_input) -> c_int;

/// `destroy`: frees an instance made by `init`.
pub type rttf_algorithm_destroy_fn = unsafe extern "C" fn(*mut c_void);

/// A fire algorithm's functions, returned by `rttf_algorithm_entry()`: the
/// C struct `rttf_algorithm_vtable` of `rttf_algorithm.h`, field for field.
/// The function pointers are `Option`s, since NULL is a value C can leave
/// there (a loader refuses it).
///
/// cbindgen:ignore
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct rttf_algorithm_vtable {
    /// [`RTTF_ALGORITHM_ABI_VERSION`] of the header the library was built
    /// with.
    pub abi_version: u32,
    /// A short name (NUL-terminated ASCII, static), e.g. `"c-window"`; NULL
    /// allowed.
    pub name: *const c_char,
    /// See [`rttf_algorithm_init_fn`].
    pub init: Option<rttf_algorithm_init_fn>,
    /// See [`rttf_algorithm_reset_fn`].
    pub reset: Option<rttf_algorithm_reset_fn>,
    /// See [`rttf_algorithm_decide_fn`].
    pub decide: Option<rttf_algorithm_decide_fn>,
    /// See [`rttf_algorithm_destroy_fn`].
    pub destroy: Option<rttf_algorithm_destroy_fn>,
}

// The C layout: a `uint32_t`, then five pointers, each at a multiple of the
// pointer size (the `uint32_t` padded to one on 64-bit targets).
const _: () = {
    use core::mem::{offset_of, size_of};
    type V = rttf_algorithm_vtable;
    const P: usize = size_of::<*const c_void>();
    assert!(offset_of!(V, abi_version) == 0 && offset_of!(V, name) == P);
    assert!(offset_of!(V, init) == 2 * P && offset_of!(V, reset) == 3 * P);
    assert!(offset_of!(V, decide) == 4 * P && offset_of!(V, destroy) == 5 * P);
    assert!(size_of::<V>() == 6 * P);
};

#[cfg(test)]
mod tests {
    use super::*;

    /// Values that a lossy or swapped conversion would not carry: signed
    /// zeros, NaN, infinities, the extremes and a subnormal.
    const FLOATS: [f32; 8] = [
        0.0,
        -0.0,
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::MAX,
        f32::MIN_POSITIVE / 2.0,
        -123.456,
    ];

    fn bits(i: &SensingInput) -> [u32; 8] {
        [
            i.step,
            i.t_s.to_bits(),
            i.period_s.to_bits(),
            i.decel_mps2.to_bits(),
            i.delta_v_mps.to_bits(),
            i.travel_m.to_bits(),
            i.event,
            u32::from(i.degraded),
        ]
    }

    #[test]
    fn core_to_c_and_back_keeps_every_field_bit_for_bit() {
        for ((i, &x), k) in FLOATS.iter().enumerate().zip(0u32..) {
            // Each float field gets a different value, so a swap shows.
            let f = |j: usize| FLOATS[(i + j) % FLOATS.len()];
            let input = SensingInput {
                step: 0xDEAD_0000 + k,
                t_s: x,
                period_s: f(1),
                decel_mps2: f(2),
                delta_v_mps: f(3),
                travel_m: f(4),
                event: u32::MAX - k,
                degraded: i % 2 == 1,
            };
            let c = rttf_sensing_input::from(&input);
            assert_eq!(c.step, input.step);
            assert_eq!(c.t_s.to_bits(), input.t_s.to_bits());
            assert_eq!(c.period_s.to_bits(), input.period_s.to_bits());
            assert_eq!(c.decel_mps2.to_bits(), input.decel_mps2.to_bits());
            assert_eq!(c.delta_v_mps.to_bits(), input.delta_v_mps.to_bits());
            assert_eq!(c.travel_m.to_bits(), input.travel_m.to_bits());
            assert_eq!(c.event, input.event);
            assert_eq!(c.degraded, u8::from(input.degraded));
            assert_eq!(bits(&SensingInput::from(&c)), bits(&input));
        }
    }

    #[test]
    fn any_non_zero_degraded_byte_from_c_is_degraded() {
        for byte in 0..=u8::MAX {
            let c = rttf_sensing_input {
                degraded: byte,
                ..rttf_sensing_input::default()
            };
            assert_eq!(SensingInput::from(&c).degraded, byte != 0, "{byte}");
        }
    }

    /// The constants are the hand-written header's, which C plug-ins are
    /// built with.
    #[test]
    fn abi_constants_are_the_headers() {
        let header = include_str!("../../include/rttf_algorithm.h");
        let define = |name: &str| {
            header
                .lines()
                .find_map(|l| {
                    l.strip_prefix("#define ")?
                        .strip_prefix(name)?
                        .strip_prefix(' ')
                })
                .unwrap_or_else(|| panic!("rttf_algorithm.h has no #define {name}"))
                .trim()
        };
        assert_eq!(
            define("RTTF_ALGORITHM_ABI_VERSION")
                .trim_end_matches('u')
                .parse::<u32>(),
            Ok(RTTF_ALGORITHM_ABI_VERSION)
        );
        assert_eq!(
            define("RTTF_ALGORITHM_ENTRY_SYMBOL").trim_matches('"'),
            RTTF_ALGORITHM_ENTRY_SYMBOL
        );
        // The vtable's fields, in the header's order.
        let body = header
            .split("typedef struct rttf_algorithm_vtable {")
            .nth(1)
            .and_then(|s| s.split("} rttf_algorithm_vtable;").next())
            .expect("rttf_algorithm.h declares rttf_algorithm_vtable");
        let fields: [&str; 6] = [
            "uint32_t abi_version;",
            "const char *name;",
            "(*init)(",
            "(*reset)(",
            "(*decide)(",
            "(*destroy)(",
        ];
        let mut at = 0;
        for f in fields {
            let found = body[at..]
                .find(f)
                .unwrap_or_else(|| panic!("rttf_algorithm_vtable: {f} missing or out of order"));
            at += found + f.len();
        }
    }
}
