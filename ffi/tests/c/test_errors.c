/*
 * C tests of the rttf library's error paths (and one good path): each bad
 * call gives its documented rttf_status and changes nothing. Plain checks,
 * a "N passed, N failed" summary line, exit status 0 only when all pass.
 * Portable C11 with only <stdio.h>, <string.h> and <math.h>: it runs on the
 * host and, with the bare-metal start-up, on QEMU's mps2-an386.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rttf.h"

static int passed, failed;

#define CHECK(cond)                                                                                \
    do {                                                                                           \
        if (cond) {                                                                                \
            passed++;                                                                              \
        } else {                                                                                   \
            failed++;                                                                              \
            printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond);                                 \
        }                                                                                          \
    } while (0)

#define CHECK_CODE(call, code)                                                                     \
    do {                                                                                           \
        int got_ = (call);                                                                         \
        if (got_ == (code)) {                                                                      \
            passed++;                                                                              \
        } else {                                                                                   \
            failed++;                                                                              \
            printf("FAIL %s:%d: %s gave %d (%s), expected %s\n", __FILE__, __LINE__, #call, got_,  \
                   rttf_status_message(got_), #code);                                              \
        }                                                                                          \
    } while (0)

static rttf_evaluator_storage storage;

static rttf_evaluator *init_default(void) {
    rttf_config c = rttf_config_default(10000.0f);
    rttf_evaluator *ev = NULL;
    CHECK_CODE(rttf_init(&storage, sizeof storage, &c, &ev), RTTF_OK);
    CHECK(ev == (rttf_evaluator *)(void *)&storage);
    return ev;
}

static void test_storage_type(void) {
    CHECK(sizeof(rttf_evaluator_storage) == RTTF_EVALUATOR_SIZE);
    CHECK(_Alignof(rttf_evaluator_storage) == RTTF_EVALUATOR_ALIGN);
    CHECK(((uintptr_t)&storage) % RTTF_EVALUATOR_ALIGN == 0);
}

static void test_null_pointers(void) {
    rttf_config c = rttf_config_default(10000.0f);
    rttf_evaluator_status st;
    rttf_clearance r;
    CHECK_CODE(rttf_init(NULL, sizeof storage, &c, NULL), RTTF_E_NULL);
    CHECK_CODE(rttf_init(&storage, sizeof storage, NULL, NULL), RTTF_E_NULL);
    CHECK_CODE(rttf_config_validate(NULL), RTTF_E_NULL);
    CHECK_CODE(rttf_step(NULL, 0.0f, NULL), RTTF_E_NULL);
    CHECK_CODE(rttf_step_block(NULL, NULL, 0, NULL), RTTF_E_NULL);
    CHECK_CODE(rttf_report_gap(NULL, 1, NULL), RTTF_E_NULL);
    CHECK_CODE(rttf_command_fire(NULL), RTTF_E_NULL);
    CHECK_CODE(rttf_reset(NULL), RTTF_E_NULL);
    CHECK_CODE(rttf_get_status(NULL, &st), RTTF_E_NULL);
    CHECK_CODE(rttf_clearance_result(NULL, 0, &r), RTTF_E_NULL);

    rttf_evaluator *ev = init_default();
    CHECK_CODE(rttf_get_status(ev, NULL), RTTF_E_NULL);
    CHECK_CODE(rttf_clearance_result(ev, 0, NULL), RTTF_E_NULL);
    CHECK_CODE(rttf_step_block(ev, NULL, 3, NULL), RTTF_E_NULL);
    /* NULL is fine for an empty block and for an optional outcome. */
    CHECK_CODE(rttf_step_block(ev, NULL, 0, NULL), RTTF_OK);
    CHECK_CODE(rttf_step(ev, -1.0f, NULL), RTTF_OK);
}

static void test_storage_errors(void) {
    rttf_config c = rttf_config_default(10000.0f);
    CHECK_CODE(rttf_init(&storage, RTTF_EVALUATOR_SIZE - 1, &c, NULL), RTTF_E_STORAGE_SIZE);
    CHECK_CODE(rttf_init(&storage, 0, &c, NULL), RTTF_E_STORAGE_SIZE);

    static _Alignas(RTTF_EVALUATOR_ALIGN) unsigned char bytes[RTTF_EVALUATOR_SIZE + 8];
    CHECK_CODE(rttf_init(bytes + 1, RTTF_EVALUATOR_SIZE, &c, NULL), RTTF_E_ALIGNMENT);
    CHECK_CODE(rttf_init(bytes + 4, RTTF_EVALUATOR_SIZE, &c, NULL), RTTF_E_ALIGNMENT);
    CHECK_CODE(rttf_init(bytes, sizeof bytes, &c, NULL), RTTF_OK);

    /* Storage that rttf_init never initialised. */
    static rttf_evaluator_storage blank;
    rttf_evaluator *fake = (rttf_evaluator *)(void *)&blank;
    rttf_evaluator_status st;
    CHECK_CODE(rttf_step(fake, 0.0f, NULL), RTTF_E_NOT_INITIALISED);
    CHECK_CODE(rttf_get_status(fake, &st), RTTF_E_NOT_INITIALISED);
    CHECK_CODE(rttf_command_fire(fake), RTTF_E_NOT_INITIALISED);
    memset(&blank, 0xA5, sizeof blank);
    CHECK_CODE(rttf_reset(fake), RTTF_E_NOT_INITIALISED);
}

typedef struct {
    const char *what;
    void (*edit)(rttf_config *);
    rttf_status code;
} config_case;

static void bad_period(rttf_config *c) { c->sample_period_s = 0.01f; }
static void nan_period(rttf_config *c) { c->sample_period_s = NAN; }
static void bad_unit(rttf_config *c) { c->unit = 9; }
static void bad_sign(rttf_config *c) { c->sign = 2; }
static void bad_origin(rttf_config *c) { c->origin = 0xFFFFFFFFu; }
static void no_clearance(rttf_config *c) { c->clearance_count = 0; }
static void negative_clearance(rttf_config *c) { c->clearances_m[0] = -0.127f; }
static void too_many(rttf_config *c) { c->clearance_count = RTTF_MAX_CLEARANCES + 1; }
static void bad_inflation(rttf_config *c) { c->inflation_s = 2.0f; }
static void bad_full_scale(rttf_config *c) { c->full_scale = 0.0f; }
static void bad_impact_flag(rttf_config *c) { c->has_impact_speed = 2; }
static void bad_impact_speed(rttf_config *c) {
    c->has_impact_speed = 1;
    c->impact_speed_mps = INFINITY;
}
static void bad_threshold(rttf_config *c) { c->event_threshold_mps2 = -1.0f; }
static void bad_timing(rttf_config *c) { c->max_event_s = 0.001f; }
static void bad_gate(rttf_config *c) { c->fire_gate_mps = -3.6f; }

static void test_invalid_configuration(void) {
    static const config_case cases[] = {
        {"period 10 ms", bad_period, RTTF_E_SAMPLE_PERIOD},
        {"period NaN", nan_period, RTTF_E_SAMPLE_PERIOD},
        {"unit", bad_unit, RTTF_E_UNIT},
        {"sign", bad_sign, RTTF_E_SIGN},
        {"origin", bad_origin, RTTF_E_ORIGIN},
        {"no clearance", no_clearance, RTTF_E_CLEARANCE},
        {"negative clearance", negative_clearance, RTTF_E_CLEARANCE},
        {"too many clearances", too_many, RTTF_E_TOO_MANY_CLEARANCES},
        {"inflation 2 s", bad_inflation, RTTF_E_INFLATION_TIME},
        {"full scale 0", bad_full_scale, RTTF_E_FULL_SCALE},
        {"has_impact_speed 2", bad_impact_flag, RTTF_E_IMPACT_SPEED},
        {"impact speed inf", bad_impact_speed, RTTF_E_IMPACT_SPEED},
        {"threshold < 0", bad_threshold, RTTF_E_EVENT_THRESHOLD},
        {"max event < quiet", bad_timing, RTTF_E_EVENT_TIMING},
        {"gate < 0", bad_gate, RTTF_E_FIRE_GATE},
    };
    rttf_evaluator *ev = init_default();
    CHECK_CODE(rttf_step(ev, -1.0f, NULL), RTTF_OK);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        rttf_config c = rttf_config_default(10000.0f);
        cases[i].edit(&c);
        int v = rttf_config_validate(&c);
        int got = rttf_init(&storage, sizeof storage, &c, NULL);
        if (v == (int)cases[i].code && got == (int)cases[i].code) {
            passed++;
        } else {
            failed++;
            printf("FAIL invalid configuration \"%s\": validate %d, init %d, expected %d\n",
                   cases[i].what, v, got, (int)cases[i].code);
        }
    }
    /* A failed rttf_init left the evaluator that was there as it was. */
    rttf_evaluator_status st;
    CHECK_CODE(rttf_get_status(ev, &st), RTTF_OK);
    CHECK(st.step_index == 0 && st.phase == RTTF_PHASE_IN_EVENT && st.events == 1);
    CHECK_CODE(rttf_step(ev, -1.0f, NULL), RTTF_OK);
    CHECK_CODE(rttf_get_status(ev, &st), RTTF_OK);
    CHECK(st.step_index == 1);
}

static void test_non_finite_samples(void) {
    rttf_config c = rttf_config_default(10000.0f);
    c.full_scale = 100.0f;
    rttf_evaluator *ev = NULL;
    CHECK_CODE(rttf_init(&storage, sizeof storage, &c, &ev), RTTF_OK);
    CHECK_CODE(rttf_step(ev, -20.0f, NULL), RTTF_OK);
    CHECK_CODE(rttf_step(ev, NAN, NULL), RTTF_W_NON_FINITE);
    CHECK_CODE(rttf_step(ev, -INFINITY, NULL), RTTF_W_NON_FINITE);
    CHECK_CODE(rttf_step(ev, -150.0f, NULL), RTTF_W_SATURATED);
    const float block[4] = {-20.0f, -150.0f, NAN, -20.0f};
    rttf_outcome out;
    CHECK_CODE(rttf_step_block(ev, block, 4, &out), RTTF_W_NON_FINITE);
    CHECK_CODE(rttf_step_block(ev, block, 2, &out), RTTF_W_SATURATED);
    CHECK_CODE(rttf_step_block(ev, block, 1, &out), RTTF_OK);
    rttf_evaluator_status st;
    CHECK_CODE(rttf_get_status(ev, &st), RTTF_OK);
    CHECK(st.faults.nan == 2 && st.faults.infinite == 1 && st.faults.saturated == 3);
    CHECK(st.degraded);
    /* A NaN is held as the last deceleration: time still advances. */
    CHECK(st.step_index == 10);
    CHECK(isfinite(st.travel_m) && st.travel_m > 0.0f);
}

static void test_ranges_and_events(void) {
    rttf_config c = rttf_config_default(10000.0f);
    c.origin = RTTF_ORIGIN_THRESHOLD;
    rttf_evaluator *ev = NULL;
    CHECK_CODE(rttf_init(&storage, sizeof storage, &c, &ev), RTTF_OK);
    rttf_clearance r;
    CHECK_CODE(rttf_clearance_result(ev, 1, &r), RTTF_E_RANGE);
    CHECK_CODE(rttf_clearance_result(ev, 0xFFFFFFFFu, &r), RTTF_E_RANGE);
    CHECK_CODE(rttf_command_fire(ev), RTTF_E_NO_EVENT);
    CHECK_CODE(rttf_clearance_result(ev, 0, &r), RTTF_OK);
    CHECK(!r.has_rttf && isnan(r.rttf_s) && r.known_step == RTTF_NO_STEP);
    CHECK(!r.has_margin && isnan(r.margin_s) && !r.has_fire_required_step);
    CHECK(strcmp(rttf_status_message(RTTF_E_STORAGE_SIZE), "storage smaller than RTTF_EVALUATOR_SIZE") == 0);
    CHECK(strcmp(rttf_status_message(12345), "unknown status code") == 0);
}

/* Closed-form models: the worked cases of docs/method.md, and their errors. */
static void test_models(void) {
    const double v0 = 14 * 0.44704, c = 10 * 0.0254; /* 14 mph, 10 in */
    double t = -1.0, rttf = -1.0, s = -1.0;
    CHECK_CODE(rttf_model_time_to_travel(RTTF_MODEL_SPRING_MASS, v0, c, 0.127, &t), RTTF_OK);
    CHECK(fabs(t - 0.0608) < 1e-4);
    CHECK_CODE(rttf_model_required_time_to_fire(RTTF_MODEL_SPRING_MASS, v0, c, 0.1524, 0.030, &rttf),
               RTTF_OK);
    CHECK(fabs(rttf - 0.0349) < 1e-4);
    /* ESW: t = tm sqrt(delta / c), tm = 2 c / v0. */
    CHECK_CODE(rttf_model_time_to_travel(RTTF_MODEL_ESW, v0, c, 0.127, &t), RTTF_OK);
    CHECK(fabs(t - 2.0 * c / v0 * sqrt(0.5)) < 1e-12);
    CHECK_CODE(rttf_model_sled_displacement(RTTF_MODEL_ESW, v0, c, t, &s), RTTF_OK);
    CHECK(fabs(s - 0.127) < 1e-12);
    CHECK_CODE(rttf_model_time_to_travel(RTTF_MODEL_TESW, v0, c, 0.127, &t), RTTF_OK);

    t = 7.0;
    CHECK_CODE(rttf_model_time_to_travel(99, v0, c, 0.127, &t), RTTF_E_MODEL_KIND);
    CHECK_CODE(rttf_model_time_to_travel(RTTF_MODEL_ESW, -v0, c, 0.127, &t), RTTF_E_MODEL_SPEED);
    CHECK_CODE(rttf_model_time_to_travel(RTTF_MODEL_ESW, v0, NAN, 0.127, &t), RTTF_E_MODEL_CRUSH);
    CHECK_CODE(rttf_model_time_to_travel(RTTF_MODEL_ESW, v0, c, -0.127, &t), RTTF_E_RANGE);
    CHECK_CODE(rttf_model_time_to_travel(RTTF_MODEL_ESW, v0, c, 0.127, NULL), RTTF_E_NULL);
    CHECK_CODE(rttf_model_sled_displacement(RTTF_MODEL_ESW, v0, c, NAN, &t), RTTF_E_RANGE);
    CHECK(t == 7.0); /* untouched by the failed calls */
}

/* The good path: a 20 g square wave reaches 127 mm at sqrt(2 delta / A). */
static void test_impact_models(void) {
    /* docs/method.md section 7: a 35 mph barrier test, C 600 mm at tm 75 ms. */
    const double v0 = 35.0 * 0.44704;
    rttf_impact_model k1, k2, m;
    double rttf = 0.0;
    rttf_v2v_result r;
    CHECK_CODE(rttf_model_kelvin_from_barrier_test(v0, 0.600, 0.075, &k1), RTTF_OK);
    CHECK(fabs(k1.damping_ratio - 0.2835) < 1e-4);
    CHECK(fabs(k1.restitution - 0.468) < 1e-3);
    CHECK_CODE(rttf_model_lumped(0, v0, k1.damping_ratio, k1.frequency_hz, 0.127, 0.030, &m, &rttf),
               RTTF_OK);
    CHECK(fabs(rttf - 0.00656) < 1e-5);
    /* Against a 2200 kg car (35 mph, C 550 mm, tm 70 ms) at 90 km/h. */
    CHECK_CODE(rttf_model_kelvin_from_barrier_test(v0, 0.550, 0.070, &k2), RTTF_OK);
    CHECK_CODE(rttf_model_v2v(1500.0, k1.damping_ratio, k1.frequency_hz, 2200.0, k2.damping_ratio,
                              k2.frequency_hz, 25.0, 0.127, 0.030, &r),
               RTTF_OK);
    CHECK(fabs(r.restitution - 0.4569) < 1e-4);
    CHECK(fabs(r.rttf_s[0] - 0.00665) < 1e-5);
    CHECK(fabs(r.rttf_s[1] - 0.01396) < 1e-5);
    /* tc/tm = 0.9: no Kelvin element; NULL out; an overdamped front. */
    CHECK_CODE(rttf_model_kelvin_from_barrier_test(15.0, 0.9 * 15.0 * 0.08, 0.08, &k1),
               RTTF_E_MODEL_CENTROID_RATIO);
    CHECK_CODE(rttf_model_kelvin_from_barrier_test(v0, 0.6, 0.075, NULL), RTTF_E_NULL);
    CHECK_CODE(rttf_model_lumped(0, v0, 1.0, 3.0, 0.127, 0.030, &m, &rttf), RTTF_E_RANGE);
}

static void test_square_wave(void) {
    rttf_evaluator *ev = init_default();
    float samples[2000];
    for (size_t i = 0; i < 2000; i++) {
        samples[i] = -20.0f;
    }
    rttf_outcome out;
    CHECK_CODE(rttf_step_block(ev, samples, 2000, &out), RTTF_OK);
    CHECK(out.reached_mask == 1 && out.event_started);
    CHECK_CODE(rttf_command_fire(ev), RTTF_OK);
    rttf_clearance r;
    CHECK_CODE(rttf_clearance_result(ev, 0, &r), RTTF_OK);
    CHECK(r.has_rttf && fabsf(r.t_clearance_s - 0.035987f) < 1e-5f);
    CHECK(fabsf(r.rttf_s - (r.t_clearance_s - 0.030f)) < 1e-7f);
    CHECK(r.has_margin && fabsf(r.margin_s - (r.rttf_s - 1999 * 1e-4f)) < 1e-6f);
}

/* The belted occupant under a 20 g square wave, slack 50 mm, 8 Hz, no
 * damping: free flight to the slack at t_c = sqrt(2 d / A), then
 * x = (A/w^2)(1 - cos w t) + (v_c/w) sin w t; 127 mm is s = d + x, solved
 * here by bisection (docs/method.md section 5.1). A bad restraint is its
 * own error code, with core's text. */
static void test_belted_square_wave(void) {
    const double a = 20.0 * 9.80665, slack = 0.05, w = 2.0 * 3.14159265358979 * 8.0;
    const double tc = sqrt(2.0 * slack / a), vc = a * tc;
    double lo = 0.0, hi = 3.14159265358979 / w;
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        double x = a / (w * w) * (1.0 - cos(w * mid)) + vc / w * sin(w * mid);
        if (slack + x < 0.127) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    const double t127 = tc + lo;
    const double u127 = a / w * sin(w * lo) + vc * cos(w * lo);
    rttf_config c = rttf_config_default(10000.0f);
    c.has_restraint = 1;
    c.restraint_slack_m = (float)slack;
    c.restraint_frequency_hz = 8.0f;
    c.restraint_damping = 0.0f;
    rttf_evaluator *ev = NULL;
    CHECK_CODE(rttf_init(&storage, sizeof storage, &c, &ev), RTTF_OK);
    static float samples[1000];
    for (size_t i = 0; i < 1000; i++) {
        samples[i] = -20.0f;
    }
    rttf_outcome out;
    CHECK_CODE(rttf_step_block(ev, samples, 1000, &out), RTTF_OK);
    rttf_clearance r;
    CHECK_CODE(rttf_clearance_result(ev, 0, &r), RTTF_OK);
    CHECK(r.has_rttf && fabs(r.t_clearance_s - t127) < 2e-6);
    CHECK(fabs(r.contact_velocity_mps - u127) < 1e-3);
    CHECK(r.has_free_flight && fabsf(r.t_free_flight_s - 0.035987f) < 1e-5f);
    CHECK(fabsf(r.rttf_s - (r.t_clearance_s - 0.030f)) < 1e-7f);
    rttf_evaluator_status st;
    CHECK_CODE(rttf_get_status(ev, &st), RTTF_OK);
    CHECK(st.has_occupant && fabs(st.occupant_contact_s - tc) < 2e-6);
    CHECK(isnan(st.ridedown_efficiency)); /* no impact speed configured */
    c.restraint_frequency_hz = 200.0f;
    CHECK_CODE(rttf_config_validate(&c), RTTF_E_RESTRAINT_FREQUENCY);
    CHECK(strcmp(rttf_status_message(RTTF_E_RESTRAINT_FREQUENCY),
                 "restraint frequency must be finite, 0.5 to 100 Hz") == 0);
    c.restraint_frequency_hz = 8.0f;
    c.restraint_slack_m = NAN;
    CHECK_CODE(rttf_config_validate(&c), RTTF_E_RESTRAINT_SLACK);
    c.restraint_slack_m = 0.0f;
    c.restraint_damping = 2.5f;
    CHECK_CODE(rttf_config_validate(&c), RTTF_E_RESTRAINT_DAMPING);
    c.has_restraint = 3;
    CHECK_CODE(rttf_config_validate(&c), RTTF_E_RESTRAINT_SLACK);
}

int main(void) {
    test_storage_type();
    test_null_pointers();
    test_storage_errors();
    test_invalid_configuration();
    test_non_finite_samples();
    test_ranges_and_events();
    test_models();
    test_impact_models();
    test_square_wave();
    test_belted_square_wave();
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
