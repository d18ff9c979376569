/* Number text without printf (src/base/number_text.c) against printf and strtod, the
 * references it must equal:
 *   - mlpv__fmt_g(x, P) is byte for byte snprintf's "%.Pg" for P = 10 (simulate.csv),
 *     15, 16, 17 and a few others, on 2e6 doubles: random bit patterns (every exponent,
 *     subnormals, NaN and infinities), values of result-file size (1e-12..1e12 with both
 *     signs), short decimals (k / 10^j, where ties and trailing zeros live), and the
 *     edges (powers of 10 and their neighbours, 9.99..95 rounding up a digit);
 *   - mlpv__fmt_double reads back as the same double (strtod) and equals the old
 *     definition (the first of %.15g, %.16g, %.17g that reads back), on 1e6 of them.
 * It also prints how much faster than snprintf it is (no assertion on time). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "base/util.h"

static uint64_t rng = 0x9e3779b97f4a7c15ull;

static uint64_t next(void) /* xorshift64*: reproducible */
{
    rng ^= rng >> 12, rng ^= rng << 25, rng ^= rng >> 27;
    return rng * 2685821657736338717ull;
}

static double uniform(void)
{
    return (double)(next() >> 11) * 0x1p-53;
}

/* The i-th test value of four families in turn. */
static double sample(long i)
{
    switch (i % 4) {
    case 0: { /* any bit pattern */
        uint64_t b = next();
        double x;
        memcpy(&x, &b, sizeof x);
        return x;
    }
    case 1: /* result-file sized */
        return (next() & 1 ? -1 : 1) * pow(10, -12 + 24 * uniform());
    case 2: /* short decimals */
        return (double)(long long)(next() % 2000000001ull - 1000000000ll) / pow(10, (double)(next() % 12));
    default: { /* edges: powers of ten and neighbours, 9.99..95 */
        double p = pow(10, (double)(int)(next() % 60) - 30);
        switch (next() % 4) {
        case 0: return p;
        case 1: return nextafter(p, 0);
        case 2: return nextafter(p, INFINITY);
        default: return (10 - 5 * pow(10, -(double)(next() % 17))) * p;
        }
    }
    }
}

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void test_fmt_g_is_printf(void **state)
{
    (void)state;
    const int precisions[] = {10, 15, 16, 17, 1, 6};
    long bad = 0, n = 2000000;
    for (long i = 0; i < n; i++) {
        double x = sample(i);
        int P = precisions[i < n / 2 ? (i / 4) % 4 : (i / 4) % 6];
        char a[MLPV_FMT_SIZE], b[MLPV_FMT_SIZE];
        int la = mlpv__fmt_g(a, x, P), lb = snprintf(b, sizeof b, "%.*g", P, x);
        if (la != lb || strcmp(a, b)) {
            if (bad++ < 10) print_message("%%.%dg of %a: '%s', printf '%s'\n", P, x, a, b);
        }
    }
    print_message("%ld numbers, %ld differ from printf\n", n, bad);
    assert_int_equal(bad, 0);
}

static void test_fmt_double_round_trip(void **state)
{
    (void)state;
    long bad = 0, n = 1000000;
    for (long i = 0; i < n; i++) {
        double x = sample(i);
        char a[MLPV_FMT_SIZE], ref[MLPV_FMT_SIZE];
        mlpv__fmt_double(a, sizeof a, x);
        if (!isfinite(x)) {
            snprintf(ref, sizeof ref, "%s", isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf"));
        } else {
            for (int d = 15; d <= 17; d++) {
                snprintf(ref, sizeof ref, "%.*g", d, x);
                if (strtod(ref, NULL) == x) break;
            }
            if (strtod(a, NULL) != x && bad++ < 10) print_message("%a -> '%s' reads back wrong\n", x, a);
        }
        if (strcmp(a, ref) && bad++ < 10) print_message("%a -> '%s', the old way '%s'\n", x, a, ref);
    }
    print_message("%ld numbers, %ld wrong\n", n, bad);
    assert_int_equal(bad, 0);
}

/* Timing for the record (printed, not asserted): result-file numbers at %.10g. */
static void test_speed(void **state)
{
    (void)state;
    enum { N = 200000 };
    double *x = malloc(N * sizeof *x), sink = 0;
    assert_non_null(x);
    for (int i = 0; i < N; i++) x[i] = sample(4 * i + 1);
    char b[MLPV_FMT_SIZE];
    double t0 = cpu_now();
    for (int i = 0; i < N; i++) sink += snprintf(b, sizeof b, "%.10g", x[i]);
    double t1 = cpu_now();
    for (int i = 0; i < N; i++) sink += mlpv__fmt_g(b, x[i], 10);
    double t2 = cpu_now();
    for (int i = 0; i < N; i++) sink += strlen(mlpv__fmt_double(b, sizeof b, x[i]));
    double t3 = cpu_now();
    for (int i = 0; i < N; i++) /* the old mlpv__fmt_double */
        for (int d = 15; d <= 17; d++) {
            sink += snprintf(b, sizeof b, "%.*g", d, x[i]);
            if (strtod(b, NULL) == x[i]) break;
        }
    double t4 = cpu_now();
    print_message("%%.10g: snprintf %.0f ns, mlpv__fmt_g %.0f ns (%.1fx); shortest round trip: "
                  "printf and strtod %.0f ns, mlpv__fmt_double %.0f ns (%.1fx) (%g chars)\n",
                  1e9 * (t1 - t0) / N, 1e9 * (t2 - t1) / N, (t1 - t0) / (t2 - t1),
                  1e9 * (t4 - t3) / N, 1e9 * (t3 - t2) / N, (t4 - t3) / (t3 - t2), sink);
    free(x);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fmt_g_is_printf),
        cmocka_unit_test(test_fmt_double_round_trip),
        cmocka_unit_test(test_speed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
