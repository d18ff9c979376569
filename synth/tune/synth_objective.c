/* Objectives and constraints of a tuning problem: frozen norms over the analysis grid
 * (mlpv_analyze on the closed loop) and time-domain terms of the verification crossing
 * (mlpv_simulate on the closed loop). */
#include "synth_impl.h"

#include "defaults.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const OBJ_NAMES[] = {"hinf_max", "h2_mean", "peak", "rms", NULL};

const char *mlpv_objective_name(mlpv_objective o)
{
    return o >= MLPV_OBJ_HINF_MAX && o <= MLPV_OBJ_RMS ? OBJ_NAMES[o] : "?";
}

int mlpv_objective_parse(const char *name)
{
    for (int i = 0; name && OBJ_NAMES[i]; i++)
        if (!strcmp(name, OBJ_NAMES[i])) return i;
    return -1;
}

void mlpv_tune_spec_default(mlpv_tune_spec *s, const mlpv_plant *open)
{
    memset(s, 0, sizeof *s);
    mlpv_controller_init(&s->k);
    double L = open ? open->cont->length : 0;
    s->objective = MLPV_OBJ_HINF_MAX;
    s->ninputs = s->noutputs = 1;
    snprintf(s->inputs[0], sizeof s->inputs[0], "d");
    snprintf(s->outputs[0], sizeof s->outputs[0], "w@%g", open ? mlpv_continuum_midspan(open->cont) : 0);
    s->npos = MLPV_TUNE_GRID_COUNT, s->from = 0, s->to = L;
    s->max_evals = MLPV_TUNE_MAX_EVALS;
    s->seed = MLPV_TUNE_SEED;
    s->threads = 1;
    mlpv_sim_options_default(&s->sim);
}

int mlpv_tune_at_bound(const mlpv_tune_spec *s, int i, double x)
{
    double lo = s->lo[i], hi = s->hi[i], tol = 1e-9 * (hi - lo);
    if (hi == lo) return 2;
    return x <= lo + tol ? -1 : x >= hi - tol ? 1 : 0;
}

const char *mlpv_tune_bound_name(int at)
{
    return at == -1 ? "lower" : at == 1 ? "upper" : at == 2 ? "fixed" : NULL;
}

double mlpv__synth_grid_position(const mlpv_tune_spec *spec, int i)
{
    int n = spec->npos;
    return n > 1 ? spec->from + (spec->to - spec->from) * i / (n - 1) : spec->from;
}

mlpv_status mlpv__synth_channels(const mlpv_plant *open, const mlpv_tune_spec *spec,
                                mlpv_lpv_channels *ch, mlpv_error *err)
{
    const char *in[32], *out[32];
    for (int i = 0; i < spec->ninputs; i++) in[i] = spec->inputs[i];
    for (int i = 0; i < spec->noutputs; i++) out[i] = spec->outputs[i];
    return mlpv_lpv_channels_parse(open, in, spec->ninputs, out, spec->noutputs, ch, err);
}

/* Frozen norms and abscissa of the closed loop over the grid (channels of the open plant:
 * the closed loop keeps its contacts and states at the same indices). */
static mlpv_status frozen_terms(const mlpv_plant *closed, const mlpv_tune_spec *spec,
                                const mlpv_lpv_channels *ch, mlpv_tune_value *val, double *fk,
                                double *wk, mlpv_error *err)
{
    int n = spec->npos;
    double *pos = malloc((size_t)n * sizeof *pos);
    if (!pos) return MLPV_FAIL(err, MLPV_ENOMEM, "grid");
    for (int i = 0; i < n; i++) pos[i] = mlpv__synth_grid_position(spec, i);
    mlpv_analyze_opts o;
    mlpv_analyze_opts_default(&o);
    o.npos = n, o.position = pos;
    o.h2 = spec->objective == MLPV_OBJ_H2_MEAN;
    o.hinf = spec->objective == MLPV_OBJ_HINF_MAX;
    o.lyap = 0;
    o.threads = spec->threads > 0 ? spec->threads : 1;
    mlpv_analysis r;
    memset(&r, 0, sizeof r);
    mlpv_status s = mlpv_analyze(closed, ch, &o, &r, err);
    if (!s) {
        double ab = -INFINITY, hi = 0, h2 = 0;
        for (int k = 0; k < r.npoints; k++) {
            ab = fmax(ab, r.abscissa[k]);
            if (o.hinf) hi = isnan(r.hinf[k]) ? INFINITY : fmax(hi, r.hinf[k]); /* failed: worst */
            if (o.h2) h2 += isnan(r.h2[k]) ? INFINITY : r.h2[k] * r.h2[k];
            if (fk) fk[k] = o.hinf ? r.hinf[k] : o.h2 ? r.h2[k] : NAN;
            if (fk && (isnan(fk[k]) || r.stable[k] != MLPV_STABLE)) fk[k] = INFINITY;
            if (wk) wk[k] = o.hinf ? r.hinf_freq[k] : NAN;
        }
        val->abscissa = ab;
        if (o.hinf) val->objective = hi;
        if (o.h2) val->objective = sqrt(h2 / r.npoints);
        for (int k = 0; k < r.npoints; k++) /* not stable somewhere (analyze.h): no finite norm */
            if (r.stable[k] != MLPV_STABLE) val->objective = INFINITY;
        val->evals_analysis++;
    }
    mlpv_analysis_clear(&r);
    free(pos);
    return s;
}

/* Suspension stroke states of a suspended vehicle (2 for a half car); returns how many. */
static int susp_states(const mlpv_vehicle *v, int q[2])
{
    int n = 0;
    for (int i = 0; i < v->ns && n < 2; i++) {
        const char *s = v->state_name[i];
        if (!strcmp(s, "e") ? !strcmp(v->model, "sprung_mass") : !strcmp(s, "e_s") || !strcmp(s, "e_sf") || !strcmp(s, "e_sr"))
            q[n++] = i;
    }
    return mlpv__synth_vehicle_kind(v) ? n : 0;
}

/* Time-domain terms of the crossing: peak or RMS of the outputs (the largest over the
 * channels), peak actuator force, peak suspension stroke. */
static mlpv_status crossing_terms(const mlpv_plant *open, const mlpv_plant *closed,
                                  const mlpv_controller *k, const mlpv_tune_spec *spec,
                                  const mlpv_lpv_channels *ch, mlpv_tune_value *val, mlpv_error *err)
{
    mlpv_sim_options o = spec->sim;
    double pts[32];
    int np = 0;
    for (int r = 0; r < ch->ny; r++)
        if (ch->out_kind[r] <= MLPV_OUT_A) pts[np++] = ch->out_x[r];
    o.points = pts, o.npoints = np, o.progress = NULL;
    if (o.duration <= 0) o.duration = mlpv_sim_default_duration(open);
    mlpv_sim_result res;
    memset(&res, 0, sizeof res);
    double *f = NULL;
    int na = 0;
    mlpv_status s = mlpv_simulate(closed, &o, &res, err);
    if (s) goto done;
    val->evals_sim++;
    if (k && (s = mlpv_synth_actuator_forces(open, k, closed, &res, &f, &na, err))) goto done;
    double fmx = 0, smx = 0, best = 0;
    for (size_t i = 0; i < (size_t)res.nt * na; i++) fmx = fmax(fmx, fabs(f[i]));
    for (int v = 0; v < open->nveh; v++) {
        int q[2], nq = susp_states(&open->veh[v], q);
        if (!mlpv_controller_vehicle_set(k ? k : &spec->k, open, v, NULL)) continue;
        for (int j = 0; j < nq; j++)
            for (int i = 0; i < res.nt; i++)
                smx = fmax(smx, fabs(res.x[(size_t)i * res.nx + closed->veh_offset[v] + q[j]]));
    }
    int rms = spec->objective == MLPV_OBJ_RMS, ip = 0;
    for (int r = 0; r < ch->ny; r++) {
        double acc = 0;
        int kind = ch->out_kind[r];
        for (int i = 0; i < res.nt; i++) {
            double y;
            if (kind <= MLPV_OUT_A) {
                const double *a = kind == MLPV_OUT_W ? res.w : kind == MLPV_OUT_V ? res.v : res.a;
                y = a[(size_t)i * res.npoints + ip];
            } else if (kind == MLPV_OUT_FORCE) {
                int j = ch->out_index[r];
                y = res.W[(size_t)i * res.ncontacts + j] - (res.contact[(size_t)i * res.ncontacts + j] ? closed->d[j] : 0);
            } else {
                y = res.x[(size_t)i * res.nx + ch->out_index[r]];
            }
            acc = rms ? acc + y * y : fmax(acc, fabs(y));
        }
        if (rms) acc = sqrt(acc / (res.nt ? res.nt : 1));
        best = fmax(best, acc);
        ip += kind <= MLPV_OUT_A;
    }
    if (spec->objective == MLPV_OBJ_PEAK || rms) val->objective = best;
    val->force = fmx, val->stroke = smx;
done:
    free(f);
    mlpv_sim_result_clear(&res);
    return s;
}

/* The caller's frozen objective (mlpv_tune_spec.frozen): hinf_max over its points. */
static mlpv_status caller_frozen(const mlpv_tune_spec *spec, const double *x, mlpv_tune_value *val,
                                 double *fk, double *wk, mlpv_error *err)
{
    if (spec->objective != MLPV_OBJ_HINF_MAX || spec->has_force || spec->has_stroke)
        return MLPV_FAIL(err, MLPV_EINVAL, "a caller's frozen objective is hinf_max without crossing terms");
    double *f = fk ? fk : malloc((size_t)spec->npos * sizeof *f);
    if (!f) return MLPV_FAIL(err, MLPV_ENOMEM, "objective");
    mlpv_status s = spec->frozen(spec->frozen_ctx, x, f, &val->abscissa, err);
    if (!s) {
        val->objective = 0;
        for (int k = 0; k < spec->npos; k++) {
            val->objective = isfinite(f[k]) ? fmax(val->objective, f[k]) : INFINITY;
            if (wk) wk[k] = NAN;
        }
        val->evals_analysis++;
        val->feasible = isfinite(val->objective) && (!spec->has_abscissa || val->abscissa <= spec->abscissa_max);
    }
    if (f != fk) free(f);
    return s;
}

mlpv_status mlpv_tune_evaluate(const mlpv_plant *open, const mlpv_tune_spec *spec, const double *x,
                               mlpv_tune_value *val, mlpv_error *err)
{
    return mlpv__synth_evaluate_points(open, spec, x, val, NULL, NULL, err);
}

mlpv_status mlpv__synth_evaluate_points(const mlpv_plant *open, const mlpv_tune_spec *spec,
                                       const double *x, mlpv_tune_value *val, double *fk,
                                       double *wk, mlpv_error *err)
{
    if (!open || !spec || !val) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    memset(val, 0, sizeof *val);
    val->objective = val->abscissa = val->force = val->stroke = NAN;
    if (spec->npos < 1) return MLPV_FAIL(err, MLPV_EINVAL, "the grid needs at least one position");
    if (spec->frozen) return caller_frozen(spec, x, val, fk, wk, err);
    mlpv_controller *k = NULL;
    mlpv_plant *closed = NULL;
    mlpv_lpv_channels ch;
    memset(&ch, 0, sizeof ch);
    mlpv_status s = MLPV_OK;
    if (x) {
        if (!(k = malloc(sizeof *k))) return MLPV_FAIL(err, MLPV_ENOMEM, "controller");
        *k = spec->k;
        memcpy(k->value, x, (size_t)k->np * sizeof *x);
        if ((s = mlpv_synth_close(open, k, &closed, err))) goto done;
    }
    const mlpv_plant *p = closed ? closed : open;
    if ((s = mlpv__synth_channels(open, spec, &ch, err))) goto done;
    int frozen = spec->objective <= MLPV_OBJ_H2_MEAN || spec->has_abscissa;
    int crossing = spec->objective >= MLPV_OBJ_PEAK || spec->has_force || spec->has_stroke;
    if (frozen && (s = frozen_terms(p, spec, &ch, val, fk, wk, err))) goto done;
    if (crossing && (s = crossing_terms(open, p, k, spec, &ch, val, err))) goto done;
    if (!x) val->force = crossing ? 0 : NAN; /* no actuator */
    val->feasible = isfinite(val->objective);
    if (spec->has_abscissa) val->feasible &= val->abscissa <= spec->abscissa_max;
    if (spec->has_force) val->feasible &= val->force <= spec->force_max;
    if (spec->has_stroke) val->feasible &= val->stroke <= spec->stroke_max;
done:
    mlpv_lpv_channels_clear(&ch);
    mlpv_synth_closed_free(closed);
    free(k);
    return s;
}
