/* Numbers as text without printf per number (util.h): the text of printf's "%.Pg", byte
 * for byte, from a fast path that knows when it is right, and the shortest round-trip
 * form. A result file has ~1e5 numbers (a long train's 2.5e6); snprintf costs ~0.25 us
 * each, the fast path ~0.035 us (bench: tests/base/test_number_text.c prints both).
 *
 * The fast path: x = m 2^e scaled by 10^s in 80-bit long double (64-bit mantissa; 10^s
 * exact for |s| <= 27) is one rounding, relative error <= 2^-64, so v = |x| 10^s is known
 * to v 2^-63 absolute. Rounding v to the nearest integer is then certain unless v is
 * within that of a half-integer (an exact tie or too close to call), and the fast path
 * gives way to snprintf there, as it does outside |s| <= 27 and for non-finite x. */
#include "util.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const uint64_t P10[20] = {1ull,
                                 10ull,
                                 100ull,
                                 1000ull,
                                 10000ull,
                                 100000ull,
                                 1000000ull,
                                 10000000ull,
                                 100000000ull,
                                 1000000000ull,
                                 10000000000ull,
                                 100000000000ull,
                                 1000000000000ull,
                                 10000000000000ull,
                                 100000000000000ull,
                                 1000000000000000ull,
                                 10000000000000000ull,
                                 100000000000000000ull,
                                 1000000000000000000ull,
                                 10000000000000000000ull};

#if LDBL_MANT_DIG >= 64
#define FAST_PATH 1
static const long double P10L[28] = {1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,
                                     1e7L,  1e8L,  1e9L,  1e10L, 1e11L, 1e12L, 1e13L,
                                     1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L, 1e20L,
                                     1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L};
#else
#define FAST_PATH 0
#endif

/* v (0 <= v < 2^63) rounded to the nearest integer (a tie either way: the caller gives
 * ties to snprintf). On x87 by adding 2^63, whose ulp is 1, and reading the significand:
 * a cast truncates, and GCC switches the x87 rounding mode twice for it (fldcw, slow). */
#if FAST_PATH
static uint64_t nearest(long double v)
{
#if (defined(__x86_64__) || defined(__i386__)) && LDBL_MANT_DIG == 64
    long double w = v + 0x1p63L;
    uint64_t sig;
    memcpy(&sig, &w, sizeof sig); /* the 64-bit significand, explicit leading bit 2^63 */
    return sig - (1ull << 63);
#else
    return (uint64_t)(v + 0.5L);
#endif
}
#endif

/* ax > 0 finite rounded to P significant digits: *n (P digits: 10^(P-1) <= n < 10^P) and
 * the decimal exponent *X of its first digit. 0 when the fast path cannot be sure. */
static int round_digits(double ax, int P, uint64_t *n, int *X)
{
#if FAST_PATH
    uint64_t bits;
    memcpy(&bits, &ax, sizeof bits);
    int e2 = (int)(bits >> 52) - 1022; /* frexp's exponent for normal ax; subnormals: < -1021 */
    /* floor(log10 ax), or one less near a power of 10 (the loop raises it; a guess above
     * would round to P - 1 digits): log2 of ax from below as e2 - 1 plus its significand's
     * fraction f (f <= log2(1 + f), at most 0.086 less), times log10(2), less 1e-9 for the
     * roundings of this sum; +400 makes the truncation a floor (ax >= 2^-1074 > 10^-324) */
    double frac = (double)(bits & ((1ull << 52) - 1)) * 0x1p-52;
    int x10 = (int)(((double)(e2 - 1) + frac) * 0.30102999566398120 - 1e-9 + 400.0) - 400;
    for (int iter = 0; iter < 4; iter++) {
        int s = P - 1 - x10;
        if (s > 27 || s < -27) return 0;
        long double v = s >= 0 ? (long double)ax * P10L[s] : (long double)ax / P10L[-s];
        uint64_t r = nearest(v);
        long double dist = fabsl(v - (long double)(int64_t)r), tol = v * 0x1p-62L; /* <= 1/2 */
        if (0.5L - dist <= tol) return 0; /* a tie, or too close to tell */
        if (r >= P10[P]) x10++; /* the guess was low, or v rounded up to 10^P */
        else if (r < P10[P - 1]) x10--;
        else {
            *n = r, *X = x10;
            return 1;
        }
    }
#endif
    (void)ax, (void)P, (void)n, (void)X;
    return 0;
}

/* n's P digits, x's sign and exponent X as printf's %g writes them (trailing zeros and a
 * bare point dropped; scientific below 1e-4 and from 10^P). Returns the length. */
static int layout(char *buf, int neg, uint64_t n, int X, int P)
{
    static const char pairs[] = "00010203040506070809101112131415161718192021222324"
                                "25262728293031323334353637383940414243444546474849"
                                "50515253545556575859606162636465666768697071727374"
                                "75767778798081828384858687888990919293949596979899";
    char d[20];
    int left = P; /* digits still to write, from the last */
    for (; left >= 2; left -= 2, n /= 100) memcpy(d + left - 2, pairs + 2 * (n % 100), 2);
    if (left == 1) d[0] = (char)('0' + n);
    int nd = P;
    while (nd > 1 && d[nd - 1] == '0') nd--;
    char *o = buf;
    if (neg) *o++ = '-';
    if (X < -4 || X >= P) {
        *o++ = d[0];
        if (nd > 1) {
            *o++ = '.';
            memcpy(o, d + 1, (size_t)nd - 1), o += nd - 1;
        }
        *o++ = 'e';
        *o++ = X < 0 ? '-' : '+';
        int ax = X < 0 ? -X : X;
        if (ax >= 100) *o++ = (char)('0' + ax / 100);
        *o++ = (char)('0' + ax / 10 % 10);
        *o++ = (char)('0' + ax % 10);
    } else if (X >= 0) {
        memcpy(o, d, (size_t)X + 1), o += X + 1;
        if (nd > X + 1) {
            *o++ = '.';
            memcpy(o, d + X + 1, (size_t)(nd - X - 1)), o += nd - X - 1;
        }
    } else {
        *o++ = '0', *o++ = '.';
        for (int i = 0; i < -X - 1; i++) *o++ = '0';
        memcpy(o, d, (size_t)nd), o += nd;
    }
    *o = 0;
    return (int)(o - buf);
}

int mlpv__fmt_g(char *buf, double x, int P)
{
    if (P < 1) P = 1;
    if (P > 17) P = 17;
    uint64_t n;
    int X;
    if (x == 0) return layout(buf, signbit(x) != 0, 0, 0, 1);
    if (isfinite(x) && round_digits(fabs(x), P, &n, &X)) return layout(buf, x < 0, n, X, P);
    return snprintf(buf, MLPV_FMT_SIZE, "%.*g", P, x);
}

/* Whether n 10^k (n < 10^17) reads back as ax. Exact by Clinger's fast path when n and
 * 10^|k| are exact doubles (one correctly rounded operation, as strtod does); else n 10^k
 * in long double (relative error <= 2^-64) against the midpoints to ax's neighbours (exact
 * in long double), and strtod of the text when it is too close to a midpoint to tell. */
static int reads_back(const char *text, uint64_t n, int k, double ax)
{
    static const double P10D[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                    1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                    1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    if (n <= (1ull << 53) && k >= -22 && k <= 22) {
        double d = (double)n;
        return (k >= 0 ? d * P10D[k] : d / P10D[-k]) == ax;
    }
#if FAST_PATH
    if (k >= -27 && k <= 27) {
        long double d = k >= 0 ? (long double)n * P10L[k] : (long double)n / P10L[-k];
        long double lo = ((long double)ax + (long double)nextafter(ax, 0)) / 2;
        long double hi = ((long double)ax + (long double)nextafter(ax, INFINITY)) / 2;
        long double tol = d * 0x1p-62L;
        if (d - lo > tol && hi - d > tol) return 1;
        if (lo - d > tol || d - hi > tol) return 0;
    }
#endif
    return fabs(strtod(text, NULL)) == ax;
}

/* n17 (17 digits, exponent X of x's rounding) rounded to P < 17 digits, as x itself
 * rounds, into *n, *Xp: decided by the dropped digits unless they are exactly half a unit
 * (then x's own rounding is needed: 0). */
static int shorten(uint64_t n17, int X, int P, uint64_t *n, int *Xp)
{
    uint64_t unit = P10[17 - P], drop = n17 % unit, r = n17 / unit;
    if (2 * drop == unit) return 0;
    r += 2 * drop > unit;
    if (r == P10[P]) r /= 10, X++; /* 9.99..9 rounded up a digit */
    *n = r, *Xp = X;
    return 1;
}

char *mlpv__fmt_double(char *buf, unsigned long size, double x)
{
    char t[MLPV_FMT_SIZE];
    if (!isfinite(x)) {
        snprintf(buf, size, "%s", isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf"));
        return buf;
    }
    uint64_t n17 = 0;
    int X17 = 0, fast = x != 0 && round_digits(fabs(x), 17, &n17, &X17);
    for (int digits = 15; digits <= 17; digits++) {
        uint64_t n = n17;
        int X = X17;
        if (fast && (digits == 17 || shorten(n17, X17, digits, &n, &X) ||
                     round_digits(fabs(x), digits, &n, &X))) {
            layout(t, x < 0, n, X, digits);
            if (digits == 17 || reads_back(t, n, X - digits + 1, fabs(x))) break;
        } else { /* zero, or the fast path unsure: printf and strtod */
            snprintf(t, sizeof t, "%.*g", digits, x);
            if (strtod(t, NULL) == x) break;
        }
    }
    if (size) { /* as snprintf "%s" would: truncated to size - 1 characters */
        size_t len = strlen(t), n = len < size - 1 ? len : size - 1;
        memcpy(buf, t, n), buf[n] = 0;
    }
    return buf;
}
