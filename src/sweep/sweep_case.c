/* One case of a sweep: its scenario (the sweep's text with the case's overrides), what its
 * task computes, and the metrics of SPEC "Parametric studies". */
#include "sweep_impl.h"

#include "mlpv/analyze.h"
#include "mlpv/report.h"
#include "mlpv/report_analyze.h"
#include "scenario_case.h"
#include "util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

mlpv_status mlpv__sweep_worker_init(mlpv__sweep_worker *w, const mlpv_sweep *sw, mlpv_error *err)
{
    memset(w, 0, sizeof *w);
    w->sw = sw;
    size_t n = (size_t)(sw->nsets + sw->nvalues + 1), nv = (size_t)(sw->nvalues + 1);
    w->sets = calloc(n, sizeof *w->sets);
    w->setbuf = calloc(nv, sizeof *w->setbuf);
    w->text = calloc(nv, sizeof *w->text);
    w->text_ptr = calloc(nv, sizeof *w->text_ptr);
    w->num = calloc(nv, sizeof *w->num);
    if (!w->sets || !w->setbuf || !w->text || !w->text_ptr || !w->num) {
        mlpv__sweep_worker_clear(w);
        return MLPV_FAIL(err, MLPV_ENOMEM, "sweep worker");
    }
    for (int i = 0; i < sw->nsets; i++) w->sets[i] = sw->sets[i];
    for (int i = 0; i < sw->nvalues; i++)
        w->sets[sw->nsets + i] = w->setbuf[i], w->text_ptr[i] = w->text[i];
    return MLPV_OK;
}

void mlpv__sweep_worker_clear(mlpv__sweep_worker *w)
{
    if (!w) return;
    free(w->sets), free(w->setbuf), free(w->text), free(w->text_ptr), free(w->num);
    mlpv_sim_result_clear(&w->res);
    memset(w, 0, sizeof *w);
}

/* "case 3 (vehicles[0].speed=25, road.seed=17)" */
static void case_label(const mlpv__sweep_worker *w, long k, char *buf, size_t size)
{
    size_t used = (size_t)snprintf(buf, size, "case %ld", k);
    for (int i = 0; i < w->sw->nvalues && used < size; i++)
        used += (size_t)snprintf(buf + used, size - used, "%s%s=%s", i ? ", " : " (",
                                 w->sw->value_names[i], w->text[i]);
    if (w->sw->nvalues && used < size) snprintf(buf + used, size - used, ")");
}

/* The columns of sweep.csv are named by the base scenario's output points: a case must
 * have the same ones (a case that changes bridge.length moves the default L/4, L/2, 3L/4). */
static mlpv_status same_columns(const mlpv_scenario *base, const mlpv_scenario *sc,
                                mlpv_error *e)
{
    if (base->sweep.task == MLPV_SWEEP_ANALYZE) return MLPV_OK;
    int same = sc->npoints == base->npoints;
    for (int i = 0; same && i < sc->npoints; i++) same = sc->points[i] == base->points[i];
    if (same) return MLPV_OK;
    mlpv_status s = MLPV_FAIL(e, MLPV_ESCENARIO,
                              "the output points differ from the scenario's (the columns of "
                              "sweep.csv are named by them): give simulate.points explicitly, "
                              "within every case's span");
    snprintf(e->path, sizeof e->path, "simulate.points");
    return s;
}

mlpv_status mlpv__sweep_case_parse(mlpv__sweep_worker *w, long k, mlpv_scenario **sc,
                                   mlpv_error *err)
{
    const mlpv_sweep *sw = w->sw;
    mlpv_status s = mlpv_sweep_case_values(sw, k, w->text, w->num, err);
    if (s) return s;
    for (int i = 0; i < sw->nvalues; i++)
        snprintf(w->setbuf[i], sizeof w->setbuf[i], "%s=%s", sw->value_names[i], w->text[i]);
    mlpv_error e;
    mlpv_error_clear(&e);
    s = mlpv__scenario_parse_case(sw->text, sw->origin, w->sets, sw->nsets + sw->nvalues, sc, &e);
    if (!s) s = same_columns(sw->base, *sc, &e);
    if (!s) return MLPV_OK;
    mlpv_scenario_free(*sc);
    *sc = NULL;
    /* the case first, then the scenario's own message; a value from the case is not the
     * command line's */
    char what[1024], label[600];
    mlpv_error_format(&e, what, sizeof what);
    char *from = strstr(what, "(from --set)");
    if (from) memmove(from + 11, from + 12, strlen(from + 12) + 1), memcpy(from, "(the sweep)", 11);
    case_label(w, k, label, sizeof label);
    if (err) {
        *err = e;
        err->path[0] = '\0', err->line = 0;
        int n = snprintf(err->message, sizeof err->message, "%s: ", label);
        if (n >= 0 && (size_t)n < sizeof err->message)
            snprintf(err->message + n, sizeof err->message - (size_t)n, "%.*s",
                     (int)(sizeof err->message - (size_t)n - 1), what);
    }
    return s;
}

static double max_of(const double *v, int n)
{
    double m = -INFINITY;
    for (int i = 0; i < n; i++)
        if (v[i] > m) m = v[i];
    return n ? m : NAN;
}

static double min_of(const double *v, int n)
{
    double m = INFINITY;
    for (int i = 0; i < n; i++)
        if (v[i] < m) m = v[i];
    return n ? m : NAN;
}

/* The simulate metrics, from exactly what `mlpv simulate` writes in simulate.json (and
 * max |a| from its simulate.csv columns). */
static mlpv_status run_simulate(mlpv__sweep_worker *w, const mlpv_scenario *sc, const char *dir,
                                mlpv_error *err)
{
    mlpv_sim_result *r = &w->res;
    mlpv_sim_summary sum;
    memset(&sum, 0, sizeof sum);
    mlpv_sim_options opt = sc->sim;
    opt.progress = NULL;
    mlpv_status s = mlpv_simulate_into(sc->plant, &opt, r, err);
    if (!s) s = mlpv_sim_summarize(sc->plant, r, &sum, err);
    if (s) goto done;
    int np = r->npoints, m = sum.ncontacts, q = 0; /* the road contacts: no actuator */
    for (int i = 0; i < np; i++) w->metrics[q++] = sum.max_w[i];
    for (int i = 0; i < np; i++) w->metrics[q++] = sum.min_w[i];
    for (int i = 0; i < np; i++) {
        double a = 0;
        for (int t = 0; t < r->nt; t++) a = fmax(a, fabs(r->a[(size_t)t * np + i]));
        w->metrics[q++] = a;
    }
    w->metrics[q++] = sum.DAF;
    w->metrics[q++] = max_of(sum.max_dynamic_force, m);
    w->metrics[q++] = min_of(sum.min_W, m);
    w->metrics[q++] = (double)r->stats.liftoffs;
    w->metrics[q++] = max_of(sum.max_W, m);
    if (dir && ((s = mlpv_report_simulate_csv(dir, sc->plant, r, &sum, err)) ||
                (s = mlpv_report_simulate_json(dir, sc->name, sc->plant, r, &sum, err))))
        s = MLPV_EIO;
done:
    mlpv_sim_summary_clear(&sum);
    return s;
}

/* The analyze metrics over the scenario's grid, on this worker's thread. */
static mlpv_status run_analyze(mlpv__sweep_worker *w, const mlpv_scenario *sc, const char *dir,
                               mlpv_error *err)
{
    const mlpv_scenario_analyze *a = &sc->analyze;
    mlpv_lpv_channels ch;
    mlpv_analysis r;
    memset(&ch, 0, sizeof ch);
    memset(&r, 0, sizeof r);
    const char *in[MLPV_MAX_CHANNELS], *out[MLPV_MAX_CHANNELS];
    for (int i = 0; i < a->ninputs; i++) in[i] = a->inputs[i];
    for (int i = 0; i < a->noutputs; i++) out[i] = a->outputs[i];
    double *pos = malloc((size_t)a->count * sizeof *pos);
    if (!pos) return MLPV_FAIL(err, MLPV_ENOMEM, "%d grid points", a->count);
    for (int i = 0; i < a->count; i++) /* as mlpv analyze: both ends exact */
        pos[i] = a->count == 1 ? a->from
                 : i == a->count - 1 ? a->to
                                     : a->from + (a->to - a->from) * i / (double)(a->count - 1);
    mlpv_status s = mlpv_lpv_channels_parse(sc->plant, in, a->ninputs, out, a->noutputs, &ch, err);
    if (s) goto done;
    mlpv_analyze_opts o;
    mlpv_analyze_opts_default(&o);
    o.npos = a->count, o.position = pos, o.nspeeds = a->nspeeds, o.speeds = a->speeds;
    o.eig = 1, o.h2 = a->h2, o.hinf = a->hinf, o.lyap = a->lyap, o.threads = 1;
    if ((s = mlpv_analyze(sc->plant, &ch, &o, &r, err))) goto done;
    int n = r.npoints, stable = 0;
    for (int k = 0; k < n; k++) stable += r.stable[k] == MLPV_STABLE; /* analyze.h's verdict */
    w->metrics[0] = max_of(r.abscissa, n);
    w->metrics[1] = min_of(r.min_damping, n);
    w->metrics[2] = a->h2 ? max_of(r.h2, n) : NAN;
    w->metrics[3] = a->hinf ? max_of(r.hinf, n) : NAN;
    w->metrics[4] = stable;
    if (dir && (s = mlpv_report_analyze_csv(dir, &r, err))) s = MLPV_EIO;
done:
    free(pos);
    mlpv_analysis_clear(&r);
    mlpv_lpv_channels_clear(&ch);
    return s;
}

mlpv_status mlpv__sweep_case_run(mlpv__sweep_worker *w, long k, const char *keep_dir,
                                 mlpv_error *err)
{
    const mlpv_sweep *sw = w->sw;
    double t0 = mlpv__now();
    mlpv_scenario *sc = NULL;
    mlpv_error e;
    mlpv_error_clear(&e);
    for (int i = 0; i < sw->nmetrics; i++) w->metrics[i] = NAN;
    w->ok = 0, w->message[0] = '\0';
    char dir[1200], *dirp = NULL;
    if (keep_dir) {
        if (snprintf(dir, sizeof dir, "%s/case_%07ld", keep_dir, k) >= (int)sizeof dir)
            return MLPV_FAIL(err, MLPV_EIO, "%s: the folder name is too long", keep_dir);
        dirp = dir;
    }
    mlpv_status s = mlpv__sweep_case_parse(w, k, &sc, &e);
    if (!s && dirp) s = mlpv_report_mkdir(dirp, &e) ? MLPV_EIO : MLPV_OK;
    if (!s)
        s = sw->base->sweep.task == MLPV_SWEEP_ANALYZE ? run_analyze(w, sc, dirp, &e)
                                                       : run_simulate(w, sc, dirp, &e);
    mlpv_scenario_free(sc);
    w->seconds = mlpv__now() - t0;
    if (s == MLPV_ENOMEM || s == MLPV_EIO) { /* the machine's fault, not the case's: stop */
        if (err) *err = e;
        return s;
    }
    w->ok = s == MLPV_OK;
    if (!w->ok) {
        mlpv_error_format(&e, w->message, sizeof w->message);
        for (int i = 0; i < sw->nmetrics; i++) w->metrics[i] = NAN;
    }
    return MLPV_OK;
}

void mlpv__sweep_worker_row(const mlpv__sweep_worker *w, long k, mlpv_sweep_row *row)
{
    row->index = k;
    row->ok = w->ok;
    row->message = w->message;
    row->nvalues = w->sw->nvalues;
    row->value_text = w->text_ptr;
    row->value = w->num;
    row->nmetrics = w->sw->nmetrics;
    row->metrics = w->metrics;
    row->seconds = w->seconds;
    row->queued = 0;
}

void mlpv__sweep_worker_copy(mlpv__sweep_worker *dst, const mlpv__sweep_worker *src)
{
    int nv = src->sw->nvalues, nm = src->sw->nmetrics;
    memcpy(dst->text, src->text, (size_t)nv * sizeof *src->text);
    memcpy(dst->num, src->num, (size_t)nv * sizeof *src->num);
    memcpy(dst->metrics, src->metrics, (size_t)nm * sizeof *src->metrics);
    memcpy(dst->message, src->message, sizeof dst->message);
    dst->ok = src->ok, dst->seconds = src->seconds;
}
