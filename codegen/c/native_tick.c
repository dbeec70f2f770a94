/* SPDX-License-Identifier: MIT
 *
 * One foreign call per scan for a native target (the generated C library or the Rust cdylib,
 * both behind the pinned C ABI): the float scan's millimetre codes, then <prefix>_perceive_ex,
 * <prefix>_step and <prefix>_command of the target.  The target's functions are reached through
 * pointers, so one build serves every spec.  The only arithmetic here is the float -> code
 * conversion of codegen/c/target.py's range_codes, in the same order (built with
 * -ffp-contract=off, so r * 1000 + 0.5 rounds twice, as numpy does).
 */
#include <math.h>
#include <stdint.h>

typedef void (*nt_perceive_ex_fn)(const uint16_t *ranges_mm, uint16_t n, int32_t angle_min_mdeg,
                                  int32_t angle_increment_mdeg, void *percept);
typedef int8_t (*nt_step_fn)(void *state, uint8_t k);
typedef void (*nt_command_fn)(void *state, int8_t action, const void *percept, int16_t *v_mmps,
                              int16_t *omega_mradps);

enum { NT_RANGE_INVALID = 0, NT_RANGE_NONE = 0xFFFF };

typedef struct {
    nt_perceive_ex_fn perceive_ex;
    nt_step_fn step;
    nt_command_fn command;
    void *state;            /* the target's <prefix>_state_t */
    void *percept;          /* the target's <prefix>_percept_t; k is its first member */
    const double *ranges;   /* n: the scan, metres */
    uint16_t *codes;        /* n: its range codes */
    int64_t n;
    int32_t angle_min_mdeg;
    int32_t angle_increment_mdeg;
    int32_t out[4];         /* k, action, v mm/s, omega mrad/s */
} nt_tick_t;

/* A range in metres as the C ABI's code: 0 for 0, negative or NaN; 0xFFFF for inf and from
 * 65.5345 m; else millimetres rounded half up, at least 1. */
static uint16_t range_code(double r) {
    const double mm = r * 1000.0;
    double code;
    if (!(r > 0.0)) {
        return NT_RANGE_INVALID;
    }
    if (!(mm < NT_RANGE_NONE - 0.5)) {
        return NT_RANGE_NONE;
    }
    code = floor(mm + 0.5);
    return (uint16_t)(code < 1.0 ? 1.0 : code);
}

void nt_tick(nt_tick_t *t) {
    int16_t v = 0, omega = 0;
    int8_t action;
    uint8_t k;
    int64_t i;
    for (i = 0; i < t->n; i++) {
        t->codes[i] = range_code(t->ranges[i]);
    }
    t->perceive_ex(t->codes, (uint16_t)t->n, t->angle_min_mdeg, t->angle_increment_mdeg, t->percept);
    k = *(const uint8_t *)t->percept;
    action = t->step(t->state, k);
    t->command(t->state, action, t->percept, &v, &omega);
    t->out[0] = k;
    t->out[1] = action;
    t->out[2] = v;
    t->out[3] = omega;
}
