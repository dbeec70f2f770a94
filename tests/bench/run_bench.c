/* Host throughput of the batch call wf_run: steps per second over a precomputed buffer of
 * uniformly random valid k, run again and again (the state carries over). Linked against the
 * generated C or the Rust cdylib, which export the same ABI. */
#define _POSIX_C_SOURCE 199309L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "wallfollow.h"

#define MIX 65536u

int main(int argc, char **argv)
{
    static uint8_t ks[MIX];
    static int8_t actions[MIX];
    unsigned long steps = argc > 1 ? strtoul(argv[1], NULL, 10) : 200000000ul, done = 0;
    uint32_t seed = 2020u;
    unsigned i;
    volatile long sink;
    long acc = 0;
    wf_state_t s;
    struct timespec t0, t1;
    for (i = 0; i < MIX; i++) {
        seed = seed * 1664525u + 1013904223u;
        ks[i] = (uint8_t)(1u + (seed >> 24) % 8u);
    }
    wf_init(&s);
    clock_gettime(CLOCK_MONOTONIC, &t0);
    while (done < steps) {
        acc += wf_run(&s, ks, actions, MIX);
        done += MIX;
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    sink = acc + actions[MIX / 2];
    (void)sink;
    printf("%.6f %lu\n", (double)(t1.tv_sec - t0.tv_sec) + (double)(t1.tv_nsec - t0.tv_nsec) / 1e9, done);
    return 0;
}
