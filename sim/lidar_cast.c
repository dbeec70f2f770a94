/* SPDX-License-Identifier: MIT
 *
 * The ray caster of sim/lidar.py (RayCaster.cast) plus the noise model of Lidar.scan, in one
 * call per scan.  It is the same algorithm on the same precomputed primitives, operation for
 * operation, so it returns the numpy caster's ranges up to the last bits of libm's atan2/asin:
 * every primitive (a wall face turned towards the lidar, or a round cap) covers one contiguous
 * range of beam indices, and within it every beam hits the primitive.  Built on demand by
 * sim/lidar_native.py with the system C compiler; the numpy caster stays the reference.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>

/* Complex numbers are (re, im) pairs of doubles, as numpy stores complex128. */
typedef struct {
    int64_t beams;        /* n */
    int64_t faces;        /* f: primitives [0, f) are faces, [f, k) caps */
    int64_t prims;        /* k */
    double inv;           /* beam indices per radian */
    double widen;         /* half-angle widening of every interval, radians */
    double r2;            /* cap radius squared */
    double max_range;
    const double *pts;    /* 2k complex: [face starts | caps | face ends | caps] */
    const double *rr;     /* 2k: 0 for faces, the radius for caps */
    const double *nlc;    /* f complex: conjugate of each face's left unit normal */
    const double *zb;     /* n complex: unit vector of each beam relative to the heading */
    double *out;          /* n: where the ranges go */
    /* The noise model, in float32 as Lidar draws it (rows of n values, NULL when not drawn):
     * reading += (double)(normal * noise_std); a beam with uniform < dropout returns garbage
     * instead, 0 below dropout / 3, NaN below 2 dropout / 3, else inf. */
    const float *normal;
    const float *uniform;
    float noise_std, dropout, third, two_thirds;
} ls_caster_t;

/* numpy's float modulo: the result has the divisor's sign. */
static double floor_mod(double a, double b) {
    double m = fmod(a, b);
    if (m != 0.0 && ((b < 0.0) != (m < 0.0))) {
        m += b;
    }
    return m;
}

static int64_t index_mod(int64_t a, int64_t n) {
    int64_t m = a % n;
    return m < 0 ? m + n : m;
}

/* Ranges of all beams from (x, y) with the given heading into c->out[0..n); inf beyond range.
 * With row >= 0, the noise of row `row` is added, readings beyond range become inf, then the
 * dropped beams are replaced by their garbage (Lidar.scan's order, float32 compares as numpy's). */
void ls_scan(const ls_caster_t *c, double x, double y, double heading, int64_t row) {
    const int64_t n = c->beams, f = c->faces, k = c->prims;
    double *out = c->out;
    const double inv = c->inv;
    const double ch = cos(heading), sh = sin(heading);
    const float *normal, *uniform;
    int64_t i, j;
    for (i = 0; i < n; i++) {
        out[i] = INFINITY;
    }
    for (j = 0; j < k; j++) {
        const double lx = c->pts[2 * j] - x, ly = c->pts[2 * j + 1] - y;
        const double hx = c->pts[2 * (k + j)] - x, hy = c->pts[2 * (k + j) + 1] - y;
        const double dlo = hypot(lx, ly), dhi = hypot(hx, hy);
        double lo = atan2(ly, lx) - (asin(fmin(c->rr[j] / dlo, 1.0)) + c->widen);
        double hi = atan2(hy, hx) + (asin(fmin(c->rr[k + j] / dhi, 1.0)) + c->widen);
        double span, ilo, ihi, hneg = 0.0, qr, qi, dd = 0.0;
        int64_t b, first, last, beam;
        lo = lo * inv - heading * inv;
        hi = hi * inv - heading * inv;
        span = floor_mod(hi - lo, (double)n);
        ilo = ceil(lo);
        ihi = floor(span + lo);
        if (j < f) {
            const double nr = c->nlc[2 * j], ni = c->nlc[2 * j + 1];
            hneg = lx * nr - ly * ni;
            if (hneg >= 0.0) {
                continue; /* turned away from the lidar */
            }
            qr = nr * ch - ni * sh;
            qi = nr * sh + ni * ch;
        } else {
            qr = lx * ch + ly * sh; /* conj(rel) * e^{i heading} */
            qi = lx * sh - ly * ch;
            dd = dlo * dlo - c->r2;
        }
        if (ihi < ilo) {
            continue;
        }
        first = (int64_t)ilo;
        last = (int64_t)ihi;
        beam = index_mod(first, n); /* then counted on: one division per primitive, not per beam */
        for (b = first; b <= last; b++, beam = beam + 1 == n ? 0 : beam + 1) {
            const double val = c->zb[2 * beam] * qr - c->zb[2 * beam + 1] * qi;
            double t;
            if (j < f) {
                t = hneg / val;
            } else {
                double disc = val * val - dd;
                t = val - sqrt(disc > 0.0 ? disc : 0.0);
            }
            if (t < out[beam]) {
                out[beam] = t;
            }
        }
    }
    for (i = 0; i < n; i++) {
        if (out[i] > c->max_range) {
            out[i] = INFINITY;
        }
    }
    if (row < 0) {
        return;
    }
    normal = c->normal != NULL ? c->normal + row * n : NULL;
    uniform = c->uniform != NULL ? c->uniform + row * n : NULL;
    for (i = 0; i < n; i++) {
        double r = out[i];
        if (normal != NULL) {
            r += (double)(normal[i] * c->noise_std);
            if (r > c->max_range) {
                r = INFINITY;
            }
        }
        if (uniform != NULL && uniform[i] < c->dropout) {
            r = uniform[i] < c->third ? 0.0 : uniform[i] < c->two_thirds ? NAN : INFINITY;
        }
        out[i] = r;
    }
}
