/* Native conformance driver: runs the translated vectors against the generated C,
 * built with -fsanitize=address,undefined so hostile inputs (k, k1 in {0, 9, 255},
 * fx at INT32_MIN/INT32_MAX) would trip any undefined behaviour. Exit 0 = conforms. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "vectors.h"

#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

/* The whole sequence through one RUN call: the same actions and final state as step by step. */
static unsigned long check_batch(const sequence_t *q, unsigned long *checked)
{
    size_t total = 0, at = 0;
    uint32_t r, n;
    uint8_t *ks;
    int8_t *actions, last;
    unsigned long failures = 0;
    state_t s;
    for (r = q->first_step; r < q->first_step + q->n_steps; r++) {
        total += step_runs[r].repeat;
    }
    ks = malloc(total + 1);
    actions = malloc(total + 1);
    if (ks == NULL || actions == NULL) {
        printf("sequence %s: out of memory\n", q->name);
        free(ks);
        free(actions);
        return 1;
    }
    for (r = q->first_step; r < q->first_step + q->n_steps; r++) {
        for (n = 0; n < step_runs[r].repeat; n++) {
            ks[at++] = step_runs[r].value;
        }
    }
    INIT(&s);
    if (q->start_bits > 0) {  /* the caller skipped the starts the stored counter cannot hold */
        s.k1 = q->start_k1;
        s.fx = q->start_fx;
    }
    last = RUN(&s, ks, actions, total);
    at = 0;
    for (r = q->first_action; r < q->first_action + q->n_actions; r++) {
        for (n = 0; n < action_runs[r].repeat; n++, at++) {
            (*checked)++;
            if (at >= total || actions[at] != action_runs[r].value) {
                printf("sequence %s batch: step %lu expected %d\n", q->name, (unsigned long)at, action_runs[r].value);
                failures++;
            }
        }
    }
    if (total > 0 && last != actions[total - 1]) {
        printf("sequence %s batch: returned %d, last action %d\n", q->name, last, actions[total - 1]);
        failures++;
    }
    if (s.k1 != q->final_k1 || (int32_t)s.fx != q->final_fx) {
        printf("sequence %s batch: final (k1, fx) expected (%u, %ld), got (%u, %ld)\n", q->name, q->final_k1,
               (long)q->final_fx, s.k1, (long)s.fx);
        failures++;
    }
    free(ks);
    free(actions);
    return failures;
}

int main(void)
{
    unsigned long failures = 0, checked = 0;
    size_t i;
    for (i = 0; i < COUNT(classify_cases); i += N_SENSORS + 1) {
        uint8_t got = classify_flags(&classify_cases[i]);
        checked++;
        if (got != classify_cases[i + N_SENSORS]) {
            printf("classify case %lu: expected %u, got %u\n", (unsigned long)i, classify_cases[i + N_SENSORS], got);
            failures++;
        }
    }
    for (i = 0; i < COUNT(decide_cases); i++) {
        const decide_case_t *c = &decide_cases[i];
        int8_t got = DECIDE(c->k, c->k1, c->fx);
        checked++;
        if (got != c->action) {
            printf("decide(%u, %u, %ld): expected %d, got %d\n", c->k, c->k1, (long)c->fx, c->action, got);
            failures++;
        }
    }
    for (i = 0; i < COUNT(sequences); i++) {
        const sequence_t *q = &sequences[i];
        state_t s;
        uint32_t run = q->first_action, left_in_run = action_runs[run].repeat, r, n;
        INIT(&s);
        if (q->start_bits > 0) {  /* a state set from outside, if the stored counter can hold it */
            if (q->start_bits > 8u * sizeof s.fx) {
                continue;
            }
            s.k1 = q->start_k1;
            s.fx = q->start_fx;  /* fits: start_bits says so */
        }
        for (r = q->first_step; r < q->first_step + q->n_steps; r++) {
            for (n = 0; n < step_runs[r].repeat; n++) {
                int8_t got = STEP(&s, step_runs[r].value);
                if (left_in_run == 0) {
                    run++;
                    left_in_run = action_runs[run].repeat;
                }
                left_in_run--;
                checked++;
                if (got != action_runs[run].value) {
                    printf("sequence %s: expected %d, got %d\n", q->name, action_runs[run].value, got);
                    failures++;
                }
            }
        }
        if (s.k1 != q->final_k1 || (int32_t)s.fx != q->final_fx) {
            printf("sequence %s: final (k1, fx) expected (%u, %ld), got (%u, %ld)\n", q->name, q->final_k1,
                   (long)q->final_fx, s.k1, (long)s.fx);
            failures++;
        }
        failures += check_batch(q, &checked);
    }
    for (i = 0; i < COUNT(perceive_cases); i++) {
        const perceive_case_t *c = &perceive_cases[i];
        percept_t p;
        int32_t got[PERCEPT_LEN];
        uint8_t k = PERCEIVE(&scan_ranges[c->first], c->n, c->angle_min, c->angle_increment);
        size_t j;
        PERCEIVE_EX(&scan_ranges[c->first], c->n, c->angle_min, c->angle_increment, &p);
        percept_values(&p, got);
        checked++;
        for (j = 0; j < PERCEPT_LEN; j++) {
            if (got[j] != c->percept[j] || k != p.k) {
                printf("perceive %s: field %lu expected %ld, got %ld (k %u)\n", c->name, (unsigned long)j,
                       (long)c->percept[j], (long)got[j], k);
                failures++;
                break;
            }
        }
    }
    for (i = 0; i < COUNT(command_cases); i++) {
        const command_case_t *c = &command_cases[i];
        state_t s;
        percept_t p;
        int16_t v, omega;
        uint32_t r, n;
        INIT(&s);
        for (r = c->first_step; r < c->first_step + c->n_steps; r++) {
            for (n = 0; n < command_steps[r].repeat; n++) {
                (void)STEP(&s, command_steps[r].value);
            }
        }
        percept_set(&p, c->percept);
        COMMAND(&s, c->action, &p, &v, &omega);
        checked++;
        if (v != c->v || omega != c->omega) {
            printf("command %lu: expected (%d, %d), got (%d, %d)\n", (unsigned long)i, c->v, c->omega, v, omega);
            failures++;
        }
    }
    printf("%lu checked, %lu failed\n", checked, failures);
    return failures == 0 ? 0 : 1;
}
