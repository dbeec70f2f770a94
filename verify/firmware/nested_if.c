/*
 * Hand-written nested-if wall-following controller (Jiang et al. 2020,
 * Tables 1-3): the performance baseline for the generated, table-driven code.
 * Same ABI as "wallfollow.h"; written as plain if/else on k, then k1, with no
 * tables, the way the rules would be coded by hand.
 */
#include <stdint.h>

#include "wallfollow.h"

#define FORWARD 0
#define RIGHT (-1)
#define LEFT (-2)
#define STOP 1 /* answer to invalid input */

void wf_init(wf_state_t *s)
{
    s->k1 = 1u; /* nothing seen before */
    s->fx = 0;  /* no rotation yet */
}

uint8_t wf_classify(uint8_t front, uint8_t left, uint8_t right)
{
    if (front) {
        if (left) {
            return right ? 8u : 5u; /* all three : left + front */
        }
        return right ? 6u : 3u; /* right + front : front only */
    }
    if (left) {
        return right ? 7u : 2u; /* left + right : left only */
    }
    return right ? 4u : 1u; /* right only : none */
}

int8_t wf_decide(uint8_t k, uint8_t k1, int32_t fx)
{
    /* The fx cells: clockwise (fx >= 0) uses Table 2, else Table 3. */
    const uint8_t cw = fx >= 0;

    if (k1 < 1u || k1 > 8u) {
        return STOP;
    }
    if (k == 1u) { /* no obstacle */
        if (k1 == 1u) {
            return FORWARD;
        } else if (k1 == 2u || k1 == 5u) {
            return LEFT;
        } else if (k1 == 4u || k1 == 6u) {
            return RIGHT;
        } else { /* k1 = 3, 7, 8 */
            return cw ? LEFT : RIGHT;
        }
    } else if (k == 2u) { /* left wall */
        if (k1 == 4u || k1 == 6u) {
            return RIGHT;
        } else if (k1 == 7u || k1 == 8u) {
            return cw ? FORWARD : RIGHT;
        } else { /* k1 = 1, 2, 3, 5 */
            return FORWARD;
        }
    } else if (k == 3u) { /* front wall */
        if (k1 == 2u || k1 == 5u) {
            return LEFT;
        } else if (k1 == 4u || k1 == 6u) {
            return RIGHT;
        } else if (k1 == 1u || k1 == 3u) {
            return cw ? RIGHT : LEFT;
        } else { /* k1 = 7, 8 */
            return cw ? LEFT : RIGHT;
        }
    } else if (k == 4u) { /* right wall */
        if (k1 == 2u || k1 == 5u) {
            return LEFT;
        } else if (k1 == 7u || k1 == 8u) {
            return cw ? LEFT : FORWARD;
        } else { /* k1 = 1, 3, 4, 6 */
            return FORWARD;
        }
    } else if (k == 5u) { /* left + front */
        return RIGHT;
    } else if (k == 6u) { /* right + front */
        return LEFT;
    } else if (k == 7u) { /* corridor */
        return FORWARD;
    } else if (k == 8u) { /* dead end */
        if (k1 == 2u || k1 == 5u) {
            return RIGHT;
        } else if (k1 == 4u || k1 == 6u) {
            return LEFT;
        } else { /* k1 = 1, 3, 7, 8 */
            return cw ? RIGHT : LEFT;
        }
    }
    return STOP; /* k outside 1..8 */
}

int8_t wf_step(wf_state_t *s, uint8_t k)
{
    int8_t action;

    /* Invalid input: stop for one cycle and keep the history untouched. */
    if (k < 1u || k > 8u || s->k1 < 1u || s->k1 > 8u) {
        return STOP;
    }
    action = wf_decide(k, s->k1, s->fx);
    /* The counter follows the previous state and saturates: only its sign matters. */
    if (s->k1 == 2u && s->fx < WF_FX_MAX) {
        s->fx++;
    } else if (s->k1 == 4u && s->fx > WF_FX_MIN) {
        s->fx--;
    }
    s->k1 = k;
    return action;
}
