/* The summary of a simulation behind simulate.json and the terminal report
 * (mlpv_sim_summarize, mlpv/report.h), its per-row work on several threads
 * (simulate_threads.h). */
#include "mlpv/report.h"
#include "ordered_blocks.h"
#include "simulate_threads.h"

#include "mlpv/continuum.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mlpv_sim_summary_clear(mlpv_sim_summary *sum)
{
    if (!sum) return;
    free(sum->max_w), free(sum->min_w), free(sum->max_W), free(sum->min_W);
    free(sum->max_dynamic_force), free(sum->static_force), free(sum->w_mid),
        free(sum->w_static_mid);
    free(sum->max_abs_a), free(sum->max_body_acc), free(sum->t_max_body_acc),
        free(sum->body_state), free(sum->max_actuator_force);
    memset(sum, 0, sizeof *sum);
}

static void warn(mlpv_sim_summary *sum, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void warn(mlpv_sim_summary *sum, const char *fmt, ...)
{
    if (sum->nwarnings >= MLPV_SIM_MAX_WARNINGS) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(sum->warnings[sum->nwarnings++], sizeof sum->warnings[0], fmt, ap);
    va_end(ap);
}

/* The warnings of mlpv_sim_summary (report.h), from the contact positions of the rows. */
static void find_warnings(const mlpv_plant *p, const mlpv_sim_result *res, mlpv_sim_summary *sum)
{
    int m = res->ncontacts, nt = res->nt;
    double L = p->cont->length;
    for (int v = 0; v < p->nveh; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        if (mlpv_vehicle_parked(veh)) continue; /* an actuator */
        if (fabs(veh->speed) > 150)
            warn(sum, "vehicle %d: speed %g m/s is above 150 m/s (%g km/h): was it given in km/h?",
                 v + 1, veh->speed, 3.6 * veh->speed);
        int on = 0, at_end = 0;
        for (int j = 0; j < m; j++) {
            if (p->contact_veh[j] != v) continue;
            for (int r = 0; r < nt && !on; r++) {
                double z = res->zeta[(size_t)r * m + j];
                on = z >= 0 && z <= L;
            }
            double ze = res->zeta[(size_t)(nt - 1) * m + j];
            at_end |= ze > 0 && ze < L;
        }
        if (!on)
            warn(sum, "vehicle %d never reaches the span [0, %g] m during the run: check its "
                      "position and the direction of its speed", v + 1, L);
        if (at_end)
            warn(sum, "vehicle %d is still on the span at the end (t = %g s): the peaks and the "
                      "DAF are of a truncated run (give a longer simulate.duration)", v + 1,
                 res->t[nt - 1]);
    }
    if (sum->rail && !sum->modes.enough) {
        const mlpv_en1991_modes *md = &sum->modes;
        if (md->kept < 3)
            warn(sum, "bridge modes: %d kept, but EN 1991-2 asks for modes up to max(30 Hz, "
                      "1.5 n0, n3), the third mode included: give bridge.modes >= 3 (and enough "
                      "to pass %g Hz)", md->kept, md->cutoff);
        else
            warn(sum, "bridge modes: the %d kept reach %g Hz, below EN 1991-2's cut-off max(30 "
                      "Hz, 1.5 n0, n3) = %g Hz (n0 = %g Hz): the deck acceleration misses modes; "
                      "give more bridge.modes", md->kept, md->highest, md->cutoff, md->n0);
    }
    double *lo = malloc(2 * sizeof(double) * (size_t)(p->nveh ? p->nveh : 1));
    if (!lo) return; /* the overlap warning only: the run's results are complete */
    double *hi = lo + p->nveh;
    for (int v = 0; v < p->nveh; v++) lo[v] = INFINITY, hi[v] = -INFINITY;
    for (int j = 0; j < m; j++) { /* each vehicle's contacts at t = 0 */
        int v = p->contact_veh[j];
        lo[v] = fmin(lo[v], res->zeta[j]), hi[v] = fmax(hi[v], res->zeta[j]);
    }
    for (int v = 0; v < p->nveh; v++)
        for (int u = v + 1; u < p->nveh; u++)
            if (!mlpv_vehicle_parked(&p->veh[v]) && !mlpv_vehicle_parked(&p->veh[u]) &&
                lo[v] <= hi[u] && lo[u] <= hi[v])
                warn(sum, "vehicles %d and %d overlap at t = 0 (contacts in [%g, %g] m and [%g, %g] "
                          "m): is the platoon spacing shorter than a vehicle?",
                     v + 1, u + 1, lo[v], hi[v], lo[u], hi[u]);
    free(lo);
}

/* A body velocity state: sprung_mass "vz", quarter_car and half_car "v_b", a train's
 * sprung axles "v_b1" .. "v_bn" (mlpv/vehicle.h). */
static int is_body_state(const char *name)
{
    if (!strcmp(name, "vz")) return 1;
    if (strncmp(name, "v_b", 3)) return 0;
    for (const char *c = name + 3; *c; c++)
        if (*c < '0' || *c > '9') return 0;
    return 1;
}

/* Whether each vehicle has a body state (max_body_acc NAN and body_state -1 if not). */
static mlpv_status body_setup(const mlpv_plant *p, mlpv_sim_summary *sum, mlpv_error *err)
{
    int nv = p->nveh;
    size_t vn = (size_t)(nv ? nv : 1);
    sum->nveh = nv;
    sum->max_body_acc = malloc(vn * sizeof(double));
    sum->t_max_body_acc = malloc(vn * sizeof(double));
    sum->body_state = malloc(vn * sizeof(int));
    if (!sum->max_body_acc || !sum->t_max_body_acc || !sum->body_state)
        return MLPV_FAIL(err, MLPV_ENOMEM, "simulation summary");
    for (int v = 0; v < nv; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        int has = 0;
        for (int i = 0; i < veh->ns && !has && !mlpv_vehicle_parked(veh); i++)
            has = is_body_state(veh->state_name[i]);
        sum->max_body_acc[v] = has ? 0 : NAN;
        sum->t_max_body_acc[v] = has ? 0 : NAN;
        sum->body_state[v] = -1;
        sum->nbody += has;
    }
    return MLPV_OK;
}

/* A vehicle's largest body acceleration over some rows: |dv/dt|, its time, its state. */
typedef struct {
    double a, t;
    int state; /* -1: none yet */
} body_max;

/* One thread's rule over the rows in order: the first value is taken whatever it is (a
 * NaN too), then only a larger one. A block after the first starts below every value
 * (-1 < |x|), so NaNs never enter it and it holds the first of its largest; merged in row
 * order, each replacing the result so far only when larger, the blocks give exactly the
 * one-thread result. */
static void body_take(body_max *b, double a, double t, int state)
{
    if (a > b->a || b->state < 0) {
        if (b->a < 0 && !(a >= 0)) return; /* a later block's start: no NaN */
        b->a = a, b->t = t, b->state = state;
    }
}

#define SUMMARY_BLOCK_ROWS 256 /* ~0.1-0.4 ms of work a block */

/* The per-row work, by blocks of rows (ordered_blocks.h): w_mid and w_static_mid of each
 * row, and per slot (its workspace, its partial body maxima) the body accelerations. */
struct mlpv__sum_rows {
    const mlpv_plant *p;
    const mlpv_sim_result *res;
    mlpv_sim_summary *sum;
    int imid; /* midspan's output point, or -1 */
    int slots, nblocks;
    int first;              /* the block that blocks_run's block 0 is (the rows from there) */
    mlpv_plant_work **work; /* per slot, when there are body states */
    double *xdot;           /* slots x nx */
    body_max *bm;           /* slots x nveh */
    char *has;              /* nveh: has a body state (the summary's maxima change meanwhile) */
    double *on_pos, *on_d;  /* slots x ncontacts: the row's contacts on the span, their d_j */
    mlpv_status *st;        /* per slot: a failed block's status and message */
    mlpv_error *errs;
};
typedef mlpv__sum_rows rows_job;

static int rows_make(void *ctx, int block, int slot)
{
    rows_job *j = ctx;
    const mlpv_plant *p = j->p;
    const mlpv_sim_result *res = j->res;
    mlpv_sim_summary *sum = j->sum;
    int np = res->npoints, m = res->ncontacts, nx = res->nx, nv = p->nveh;
    block += j->first;
    int k0 = block * SUMMARY_BLOCK_ROWS, k1 = k0 + SUMMARY_BLOCK_ROWS;
    if (k1 > res->nt) k1 = res->nt;
    double *xdot = j->xdot + (size_t)slot * (size_t)nx;
    body_max *bm = j->bm + (size_t)slot * (size_t)(nv ? nv : 1);
    for (int v = 0; v < nv; v++) bm[v] = (body_max){block ? -1 : 0, 0, -1};
    for (int k = k0; k < k1; k++) {
        double wm, ws = 0;
        if (j->imid >= 0)
            wm = res->w[(size_t)k * np + j->imid];
        else
            mlpv_plant_bridge(p, res->x + (size_t)k * nx, NULL, sum->mid, &wm, NULL, NULL);
        /* the static loads on the span: off it a contact's shapes are exactly zero (the plant
         * skips them too: plant_geometry.c), so leaving them out changes no bit of the sum
         * and spares most evaluations of a long train's */
        const double *zeta = res->zeta + (size_t)k * m;
        double *on_pos = j->on_pos + (size_t)slot * (size_t)m, *on_d = j->on_d + (size_t)slot * (size_t)m;
        int non = 0;
        for (int c = 0; c < m; c++)
            if (zeta[c] >= 0 && zeta[c] <= p->cont->length) on_pos[non] = zeta[c], on_d[non++] = p->d[c];
        mlpv_status s;
        if (m > 0 && (s = mlpv_continuum_static(p->cont, non, on_pos, on_d, sum->mid, &ws,
                                                &j->errs[slot]))) {
            j->st[slot] = s;
            return 1 + slot; /* where the message is */
        }
        sum->w_mid[k] = wm, sum->w_static_mid[k] = ws;
        if (!sum->nbody) continue;
        mlpv_plant_rhs(p, j->work[slot], res->t[k], res->x + (size_t)k * nx,
                       m ? res->contact + (size_t)k * m : NULL, xdot, NULL);
        for (int v = 0; v < nv; v++) {
            const mlpv_vehicle *veh = &p->veh[v];
            if (!j->has[v]) continue;
            const double *xd = xdot + p->veh_offset[v];
            for (int i = 0; i < veh->ns; i++)
                if (is_body_state(veh->state_name[i])) body_take(&bm[v], fabs(xd[i]), res->t[k], i);
        }
    }
    return 0;
}

/* Block by block in row order: its body maxima into the summary's. */
static int rows_use(void *ctx, int block, int slot)
{
    rows_job *j = ctx;
    mlpv_sim_summary *sum = j->sum;
    block += j->first;
    const body_max *bm = j->bm + (size_t)slot * (size_t)(j->p->nveh ? j->p->nveh : 1);
    for (int v = 0; sum->nbody && v < j->p->nveh; v++) {
        if (!j->has[v] || bm[v].state < 0) continue;
        if (block == 0 || bm[v].a > sum->max_body_acc[v])
            sum->max_body_acc[v] = bm[v].a, sum->t_max_body_acc[v] = bm[v].t,
            sum->body_state[v] = bm[v].state;
    }
    return 0;
}

static void rows_free(rows_job *j)
{
    if (!j) return;
    for (int i = 0; j->work && i < j->slots; i++) mlpv_plant_work_free(j->work[i]);
    free(j->work), free(j->xdot), free(j->bm), free(j->st), free(j->errs), free(j->has);
    free(j->on_pos), free(j->on_d);
    free(j);
}

/* The per-row work's job, each of its slots with its own plant workspace. */
static mlpv_status rows_open(const mlpv_plant *p, const mlpv_sim_result *res, mlpv_sim_summary *sum,
                             int imid, int threads, rows_job **out, mlpv_error *err)
{
    *out = NULL;
    int nt = res->nt, nblocks = (nt + SUMMARY_BLOCK_ROWS - 1) / SUMMARY_BLOCK_ROWS;
    if (threads < 1) threads = 1;
    if (threads > MLPV_BLOCKS_MAX_THREADS) threads = MLPV_BLOCKS_MAX_THREADS;
    int slots = threads == 1 ? 1 : 2 * threads;
    if (slots > nblocks) slots = nblocks;
    size_t ns = (size_t)slots, nv = (size_t)(p->nveh ? p->nveh : 1);
    rows_job *j = calloc(1, sizeof *j);
    if (!j) return MLPV_FAIL(err, MLPV_ENOMEM, "simulation summary");
    *j = (rows_job){.p = p, .res = res, .sum = sum, .imid = imid, .slots = slots, .nblocks = nblocks};
    j->work = calloc(ns, sizeof *j->work);
    j->xdot = malloc(ns * (size_t)res->nx * sizeof *j->xdot);
    j->bm = malloc(ns * nv * sizeof *j->bm);
    j->st = calloc(ns, sizeof *j->st), j->errs = calloc(ns, sizeof *j->errs);
    j->has = malloc(nv);
    j->on_pos = malloc(ns * (size_t)(res->ncontacts ? res->ncontacts : 1) * sizeof *j->on_pos);
    j->on_d = malloc(ns * (size_t)(res->ncontacts ? res->ncontacts : 1) * sizeof *j->on_d);
    for (int v = 0; j->has && v < p->nveh; v++) j->has[v] = !isnan(sum->max_body_acc[v]);
    mlpv_status s = j->work && j->xdot && j->bm && j->st && j->errs && j->has && j->on_pos && j->on_d
                        ? MLPV_OK
                        : MLPV_FAIL(err, MLPV_ENOMEM, "simulation summary");
    for (int i = 0; !s && sum->nbody && i < slots; i++) s = mlpv_plant_work_create(p, &j->work[i], err);
    if (s) rows_free(j);
    else *out = j;
    return s;
}

/* Blocks first.. on up to `threads` threads (at most the job's slots). */
static mlpv_status rows_run(rows_job *j, int first, int threads, mlpv_error *err)
{
    j->first = first;
    if (threads < 1) threads = 1;
    if (threads > MLPV_BLOCKS_MAX_THREADS) threads = MLPV_BLOCKS_MAX_THREADS;
    mlpv__blocks b = {.nblocks = j->nblocks, .threads = threads, .slots = j->slots,
                      .make = rows_make, .use = rows_use, .ctx = j};
    int rc = mlpv__blocks_run_from(&b, first);
    mlpv_status s = MLPV_OK;
    if (rc > 0) {
        s = j->st[rc - 1];
        if (err) *err = j->errs[rc - 1];
    } else if (rc < 0) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "simulation summary: cannot start its threads");
    }
    return s;
}

/* The summary's arrays, its maxima started, midspan and its output point (before any row). */
static mlpv_status summary_begin(const mlpv_plant *p, const mlpv_sim_result *res,
                                 mlpv_sim_summary *sum, int *imid_out, mlpv_error *err)
{
    if (!p || !res || !sum) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    memset(sum, 0, sizeof *sum);
    mlpv_status s = MLPV_OK;
    int np = res->npoints, m = res->ncontacts, nt = res->nt, nx = res->nx;
    if (nt < 1 || m != p->ncontacts || nx != p->nx)
        return MLPV_FAIL(err, MLPV_EINVAL, "the result does not belong to this plant");
    int mr = mlpv_plant_road_contacts(p), na = m - mr; /* then the actuators */
    size_t pn = (size_t)(np ? np : 1), mn = (size_t)(m ? m : 1);
    sum->npoints = np, sum->ncontacts = mr, sum->nt = nt;
    sum->nactuators = na;
    sum->max_actuator_force = calloc((size_t)(na ? na : 1), sizeof(double));
    sum->max_w = malloc(pn * sizeof(double)), sum->min_w = malloc(pn * sizeof(double));
    sum->max_W = malloc(mn * sizeof(double)), sum->min_W = malloc(mn * sizeof(double));
    sum->max_dynamic_force = malloc(mn * sizeof(double));
    sum->static_force = malloc(mn * sizeof(double));
    sum->w_mid = malloc((size_t)nt * sizeof(double));
    sum->w_static_mid = malloc((size_t)nt * sizeof(double));
    sum->max_abs_a = malloc(pn * sizeof(double));
    if (!sum->max_w || !sum->min_w || !sum->max_W || !sum->min_W || !sum->max_dynamic_force ||
        !sum->static_force || !sum->w_mid || !sum->w_static_mid || !sum->max_abs_a ||
        !sum->max_actuator_force) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "simulation summary");
        goto done;
    }
    for (int i = 0; i < np; i++)
        sum->max_w[i] = -INFINITY, sum->min_w[i] = INFINITY, sum->max_abs_a[i] = 0;
    sum->i_max_a = -1, sum->max_a_deck = 0, sum->x_max_a_deck = NAN, sum->t_max_a_deck = NAN;
    for (int j = 0; j < mr; j++) {
        sum->max_W[j] = -INFINITY, sum->min_W[j] = INFINITY, sum->max_dynamic_force[j] = 0;
        sum->static_force[j] = p->d[j];
    }
    double L = p->cont->length;
    sum->mid = mlpv_continuum_midspan(p->cont); /* the longest span's middle */
    int imid = -1; /* is midspan an output point? */
    for (int i = 0; i < np; i++)
        if (fabs(res->points[i] - sum->mid) <= 1e-12 * L) imid = i;
    *imid_out = imid;
    s = body_setup(p, sum, err);
done:
    if (s) mlpv_sim_summary_clear(sum);
    return s;
}

/* Once every row's per-row part is in: the maxima over the rows, the DAF, the warnings. */
static void summary_end(const mlpv_plant *p, const mlpv_sim_result *res, mlpv_sim_summary *sum)
{
    int np = res->npoints, m = res->ncontacts, nt = res->nt;
    int mr = sum->ncontacts, na = sum->nactuators;
    sum->t_end = res->t[nt - 1];
    sum->max_w_mid = -INFINITY, sum->max_w_static_mid = -INFINITY;
    for (int k = 0; k < nt; k++) {
        const double *w = res->w + (size_t)k * np, *W = res->W + (size_t)k * m;
        const double *a = res->a + (size_t)k * np;
        for (int i = 0; i < np; i++) {
            if (w[i] > sum->max_w[i]) sum->max_w[i] = w[i];
            if (w[i] < sum->min_w[i]) sum->min_w[i] = w[i];
            double aa = fabs(a[i]);
            if (aa > sum->max_abs_a[i]) sum->max_abs_a[i] = aa;
            if (aa > sum->max_a_deck || sum->i_max_a < 0)
                sum->max_a_deck = aa, sum->i_max_a = i, sum->x_max_a_deck = res->points[i],
                sum->t_max_a_deck = res->t[k];
        }
        for (int j = 0; j < mr; j++) {
            if (W[j] > sum->max_W[j]) sum->max_W[j] = W[j];
            if (W[j] < sum->min_W[j]) sum->min_W[j] = W[j];
            double dyn = fabs(W[j] - p->d[j]);
            if (dyn > sum->max_dynamic_force[j]) sum->max_dynamic_force[j] = dyn;
        }
        for (int q = 0; q < na; q++) /* weightless: W is the actuator's force */
            sum->max_actuator_force[q] = fmax(sum->max_actuator_force[q], fabs(W[mr + q]));
        double wm = sum->w_mid[k], ws = sum->w_static_mid[k];
        if (wm > sum->max_w_mid) sum->max_w_mid = wm, sum->t_max_w_mid = res->t[k];
        if (ws > sum->max_w_static_mid) sum->max_w_static_mid = ws, sum->t_max_static = res->t[k];
    }
    sum->DAF = sum->max_w_static_mid > 0 ? sum->max_w_mid / sum->max_w_static_mid : NAN;
    mlpv_en1991_mode_cutoff(p->cont, &sum->modes);
    for (int v = 0; v < p->nveh; v++)
        sum->rail |= !strcmp(p->veh[v].model, "train");
    find_warnings(p, res, sum);
}

mlpv_status mlpv__summary_open(const mlpv_plant *p, const mlpv_sim_result *res,
                               mlpv_sim_summary *sum, int threads, mlpv__sum_rows **out,
                               mlpv_error *err)
{
    int imid = -1;
    *out = NULL;
    mlpv_status s = summary_begin(p, res, sum, &imid, err);
    if (!s && (s = rows_open(p, res, sum, imid, threads, out, err))) mlpv_sim_summary_clear(sum);
    return s;
}

int mlpv__summary_block_end(const mlpv__sum_rows *j, int block)
{
    int k1 = (block + 1) * SUMMARY_BLOCK_ROWS;
    return k1 < j->res->nt ? k1 : j->res->nt;
}

int mlpv__summary_blocks(const mlpv__sum_rows *j)
{
    return j->nblocks;
}

mlpv_status mlpv__summary_block(mlpv__sum_rows *j, int block, mlpv_error *err)
{
    j->first = 0;
    if (rows_make(j, block, 0)) {
        if (err) *err = j->errs[0];
        return j->st[0];
    }
    rows_use(j, block, 0);
    return MLPV_OK;
}

mlpv_status mlpv__summary_close(mlpv__sum_rows *j, int first, int threads, mlpv_error *err)
{
    if (!j) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    mlpv_status s = rows_run(j, first, threads, err);
    if (!s) summary_end(j->p, j->res, j->sum);
    else mlpv_sim_summary_clear(j->sum);
    rows_free(j);
    return s;
}

void mlpv__summary_discard(mlpv__sum_rows *j)
{
    if (!j) return;
    mlpv_sim_summary_clear(j->sum);
    rows_free(j);
}

mlpv_status mlpv__sim_summarize(const mlpv_plant *p, const mlpv_sim_result *res,
                                mlpv_sim_summary *sum, int threads, mlpv_error *err)
{
    mlpv__sum_rows *j;
    mlpv_status s = mlpv__summary_open(p, res, sum, threads, &j, err);
    return s ? s : mlpv__summary_close(j, 0, threads, err);
}

mlpv_status mlpv_sim_summarize(const mlpv_plant *p, const mlpv_sim_result *res,
                               mlpv_sim_summary *sum, mlpv_error *err)
{
    return mlpv__sim_summarize(p, res, sum, 1, err);
}
