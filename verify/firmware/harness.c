/*
 * Firmware-in-the-loop harness for the wall-following controller (ATmega2560).
 *
 * Replays the step sequences of the generated "vectors_fw.h" through the
 * controller ABI of "wallfollow.h" and reports on UART0, one record a line:
 *
 *   @Z <sizeof(wf_state_t)>;     @O <timer overhead>;
 *   @Q <seq index> <steps>;      @A <action> ...;   (at most 32 actions a line)
 *   @E <final k1> <final fx>;
 *   @C <min> <max> <sum> <count>;  (cycles per wf_step call)
 *
 * A call's cycles are TCNT1 after minus before, less the cost of an empty
 * read pair: the body plus call and return (an empty wf_step counts 11 =
 * call 5 + ldi 1 + ret 5, with the ATmega2560's 3-byte return address).
 *   @D;
 *
 * The ';' ends a record because simavr prints UART lines with the newline
 * turned into '.' and colour codes around them. Lines stay well under
 * simavr's 256-byte line buffer. The program ends with cli + sleep, which
 * makes simavr exit.
 */
#include <stdint.h>

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>
#include <avr/sleep.h>

#include "wallfollow.h"
#include "vectors_fw.h" /* WF_NSEQ, wf_seq_len[], WF_STEP_CHUNK, wf_step_chunk[] */
#include "uart.h"

/* The state is opaque to the harness except for the final report. */
#ifndef WF_STATE_K1
#define WF_STATE_K1(s) ((s).k1)
#endif
#ifndef WF_STATE_FX
#define WF_STATE_FX(s) ((s).fx)
#endif

#define ACTIONS_PER_LINE 32u
/* Step number pos of all sequences, from its chunk (one object is < 32 KiB). */
static uint8_t step_at(uint16_t pos)
{
    const uint8_t *chunk = (const uint8_t *)pgm_read_word(&wf_step_chunk[pos / WF_STEP_CHUNK]);
    return pgm_read_byte(chunk + pos % WF_STEP_CHUNK);
}

/* Cost of an empty TCNT1 read pair; subtracted from every measurement. */
static uint16_t timer_overhead(void)
{
    uint16_t best = UINT16_MAX;
    uint8_t i;

    for (i = 0; i < 8u; i++) {
        uint16_t t0 = TCNT1;
        uint16_t t1 = TCNT1;
        uint16_t d = (uint16_t)(t1 - t0);
        if (d < best) {
            best = d;
        }
    }
    return best;
}

/* One timed call, kept out of line so that the code around the timed window
   (and so the cycles charged to the call) does not change with main's layout. */
static int8_t __attribute__((noinline)) timed_step(wf_state_t *s, uint8_t k, uint16_t *cycles)
{
    const uint16_t t0 = TCNT1;
    const int8_t a = wf_step(s, k);
    const uint16_t t1 = TCNT1;

    *cycles = (uint16_t)(t1 - t0); /* wraps correctly: a call is < 65536 cycles */
    return a;
}

int main(void)
{
    const uint16_t nseq = WF_NSEQ; /* a variable: no -Wtype-limits when zero */
    uint16_t seq;
    uint16_t pos = 0;
    uint16_t overhead;
    uint16_t cyc_min = UINT16_MAX;
    uint16_t cyc_max = 0;
    uint32_t cyc_sum = 0;
    uint32_t count = 0;

    cli(); /* nothing may interrupt a measurement */

    uart_init();

    /* Timer1 free-running at clk/1: one tick per CPU cycle. */
    TCCR1A = 0;
    TCCR1B = (uint8_t)(1u << CS10);
    overhead = timer_overhead();

    begin('Z');
    put_i32((int32_t)sizeof(wf_state_t));
    end();
    begin('O');
    put_i32(overhead);
    end();

    for (seq = 0; seq < nseq; seq++) {
        const uint16_t len = pgm_read_word(&wf_seq_len[seq]);
        uint16_t i;
        wf_state_t s;

        wf_init(&s);
        begin('Q');
        put_i32(seq);
        put_i32(len);
        end();
        for (i = 0; i < len; i++) {
            const uint8_t k = step_at(pos++);
            uint16_t d;
            const int8_t a = timed_step(&s, k, &d);

            d -= overhead;
            if (d < cyc_min) {
                cyc_min = d;
            }
            if (d > cyc_max) {
                cyc_max = d;
            }
            cyc_sum += d;
            count++;

            if (i % ACTIONS_PER_LINE == 0u) {
                begin('A');
            }
            put_i32(a);
            if (i % ACTIONS_PER_LINE == ACTIONS_PER_LINE - 1u || i + 1u == len) {
                end();
            }
        }
        begin('E');
        put_i32(WF_STATE_K1(s));
        put_i32(WF_STATE_FX(s));
        end();
    }

    begin('C');
    put_i32(count != 0u ? cyc_min : 0);
    put_i32(cyc_max);
    put_i32((int32_t)cyc_sum);
    put_i32((int32_t)count);
    end();

    finish();
}
