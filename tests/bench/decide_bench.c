/* Host throughput of wf_decide: calls per second over a precomputed input mix, so the
 * compiler cannot fold the calls away. Linked against the generated C, the hand-written
 * nested-if baseline, or the Rust cdylib; all export the same ABI. */
#define _POSIX_C_SOURCE 199309L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "wallfollow.h"

#define MIX 4096u

int main(int argc, char **argv)
{
    static uint8_t ks[MIX], k1s[MIX];
    static int32_t fxs[MIX];
    unsigned long calls = argc > 1 ? strtoul(argv[1], NULL, 10) : 200000000ul;
    unsigned long i;
    uint32_t seed = 2020u;
    volatile int32_t sink = 0;
    int32_t acc = 0;
    struct timespec t0, t1;
    double seconds;
    for (i = 0; i < MIX; i++) {
        seed = seed * 1664525u + 1013904223u;
        ks[i] = (uint8_t)(1u + (seed >> 24) % 8u);
        k1s[i] = (uint8_t)(1u + (seed >> 16) % 8u);
        fxs[i] = (int32_t)(seed & 0xFFu) - 128;
    }
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (i = 0; i < calls; i++) {
        unsigned j = (unsigned)(i & (MIX - 1u));
        acc += wf_decide(ks[j], k1s[j], fxs[j]);
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    sink = acc;
    (void)sink;
    seconds = (double)(t1.tv_sec - t0.tv_sec) + (double)(t1.tv_nsec - t0.tv_nsec) / 1e9;
    printf("%.6f %lu\n", seconds, calls);
    return 0;
}
