/* `mlpv simulate --threads N` (src/io/simulate_threads.h): the summary and simulate.csv do
 * not depend on N, and are what they were on one thread before, against references
 * computed here another way:
 *   - simulate.csv byte for byte equal to the file written with printf ("%.10g" for every
 *     number, "%g" in the labels: what mlpv__fmt_g reproduces), for 1, 2, 3 and 8 threads,
 *     with the default blocks (the long train at a 0.25 ms step: 24042 rows, ~340 blocks)
 *     and with blocks of 1, 37 and 50 rows; at the block boundaries: rows = 20 x 50 exactly,
 *     and one row more or less;
 *   - the summary bit for bit (memcmp) equal to one thread's for 2, 3 and 8 threads, and
 *     its per-row part (w_mid, w_static_mid, the body accelerations with the time and
 *     state of the largest) bit for bit equal to the plain sequential loop over the rows
 *     that the summary was before it ran on threads: the paper's hard platoon (body
 *     states, midspan an output point), the same with output points off midspan (the
 *     midspan deflection from the modes), the long train (50 axles, no body state).
 * Exact equality, no tolerance: the threads only split the rows; every number is computed
 * by the same operations in the same order, and the maxima merged in row order. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/simulate_threads.h"
#include "mlpv/continuum.h"
#include "mlpv/plant.h"
#include "mlpv/scenario.h"
#include "mlpv/sim.h"
#include "sim_compare.h"

typedef struct {
    mlpv_scenario *sc;
    mlpv_sim_result res;
} run_t;

static void load_and_run(const char *example, const char *set, run_t *r)
{
    memset(r, 0, sizeof *r);
    r->sc = test_load_example(example, set);
    mlpv_error e;
    mlpv_error_clear(&e);
    mlpv_status s = mlpv_simulate(r->sc->plant, &r->sc->sim, &r->res, &e);
    if (s) print_error("%s: %s\n", example, e.message);
    assert_int_equal(s, 0);
}

static void run_free(run_t *r)
{
    mlpv_sim_result_clear(&r->res);
    mlpv_scenario_free(r->sc);
}

/* simulate.csv as printf writes it: the reference. */
static char *printf_csv(const mlpv_sim_result *res, const mlpv_sim_summary *sum, size_t *len)
{
    int np = res->npoints, m = res->ncontacts, mr = sum->ncontacts;
    size_t cap = 4096 + (size_t)res->nt * (2 + 3 * (size_t)np + 2 * (size_t)m) * 24;
    char *s = malloc(cap);
    assert_non_null(s);
    size_t n = 0;
#define OUT(...) (n += (size_t)snprintf(s + n, cap - n, __VA_ARGS__))
    OUT("t");
    for (int i = 0; i < np; i++) OUT(",w@%g", res->points[i]);
    for (int j = 0; j < mr; j++) OUT(",W%d", j + 1);
    for (int i = 0; i < np; i++) OUT(",v@%g", res->points[i]);
    for (int i = 0; i < np; i++) OUT(",a@%g", res->points[i]);
    for (int j = 0; j < mr; j++) OUT(",pos%d", j + 1);
    OUT(",w_static@%g", sum->mid);
    for (int j = mr; j < m; j++) OUT(",actuator%d", j - mr + 1);
    OUT("\n");
    for (int k = 0; k < res->nt; k++) {
        size_t kp = (size_t)k * np, km = (size_t)k * m;
        OUT("%.10g", res->t[k]);
        for (int i = 0; i < np; i++) OUT(",%.10g", res->w[kp + i]);
        for (int j = 0; j < mr; j++) OUT(",%.10g", res->W[km + j]);
        for (int i = 0; i < np; i++) OUT(",%.10g", res->v[kp + i]);
        for (int i = 0; i < np; i++) OUT(",%.10g", res->a[kp + i]);
        for (int j = 0; j < mr; j++) OUT(",%.10g", res->zeta[km + j]);
        OUT(",%.10g", sum->w_static_mid[k]);
        for (int j = mr; j < m; j++) OUT(",%.10g", res->W[km + j]);
        OUT("\n");
    }
#undef OUT
    assert_true(n < cap);
    *len = n;
    return s;
}

/* The offset of the first byte where the file differs from ref (its length if none). */
static size_t first_difference(const char *path, const char *ref, size_t nref, size_t *nfile)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    static char buf[1 << 16];
    size_t off = 0, n, diff = (size_t)-1;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0) {
        for (size_t i = 0; i < n && diff == (size_t)-1; i++)
            if (off + i >= nref || buf[i] != ref[off + i]) diff = off + i;
        off += n;
    }
    fclose(f);
    *nfile = off;
    if (diff == (size_t)-1) diff = off < nref ? off : nref;
    return diff;
}

/* Write simulate.csv of res on `threads` threads in blocks of block_rows and compare it
 * with the reference, byte for byte. */
static void check_csv(const run_t *r, const mlpv_sim_result *res, const mlpv_sim_summary *sum,
                      int threads, int block_rows, const char *ref, size_t nref)
{
    char dir[] = "/tmp/test_simulate_threads.XXXXXX", path[128];
    assert_non_null(mkdtemp(dir));
    mlpv_error e;
    mlpv_error_clear(&e);
    mlpv_status s = mlpv__report_simulate_csv(dir, r->sc->plant, res, sum, threads, block_rows, &e);
    if (s) print_error("%s\n", e.message);
    assert_int_equal(s, 0);
    snprintf(path, sizeof path, "%s/simulate.csv", dir);
    size_t n, k = first_difference(path, ref, nref, &n);
    if (n != nref || k != nref) {
        print_error("%d threads, blocks of %d rows, %d rows: differs from printf at byte %zu "
                    "(%zu against %zu bytes)\n", threads, block_rows, res->nt, k, n, nref);
        fail();
    }
    unlink(path);
    rmdir(dir);
}

static void summarize(const run_t *r, int threads, mlpv_sim_summary *sum)
{
    mlpv_error e;
    mlpv_error_clear(&e);
    mlpv_status s = mlpv__sim_summarize(r->sc->plant, &r->res, sum, threads, &e);
    if (s) print_error("%s\n", e.message);
    assert_int_equal(s, 0);
}

static void test_csv_paper_hard(void **state)
{
    (void)state;
    run_t r;
    load_and_run("paper_hard.json", NULL, &r);
    mlpv_sim_summary sum;
    summarize(&r, 1, &sum);
    size_t nref;
    char *ref = printf_csv(&r.res, &sum, &nref);
    const int threads[] = {1, 2, 3, 8}, blocks[] = {0, 1, 37};
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 3; b++) check_csv(&r, &r.res, &sum, threads[a], blocks[b], ref, nref);
    free(ref);
    /* the block boundaries: 20 blocks of 50 rows exactly, and one row less or more */
    assert_true(r.res.nt > 1001);
    for (int d = -1; d <= 1; d++) {
        mlpv_sim_result cut = r.res; /* the first rows: same arrays, fewer rows */
        cut.nt = 1000 + d;
        ref = printf_csv(&cut, &sum, &nref);
        for (int a = 0; a < 3; a++) check_csv(&r, &cut, &sum, threads[a], 50, ref, nref);
        free(ref);
    }
    mlpv_sim_summary_clear(&sum);
    run_free(&r);
}

/* A long file over hundreds of default-sized blocks. */
static void test_csv_long_train(void **state)
{
    (void)state;
    run_t r;
    load_and_run("train_hslm_a1.json", "simulate.output_step=2.5e-4", &r);
    assert_true(r.res.nt > 24000);
    mlpv_sim_summary sum;
    summarize(&r, 2, &sum);
    size_t nref;
    char *ref = printf_csv(&r.res, &sum, &nref);
    assert_true(nref > 100 * (size_t)MLPV_CSV_BLOCK_TEXT); /* ~24 MB: many blocks */
    for (int t = 1; t <= 3; t++) check_csv(&r, &r.res, &sum, t, 0, ref, nref);
    free(ref);
    mlpv_sim_summary_clear(&sum);
    run_free(&r);
}

static int is_body_state(const char *name) /* report.h: vz, v_b, v_b1 .. v_bn */
{
    if (!strcmp(name, "vz")) return 1;
    if (strncmp(name, "v_b", 3)) return 0;
    for (const char *c = name + 3; *c; c++)
        if (*c < '0' || *c > '9') return 0;
    return 1;
}

/* The per-row part as one loop over the rows did it (the summary before the threads). */
static void sequential_rows(const run_t *r, const mlpv_sim_summary *sum)
{
    const mlpv_plant *p = r->sc->plant;
    const mlpv_sim_result *res = &r->res;
    int np = res->npoints, m = res->ncontacts, nx = res->nx, nv = p->nveh, imid = -1;
    for (int i = 0; i < np; i++)
        if (fabs(res->points[i] - sum->mid) <= 1e-12 * p->cont->length) imid = i;
    mlpv_plant_work *w = NULL;
    mlpv_error e;
    assert_int_equal(mlpv_plant_work_create(p, &w, &e), 0);
    double *xdot = malloc((size_t)nx * sizeof *xdot), *amax = malloc((size_t)nv * sizeof *amax);
    double *tmax = malloc((size_t)nv * sizeof *tmax);
    int *smax = malloc((size_t)nv * sizeof *smax), checked = 0;
    assert_true(xdot && amax && tmax && smax);
    for (int v = 0; v < nv; v++) amax[v] = 0, tmax[v] = 0, smax[v] = -1;
    for (int k = 0; k < res->nt; k++) {
        double wm, ws = 0;
        if (imid >= 0) wm = res->w[(size_t)k * np + imid];
        else mlpv_plant_bridge(p, res->x + (size_t)k * nx, NULL, sum->mid, &wm, NULL, NULL);
        if (m) assert_int_equal(mlpv_continuum_static(p->cont, m, res->zeta + (size_t)k * m, p->d, sum->mid, &ws, &e), 0);
        assert_memory_equal(&wm, &sum->w_mid[k], sizeof wm);
        assert_memory_equal(&ws, &sum->w_static_mid[k], sizeof ws);
        mlpv_plant_rhs(p, w, res->t[k], res->x + (size_t)k * nx, m ? res->contact + (size_t)k * m : NULL, xdot, NULL);
        for (int v = 0; v < nv; v++) {
            const mlpv_vehicle *veh = &p->veh[v];
            if (mlpv_vehicle_parked(veh)) continue;
            for (int i = 0; i < veh->ns; i++) {
                if (!is_body_state(veh->state_name[i])) continue;
                double a = fabs(xdot[p->veh_offset[v] + i]);
                if (a > amax[v] || smax[v] < 0) amax[v] = a, tmax[v] = res->t[k], smax[v] = i;
            }
        }
    }
    for (int v = 0; v < nv; v++) {
        if (smax[v] < 0) {
            assert_true(isnan(sum->max_body_acc[v]) && sum->body_state[v] == -1);
            continue;
        }
        assert_memory_equal(&amax[v], &sum->max_body_acc[v], sizeof(double));
        assert_memory_equal(&tmax[v], &sum->t_max_body_acc[v], sizeof(double));
        assert_int_equal(smax[v], sum->body_state[v]);
        checked++;
    }
    assert_int_equal(checked, sum->nbody);
    free(xdot), free(amax), free(tmax), free(smax);
    mlpv_plant_work_free(w);
}

static void check_summary(const char *example, const char *set, int want_body, int want_mid)
{
    run_t r;
    load_and_run(example, set, &r);
    mlpv_sim_summary one, many;
    summarize(&r, 1, &one);
    assert_int_equal(one.nbody > 0, want_body);
    int on_point = 0;
    for (int i = 0; i < r.res.npoints; i++) on_point |= fabs(r.res.points[i] - one.mid) < 1e-9;
    assert_int_equal(on_point, want_mid);
    sequential_rows(&r, &one);
    const int threads[] = {2, 3, 8};
    for (int a = 0; a < 3; a++) {
        summarize(&r, threads[a], &many);
        test_same_summary(&one, &many);
        mlpv_sim_summary_clear(&many);
    }
    mlpv_sim_summary_clear(&one);
    run_free(&r);
}

static void test_summary(void **state)
{
    (void)state;
    check_summary("paper_hard.json", NULL, 1, 1);
    check_summary("paper_hard.json", "simulate.points=[4, 7.5]", 1, 0);
    check_summary("train_hslm_a1.json", "simulate.output_step=2.5e-4", 0, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_csv_paper_hard),
        cmocka_unit_test(test_csv_long_train),
        cmocka_unit_test(test_summary),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
