/*
 * rttf_algorithm.h: the plug-in ABI for a fire algorithm written in C.
 *
 * A shared library (.so) that exports rttf_algorithm_entry() is a fire
 * algorithm that `rttf-sim score --algorithm-lib PATH.so` (and
 * rttf_sim::plugin::Plugin::load) can run, step for step, exactly where a
 * built-in algorithm runs: rttf-core's step contract (FireAlgorithm).
 *
 * The step contract:
 *   - init(params, n_params) builds one instance from n_params floats (the
 *     host's `--algorithm-lib PATH.so:v1,v2,...`, SI units, in the plug-in's
 *     own documented order; n_params 0 asks for its defaults) and returns an
 *     opaque handle, or NULL to refuse the parameters;
 *   - reset(handle) forgets the event (called before the first step of each
 *     event);
 *   - decide(handle, input) is called once per step of an event, in
 *     increasing input->step order (a gap skips steps), with what the
 *     evaluator knows at that step; non-zero means fire. The answer need not
 *     be latched: the host latches the first fire of an event (Sensor);
 *   - destroy(handle) frees the instance.
 *   decide must not block, must be O(1) per step, and must answer for any
 *   input, NaN and infinities included. Calls on one handle never overlap.
 *
 * rttf_sensing_input (defined in rttf.h, generated from the Rust
 * definition) mirrors rttf-core's SensingInput field for field; its layout
 * is checked below and, against the same numbers, in the one Rust
 * definition that the library and the host loader share (ffi/abi/src/lib.rs,
 * which also declares this vtable for the loader).
 *
 * Versioning: abi_version must equal RTTF_ALGORITHM_ABI_VERSION of the
 * header the host was built with; a change of any struct or function here
 * bumps it, and the host refuses a library of another version.
 *
 * SPDX-License-Identifier: MIT OR Apache-2.0
 */
#ifndef RTTF_ALGORITHM_H
#define RTTF_ALGORITHM_H

#include <stddef.h>
#include <stdint.h>

#include "rttf.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The ABI version this header describes. */
#define RTTF_ALGORITHM_ABI_VERSION 1u

/** The symbol the host looks up. */
#define RTTF_ALGORITHM_ENTRY_SYMBOL "rttf_algorithm_entry"

/** A fire algorithm's functions, returned by rttf_algorithm_entry(). */
typedef struct rttf_algorithm_vtable {
    /** RTTF_ALGORITHM_ABI_VERSION. */
    uint32_t abi_version;
    /** A short name (NUL-terminated ASCII, static), e.g. "c-window". */
    const char *name;
    /** A new instance from n_params values (SI); NULL to refuse them. */
    void *(*init)(const float *params, size_t n_params);
    /** Forgets the event: the state before time zero. */
    void (*reset)(void *handle);
    /** Whether to fire at this step: non-zero fires. */
    int (*decide)(void *handle, const rttf_sensing_input *input);
    /** Frees an instance made by init. */
    void (*destroy)(void *handle);
} rttf_algorithm_vtable;

/** Exported by the plug-in: its functions (static storage, never NULL). */
const rttf_algorithm_vtable *rttf_algorithm_entry(void);

#ifdef __cplusplus
} /* extern "C" */
#endif

/* The layout the host expects (the same numbers are asserted in Rust). */
#if defined(__cplusplus)
static_assert(sizeof(rttf_sensing_input) == 32, "rttf_sensing_input size");
static_assert(offsetof(rttf_sensing_input, event) == 24, "rttf_sensing_input.event");
static_assert(offsetof(rttf_sensing_input, degraded) == 28, "rttf_sensing_input.degraded");
#elif defined(__STDC_VERSION__) && __STDC_VERSION__ >= 201112L
_Static_assert(sizeof(rttf_sensing_input) == 32, "rttf_sensing_input size");
_Static_assert(offsetof(rttf_sensing_input, step) == 0, "rttf_sensing_input.step");
_Static_assert(offsetof(rttf_sensing_input, t_s) == 4, "rttf_sensing_input.t_s");
_Static_assert(offsetof(rttf_sensing_input, period_s) == 8, "rttf_sensing_input.period_s");
_Static_assert(offsetof(rttf_sensing_input, decel_mps2) == 12, "rttf_sensing_input.decel_mps2");
_Static_assert(offsetof(rttf_sensing_input, delta_v_mps) == 16, "rttf_sensing_input.delta_v_mps");
_Static_assert(offsetof(rttf_sensing_input, travel_m) == 20, "rttf_sensing_input.travel_m");
_Static_assert(offsetof(rttf_sensing_input, event) == 24, "rttf_sensing_input.event");
_Static_assert(offsetof(rttf_sensing_input, degraded) == 28, "rttf_sensing_input.degraded");
#endif

#endif /* RTTF_ALGORITHM_H */
