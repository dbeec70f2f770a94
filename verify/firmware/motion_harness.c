/*
 * Firmware-in-the-loop harness for perception and motion (ATmega2560).
 *
 * Runs the perception and command cases of the generated "motion_fw.h" through
 * wf_perceive_ex, wf_perceive and wf_command and reports on UART0:
 *
 *   @O <timer overhead>;
 *   @P <case> <cycles> <wf_perceive's k> <percept fields ...>;
 *   @M <case> <cycles> <v_mmps> <omega_mradps>;
 *   @D;
 *
 * Cycles are Timer1 at clk/1 extended by an overflow count (a scan takes more than
 * 65536 cycles), less the cost of an empty reading pair; they include the call and
 * return and, once per 65536 cycles, the overflow interrupt (about 30 cycles).
 */
#include <stdint.h>

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>

#include "wallfollow.h"
#include "uart.h"
#include "motion_fw.h" /* MF_* cases and mf_load, mf_report */

static volatile uint16_t overflows;

ISR(TIMER1_OVF_vect)
{
    overflows++;
}

/* Cycles since the timer started, read atomically. */
static uint32_t now(void)
{
    const uint8_t sreg = SREG;
    uint16_t t, ov;
    cli();
    t = TCNT1;
    ov = overflows;
    if ((TIFR1 & (uint8_t)(1u << TOV1)) != 0u && t < 0x8000u) {
        ov++; /* the overflow happened before the read and is not yet counted */
    }
    SREG = sreg;
    return ((uint32_t)ov << 16) | t;
}

static uint16_t scan[MF_MAX_BEAMS];

int main(void)
{
    uint32_t overhead = UINT32_MAX;
    uint16_t i;

    uart_init();
    TCCR1A = 0;
    TCCR1B = (uint8_t)(1u << CS10);
    TIMSK1 = (uint8_t)(1u << TOIE1);
    sei();
    for (i = 0; i < 8u; i++) {
        const uint32_t t0 = now();
        const uint32_t t1 = now();
        if (t1 - t0 < overhead) {
            overhead = t1 - t0;
        }
    }
    begin('O');
    put_i32((int32_t)overhead);
    end();

    for (i = 0; i < MF_NSCANS; i++) {
        mf_scan_t c;
        wf_percept_t p;
        uint32_t t0, t1;
        uint8_t k;
        uint16_t b;
        memcpy_P(&c, &mf_scans[i], sizeof c);
        for (b = 0; b < c.n; b++) {
            scan[b] = pgm_read_word(&mf_ranges[c.first + b]);
        }
        t0 = now();
        wf_perceive_ex(scan, c.n, c.angle_min, c.angle_increment, &p);
        t1 = now();
        k = wf_perceive(scan, c.n, c.angle_min, c.angle_increment);
        begin('P');
        put_i32((int32_t)i);
        put_i32((int32_t)(t1 - t0 - overhead));
        put_i32(k);
        mf_report(&p);
        end();
    }

    for (i = 0; i < MF_NCOMMANDS; i++) {
        wf_state_t s;
        wf_percept_t p;
        int8_t action;
        int16_t v, omega;
        uint32_t t0, t1;
        action = mf_load(i, &s, &p);
        t0 = now();
        wf_command(&s, action, &p, &v, &omega);
        t1 = now();
        begin('M');
        put_i32((int32_t)i);
        put_i32((int32_t)(t1 - t0 - overhead));
        put_i32(v);
        put_i32(omega);
        end();
    }
    finish();
    return 0;
}
