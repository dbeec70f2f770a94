/* Hostile-input driver for the generated C (generated/c/wallfollow.c), built by
 * tests/test_fuzz_targets.py with -fsanitize=address,undefined -fno-sanitize-recover=all.
 *
 *   decide_fuzz random SEED COUNT   COUNT pseudo-random inputs, each checked against the
 *                                   model in model.h (written from the reference semantics)
 *   decide_fuzz replay              records from stdin, answers on stdout (for the test to
 *                                   compare with the reference, input by input)
 *   decide_fuzz selftest            overflows an int on purpose: proves UBSan is built in
 *
 * Inputs are arbitrary bytes for k and k1 and an arbitrary int32 fx, drawn with a bias to
 * the edges (0, 1..N, N+1, 255; INT32_MIN, the counter bounds, the cw threshold, INT32_MAX).
 * wf_step also starts from arbitrary states, including a corrupted k1.
 *
 * Replay records, little-endian: 'd' k k1 fx[4] -> action (1 byte);
 *                                's' k1 fx[4] k -> action, k1, fx[4] after the step (6 bytes).
 * Exit 0 = every input matched; 1 = a mismatch (printed); 2 = bad usage or input.
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "wallfollow.h"

static uint64_t rng_state;

/* splitmix64: tiny, fast and the same on every platform. */
static uint64_t next(void)
{
    uint64_t z = (rng_state += UINT64_C(0x9E3779B97F4A7C15));
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

static uint8_t any_state(void)
{
    static const uint8_t edges[] = {0, 1, MODEL_N, MODEL_N + 1, 127, 128, 255};
    uint64_t r = next();
    if (r % 4 == 0) {
        return edges[(r >> 8) % sizeof edges];
    }
    if (r % 4 == 1) {
        return (uint8_t)(r >> 16);  /* any byte */
    }
    return (uint8_t)(1 + (r >> 16) % MODEL_N);  /* a valid state */
}

static int32_t any_fx(void)
{
    /* In 64 bits: for a 32-bit counter, MODEL_FX_MIN - 1 is below INT32_MIN. */
    static const int64_t edges[] = {INT32_MIN, (int64_t)INT32_MIN + 1, (int64_t)MODEL_FX_MIN - 1, MODEL_FX_MIN,
                                    (int64_t)MODEL_FX_MIN + 1, (int64_t)MODEL_CW_AT_LEAST - 1, MODEL_CW_AT_LEAST,
                                    (int64_t)MODEL_CW_AT_LEAST + 1, -1, 0, 1, (int64_t)MODEL_FX_MAX - 1, MODEL_FX_MAX,
                                    (int64_t)MODEL_FX_MAX + 1, (int64_t)INT32_MAX - 1, INT32_MAX};
    uint64_t r = next();
    if (r % 3 == 0) {
        int64_t e = edges[(r >> 8) % (sizeof edges / sizeof edges[0])];
        return (int32_t)(e < INT32_MIN ? INT32_MIN : e > INT32_MAX ? INT32_MAX : e);
    }
    return (int32_t)(uint32_t)(r >> 32);
}

static int valid(uint8_t k)
{
    return k >= 1 && k <= MODEL_N;
}

static int8_t model_decide(uint8_t k, uint8_t k1, int32_t fx)
{
    if (!valid(k) || !valid(k1)) {
        return MODEL_INVALID;
    }
    return model_rules[k - 1][k1 - 1][fx >= MODEL_CW_AT_LEAST ? 0 : 1];
}

/* The counter after a step whose previous state was k1. */
static int32_t model_count(int32_t fx, uint8_t k1)
{
    int32_t delta = (int32_t)model_increments(k1) - (int32_t)model_decrements(k1);
    int64_t value = (int64_t)fx + delta;
    if (MODEL_SATURATE) {
        return (int32_t)(value < MODEL_FX_MIN ? MODEL_FX_MIN : value > MODEL_FX_MAX ? MODEL_FX_MAX : value);
    }
    return value < MODEL_FX_MIN ? MODEL_FX_MAX : value > MODEL_FX_MAX ? MODEL_FX_MIN : (int32_t)value;
}

static int32_t clamp_fx(int32_t fx)
{
    return fx < MODEL_FX_MIN ? MODEL_FX_MIN : fx > MODEL_FX_MAX ? MODEL_FX_MAX : fx;
}

static int fuzz(uint64_t seed, unsigned long count)
{
    unsigned long i;
    rng_state = seed;
    for (i = 0; i < count; i++) {
        uint8_t k = any_state(), k1 = any_state();
        int32_t fx = any_fx();
        int8_t got = wf_decide(k, k1, fx), want = model_decide(k, k1, fx);
        wf_state_t s;
        int8_t action;
        if (got != want) {
            printf("wf_decide(%u, %u, %" PRId32 ") = %d, the model says %d\n", k, k1, fx, got, want);
            return 1;
        }
        /* A step from an arbitrary state, as after a corrupted write to k1. */
        s.k1 = k1;
        s.fx = clamp_fx(fx);
        fx = s.fx;
        action = wf_step(&s, k);
        if (!valid(k)) {
            if (action != MODEL_INVALID || s.k1 != k1 || s.fx != fx) {
                printf("wf_step(k1=%u, fx=%" PRId32 ", k=%u) = %d -> (k1=%u, fx=%d): invalid k must give %d "
                       "and leave (k1, fx) alone\n", k1, fx, k, action, s.k1, (int)s.fx, MODEL_INVALID);
                return 1;
            }
            continue;
        }
        if (action != model_decide(k, k1, fx) || s.k1 != k || s.fx != model_count(fx, k1)) {
            printf("wf_step(k1=%u, fx=%" PRId32 ", k=%u) = %d -> (k1=%u, fx=%d); the model says %d -> (%u, %" PRId32
                   ")\n", k1, fx, k, action, s.k1, (int)s.fx, model_decide(k, k1, fx), k, model_count(fx, k1));
            return 1;
        }
    }
    printf("%lu inputs, 0 mismatches\n", count);
    return 0;
}

static int32_t read_i32(const unsigned char *b)
{
    return (int32_t)((uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24);
}

static void write_i32(int32_t v)
{
    uint32_t u = (uint32_t)v;
    putchar((int)(u & 0xFF));
    putchar((int)((u >> 8) & 0xFF));
    putchar((int)((u >> 16) & 0xFF));
    putchar((int)(u >> 24));
}

static int replay(void)
{
    int tag;
    unsigned char b[6];
    while ((tag = getchar()) != EOF) {
        if (fread(b, 1, 6, stdin) != 6) {
            fprintf(stderr, "truncated record\n");
            return 2;
        }
        if (tag == 'd') {
            putchar((unsigned char)wf_decide(b[0], b[1], read_i32(b + 2)));
        } else if (tag == 's') {
            wf_state_t s;
            int8_t action;
            s.k1 = b[0];
            s.fx = clamp_fx(read_i32(b + 1));
            action = wf_step(&s, b[5]);
            putchar((unsigned char)action);
            putchar(s.k1);
            write_i32(s.fx);
        } else {
            fprintf(stderr, "unknown record tag %d\n", tag);
            return 2;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 4 && strcmp(argv[1], "random") == 0) {
        return fuzz(strtoull(argv[2], NULL, 10), strtoul(argv[3], NULL, 10));
    }
    if (argc == 2 && strcmp(argv[1], "replay") == 0) {
        return replay();
    }
    if (argc == 2 && strcmp(argv[1], "selftest") == 0) {
        volatile int big = INT32_MAX;
        printf("%d\n", big + argc);  /* signed overflow: UBSan must stop here */
        return 0;
    }
    fprintf(stderr, "usage: %s random SEED COUNT | %s replay < records\n", argv[0], argv[0]);
    return 2;
}
