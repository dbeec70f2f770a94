/*
 * UART0 records for the firmware harnesses (harness.c, motion_harness.c): "@<tag> <int> ...;"
 * one a line. The ';' ends a record because simavr prints UART lines with the newline
 * turned into '.' and colour codes around them.
 */
#ifndef WF_UART_H
#define WF_UART_H

#include <stdint.h>

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>

/* 2 Mbaud (U2X, UBRR 0) keeps simulated UART time small; simavr derives
   the baud rate when UBRR0 is written, so U2X0 goes first. */
static void uart_init(void)
{
    UCSR0A = (uint8_t)(1u << U2X0);
    UBRR0 = 0;
    UCSR0B = (uint8_t)(1u << TXEN0);
    UCSR0C = (uint8_t)((1u << UCSZ01) | (1u << UCSZ00));
}

static void put_c(char c)
{
    loop_until_bit_is_set(UCSR0A, UDRE0);
    UDR0 = (uint8_t)c;
}

static void put_i32(int32_t v)
{
    char buf[11];
    uint8_t n = 0;
    /* Work in unsigned so that INT32_MIN prints correctly. */
    uint32_t u = v < 0 ? 0u - (uint32_t)v : (uint32_t)v;

    put_c(' ');
    if (v < 0) {
        put_c('-');
    }
    do {
        buf[n++] = (char)('0' + (u % 10u));
        u /= 10u;
    } while (u != 0u);
    while (n != 0u) {
        put_c(buf[--n]);
    }
}

static void begin(char tag)
{
    put_c('@');
    put_c(tag);
}

static void end(void)
{
    put_c(';');
    put_c('\n');
}

/* The end record @D; then let the last byte leave (TXC0 is cleared by writing one, before
   that byte is queued) and sleep with interrupts off: simavr exits. */
static void finish(void)
{
    cli();
    begin('D');
    put_c(';');
    loop_until_bit_is_set(UCSR0A, UDRE0);
    UCSR0A |= (uint8_t)(1u << TXC0);
    UDR0 = '\n';
    loop_until_bit_is_set(UCSR0A, TXC0);
    sleep_enable();
    sleep_cpu();
    for (;;) {
    }
}

#endif
