/*
 * window_plugin.c: a fire algorithm written in C, as a plug-in
 * (rttf_algorithm.h): the moving-window velocity threshold. It fires when
 * the velocity change over the last W seconds, dv(t) - dv(t - W), reaches
 * a threshold (dv = 0 before time zero).
 *
 * Parameters (SI, in this order; none for the defaults):
 *   0  window     W, s          default 0.010, 1 sample to 0.0254 s
 *   1  threshold  m/s           default 1.0, > 0
 * W is rounded to whole samples (at least one) at the first step's period.
 * The history is a ring of 256 floats (a window of up to 254 samples,
 * 25.4 ms at 10 kHz: longer windows are refused). Steps skipped by a gap
 * are filled in linearly, as rttf-core's `window` does; for a window that
 * fits, the two agree step for step (tested in host-sim/tests/plugin.rs).
 *
 * Build: cc -std=c11 -O2 -fPIC -shared -Iffi/include window_plugin.c -o libwindow_plugin.so
 *
 * SPDX-License-Identifier: MIT OR Apache-2.0
 */
#include <math.h>
#include <stdlib.h>

#include "rttf_algorithm.h"

#define SLOTS 256u

typedef struct {
    float window_s;
    float threshold_mps;
    float period_s;   /* the period the span was derived for; 0: none yet */
    uint32_t span;    /* the window in samples */
    uint32_t last_step;
    float last_dv;
    float ring[SLOTS];
} window_state;

static void window_reset(void *handle)
{
    window_state *w = handle;
    for (unsigned i = 0; i < SLOTS; i++) {
        w->ring[i] = 0.0f;
    }
    w->period_s = 0.0f;
    w->span = 1;
    w->last_step = 0;
    w->last_dv = 0.0f;
}

static void *window_init(const float *params, size_t n)
{
    float window_s = 0.010f, threshold = 1.0f;
    if (n == 2 && params != NULL) {
        window_s = params[0];
        threshold = params[1];
    } else if (n != 0) {
        return NULL;
    }
    if (!(window_s > 0.0f && window_s <= 0.0254f) || !(threshold > 0.0f) || !isfinite(threshold)) {
        return NULL;
    }
    window_state *w = malloc(sizeof *w);
    if (w == NULL) {
        return NULL;
    }
    w->window_s = window_s;
    w->threshold_mps = threshold;
    window_reset(w);
    return w;
}

static int window_decide(void *handle, const rttf_sensing_input *in)
{
    window_state *w = handle;
    if (in->period_s != w->period_s) {
        /* Round W to whole samples, at least one (as rttf-core does). */
        float n = w->window_s / in->period_s + 0.5f;
        uint32_t span = n >= 1.0f ? (uint32_t)n : 1u;
        w->span = span > SLOTS - 2 ? SLOTS - 2 : span;
        w->period_s = in->period_s;
    }
    uint32_t n = in->step;
    float dv = in->delta_v_mps;
    if (n < w->last_step) {
        window_reset(w);
        w->period_s = in->period_s;
    }
    /* Store every step in (last_step, n], linear over a gap; the first
     * input (step 0 or later) stores itself. */
    uint32_t n0 = w->last_step;
    float dv0 = w->last_dv;
    uint32_t first = (n == n0) ? n0 : n0 + 1;
    if (n - first >= SLOTS) {
        first = n - (SLOTS - 1);
    }
    for (uint32_t j = first; j <= n; j++) {
        float v = (j == n) ? dv : dv0 + (dv - dv0) * ((float)(j - n0) / (float)(n - n0));
        w->ring[j % SLOTS] = v;
    }
    w->last_step = n;
    w->last_dv = dv;
    float before = n >= w->span ? w->ring[(n - w->span) % SLOTS] : 0.0f;
    return (dv - before) >= w->threshold_mps;
}

static void window_destroy(void *handle)
{
    free(handle);
}

static const rttf_algorithm_vtable WINDOW = {
    .abi_version = RTTF_ALGORITHM_ABI_VERSION,
    .name = "c-window",
    .init = window_init,
    .reset = window_reset,
    .decide = window_decide,
    .destroy = window_destroy,
};

const rttf_algorithm_vtable *rttf_algorithm_entry(void)
{
    return &WINDOW;
}
