/* Results of a tuning: tune.json, tuned.json (the scenario with the controller section),
 * and the verification crossing (verify.csv, verify.json, verify.gp/png). */
#include "synth_impl.h"

#include "mlpv/plot.h"
#include "mlpv/report.h"
#include "afile.h"

#include "gpbuf.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Numbers as JSON; a non-finite one as the string "inf" / "-inf" / "nan" (SPEC: never a
 * number). */
static cJSON *num(double v)
{
    if (isfinite(v)) return cJSON_CreateNumber(v);
    return cJSON_CreateString(isnan(v) ? "nan" : v > 0 ? "inf" : "-inf");
}

static void add_num(cJSON *o, const char *key, double v)
{
    cJSON_AddItemToObject(o, key, num(v));
}

static double reduction(double passive, double tuned)
{
    return passive > 0 && isfinite(passive) && isfinite(tuned) ? 1 - tuned / passive : NAN;
}

static cJSON *pair(double passive, double tuned, double limit)
{
    cJSON *o = cJSON_CreateObject();
    if (!isnan(limit)) add_num(o, "limit", limit);
    add_num(o, "passive", passive);
    add_num(o, "tuned", tuned);
    return o;
}

static mlpv_status write_json(const char *dir, const char *name, cJSON *root, mlpv_error *err)
{
    char *text = root ? cJSON_Print(root) : NULL;
    mlpv_status s = text ? mlpv_report_write_text(dir, name, text, err)
                         : MLPV_FAIL(err, MLPV_ENOMEM, "%s", name);
    if (text) {
        cJSON_free(text);
    }
    cJSON_Delete(root);
    return s;
}

mlpv_status mlpv_tune_write_json(const char *dir, const char *name, const mlpv_tune_spec *spec,
                                 const mlpv_tune_result *r, mlpv_error *err)
{
    const mlpv_controller *k = &r->k;
    cJSON *root = cJSON_CreateObject();
    if (name) cJSON_AddStringToObject(root, "name", name);
    if (spec->note[0]) cJSON_AddStringToObject(root, "note", spec->note);
    cJSON *p = cJSON_AddObjectToObject(root, "parameters");
    cJSON *b = cJSON_AddObjectToObject(root, "bounds");
    for (int i = 0; i < k->np; i++) {
        cJSON_AddNumberToObject(p, k->name[i], k->value[i]);
        double lh[2] = {spec->lo[i], spec->hi[i]};
        cJSON_AddItemToObject(b, k->name[i], cJSON_CreateDoubleArray(lh, 2));
    }
    if (k->nknots) {
        mlpv_schedule *s = malloc(sizeof *s);
        if (!s) {
            cJSON_Delete(root);
            return MLPV_FAIL(err, MLPV_ENOMEM, "tune.json");
        }
        mlpv_schedule_from_controller(k, s);
        cJSON *sc = cJSON_AddObjectToObject(root, "schedule");
        cJSON_AddItemToObject(sc, "knots", cJSON_CreateDoubleArray(s->knots, s->nknots));
        cJSON *nm = cJSON_AddArrayToObject(sc, "names"), *vals = cJSON_AddArrayToObject(sc, "values");
        for (int g = 0; g < s->ngain; g++) cJSON_AddItemToArray(nm, cJSON_CreateString(s->gain[g]));
        for (int j = 0; j < s->nknots; j++)
            cJSON_AddItemToArray(vals, cJSON_CreateDoubleArray(s->values + (size_t)j * s->ngain, s->ngain));
        free(s);
    }
    cJSON *ob = cJSON_AddObjectToObject(root, "objective");
    cJSON_AddStringToObject(ob, "type", mlpv_objective_name(spec->objective));
    cJSON *in = cJSON_AddArrayToObject(ob, "inputs"), *out = cJSON_AddArrayToObject(ob, "outputs");
    for (int i = 0; i < spec->ninputs; i++) cJSON_AddItemToArray(in, cJSON_CreateString(spec->inputs[i]));
    for (int i = 0; i < spec->noutputs; i++) cJSON_AddItemToArray(out, cJSON_CreateString(spec->outputs[i]));
    add_num(ob, "passive", r->passive.objective);
    add_num(ob, "tuned", r->tuned.objective);
    add_num(ob, "reduction", reduction(r->passive.objective, r->tuned.objective));
    cJSON *g = cJSON_AddObjectToObject(root, "grid");
    cJSON_AddNumberToObject(g, "from", spec->from);
    cJSON_AddNumberToObject(g, "to", spec->to);
    cJSON_AddNumberToObject(g, "count", spec->npos);
    cJSON *cs = cJSON_AddObjectToObject(root, "constraints");
    if (spec->has_abscissa)
        cJSON_AddItemToObject(cs, "abscissa_max", pair(r->passive.abscissa, r->tuned.abscissa, spec->abscissa_max));
    if (spec->has_force) cJSON_AddItemToObject(cs, "force_max", pair(r->passive.force, r->tuned.force, spec->force_max));
    if (spec->has_stroke)
        cJSON_AddItemToObject(cs, "stroke_max", pair(r->passive.stroke, r->tuned.stroke, spec->stroke_max));
    cJSON *ab = cJSON_AddObjectToObject(root, "at_bound"); /* the parameters that ended on a bound */
    for (int i = 0; i < k->np; i++) {
        const char *w = mlpv_tune_bound_name(mlpv_tune_at_bound(spec, i, k->value[i]));
        if (w) cJSON_AddStringToObject(ab, k->name[i], w);
    }
    cJSON_AddBoolToObject(root, "start_unstable", r->start_unstable);
    cJSON_AddBoolToObject(root, "stable", r->stable);
    cJSON_AddBoolToObject(root, "feasible", r->tuned.feasible);
    cJSON_AddItemToObject(root, "abscissa", pair(r->passive.abscissa, r->tuned.abscissa, NAN));
    cJSON_AddStringToObject(root, "algorithm", r->algorithm);
    cJSON_AddNumberToObject(root, "evaluations", r->evals);
    cJSON_AddNumberToObject(root, "analytic_gradients", r->gradients);
    cJSON_AddNumberToObject(root, "nlopt_result", r->nlopt_result);
    cJSON_AddStringToObject(root, "nlopt_result_name", nlopt_result_to_string((nlopt_result)r->nlopt_result));
    add_num(root, "seconds", r->seconds);
    add_num(root, "seconds_to_best", r->seconds_to_best);
    cJSON_AddNumberToObject(root, "seed", (double)spec->seed);
    if (r->note[0]) cJSON_AddStringToObject(root, "optimizer_note", r->note);
    return write_json(dir, "tune.json", root, err);
}

/* ---- verification -------------------------------------------------------------------- */

void mlpv_tune_verification_clear(mlpv_tune_verification *v)
{
    if (!v) return;
    mlpv_sim_result_clear(&v->passive);
    mlpv_sim_result_clear(&v->tuned);
    free(v->force);
    memset(v, 0, sizeof *v);
}

mlpv_status mlpv_tune_verify(const mlpv_plant *open, const mlpv_controller *k, const mlpv_sim_options *sim,
                             mlpv_tune_verification *v, mlpv_error *err)
{
    memset(v, 0, sizeof *v);
    mlpv_sim_options o = *sim;
    if (o.duration <= 0) o.duration = mlpv_sim_default_duration(open); /* the same rows for both */
    mlpv_plant *closed = NULL;
    mlpv_status s;
    if ((s = mlpv_simulate(open, &o, &v->passive, err)) || (s = mlpv_synth_close(open, k, &closed, err)) ||
        (s = mlpv_simulate(closed, &o, &v->tuned, err)) ||
        (s = mlpv_synth_actuator_forces(open, k, closed, &v->tuned, &v->force, &v->nact, err)))
        goto done;
    if (v->passive.nt != v->tuned.nt) s = MLPV_FAIL(err, MLPV_ENUMERIC, "the two crossings have different rows");
    v->ncontacts = open->ncontacts;
    for (int j = 0; j < open->ncontacts && j < MLPV_MAX_VERIFY; j++) v->d[j] = open->d[j];
done:
    mlpv_synth_closed_free(closed);
    if (s) mlpv_tune_verification_clear(v);
    return s;
}

static double peak_abs(const double *a, int nt, int stride, int col, double off)
{
    double m = 0;
    for (int i = 0; i < nt; i++) m = fmax(m, fabs(a[(size_t)i * stride + col] - off));
    return m;
}

mlpv_status mlpv_tune_write_verify(const char *dir, const mlpv_tune_verification *v, mlpv_error *err)
{
    const mlpv_sim_result *a = &v->passive, *b = &v->tuned;
    int np = a->npoints, m = v->ncontacts < MLPV_MAX_VERIFY ? v->ncontacts : MLPV_MAX_VERIFY;
    mlpv__afile f;
    mlpv_status s = mlpv__afile_open(&f, dir, "verify.csv", err);
    if (s) return s;
    char lab[64];
    fprintf(f.f, "t");
    for (int i = 0; i < np; i++) {
        mlpv__report_point_label(lab, sizeof lab, "w", a->points[i]);
        fprintf(f.f, ",%s:passive,%s:tuned", lab, lab);
    }
    for (int j = 0; j < m; j++) fprintf(f.f, ",W%d:passive,W%d:tuned", j + 1, j + 1);
    for (int u = 0; u < v->nact; u++) fprintf(f.f, ",u%d:tuned", u + 1);
    fprintf(f.f, "\n");
    for (int r = 0; r < a->nt; r++) {
        fprintf(f.f, "%.10g", a->t[r]);
        for (int i = 0; i < np; i++)
            fprintf(f.f, ",%.10g,%.10g", a->w[(size_t)r * np + i], b->w[(size_t)r * np + i]);
        for (int j = 0; j < m; j++)
            fprintf(f.f, ",%.10g,%.10g", a->W[(size_t)r * a->ncontacts + j], b->W[(size_t)r * b->ncontacts + j]);
        for (int u = 0; u < v->nact; u++) fprintf(f.f, ",%.10g", v->force[(size_t)r * v->nact + u]);
        fprintf(f.f, "\n");
    }
    if ((s = mlpv__afile_commit(&f, err))) return s;
    cJSON *root = cJSON_CreateObject(), *pw = cJSON_AddObjectToObject(root, "peak_w");
    for (int i = 0; i < np; i++) {
        double pa = peak_abs(a->w, a->nt, np, i, 0), pb = peak_abs(b->w, b->nt, np, i, 0);
        mlpv__report_point_label(lab, sizeof lab, "w", a->points[i]);
        cJSON *o = pair(pa, pb, NAN);
        add_num(o, "reduction", reduction(pa, pb));
        cJSON_AddItemToObject(pw, lab, o);
    }
    cJSON *pf = cJSON_AddObjectToObject(root, "peak_dynamic_force");
    double ma = 0, mb = 0;
    for (int j = 0; j < m; j++) {
        double pa = peak_abs(a->W, a->nt, a->ncontacts, j, v->d[j]);
        double pb = peak_abs(b->W, b->nt, b->ncontacts, j, v->d[j]);
        ma = fmax(ma, pa), mb = fmax(mb, pb);
        snprintf(lab, sizeof lab, "W%d", j + 1);
        cJSON *o = pair(pa, pb, NAN);
        add_num(o, "reduction", reduction(pa, pb));
        cJSON_AddItemToObject(pf, lab, o);
    }
    cJSON *mx = pair(ma, mb, NAN);
    add_num(mx, "reduction", reduction(ma, mb));
    cJSON_AddItemToObject(root, "max_dynamic_force", mx);
    cJSON *pu = cJSON_AddObjectToObject(root, "peak_actuator_force");
    for (int u = 0; u < v->nact; u++) {
        snprintf(lab, sizeof lab, "u%d", u + 1);
        add_num(pu, lab, peak_abs(v->force, b->nt, v->nact, u, 0));
    }
    return write_json(dir, "verify.json", root, err);
}

/* verify.gp: deflection at the output points (passive dashed, tuned solid) above, the
 * dynamic force of the first and last contact below. */
mlpv_status mlpv_tune_plot_verify(const char *dir, const char *title, const mlpv_tune_verification *v,
                                  int run, mlpv_error *err)
{
    const mlpv_sim_result *a = &v->passive;
    int np = a->npoints, m = v->ncontacts < MLPV_MAX_VERIFY ? v->ncontacts : MLPV_MAX_VERIFY;
    char lab[64], leg[96];
    mlpv_gpbuf b = {0};
    mlpv__gp(&b, "# Drawn by mlpv tune: passive (dashed) against tuned (solid).\n"
                "# Reads verify.csv; restyle and rerun with: gnuplot verify.gp\n");
    mlpv__gp_preamble(&b, "verify.png", 1000, 800);
    mlpv__gp(&b, "set multiplot layout 2,1 title ");
    mlpv__gp_string2(&b, title ? title : "tune", ": passive vs tuned");
    mlpv__gp(&b, "\nset grid\nset key outside right top\nset lmargin 12\nset rmargin 24\n"
                "set ylabel \"deflection (mm, down +)\"\nset format x \"\"\nplot ");
    for (int i = 0; i < np; i++) {
        mlpv__report_point_label(lab, sizeof lab, "w", a->points[i]);
        const char *kind[2] = {"passive", "tuned"}, *style[2] = {"dt 2", "lw 1.5"};
        for (int t = 0; t < 2; t++) {
            mlpv__gp(&b, "%s\"verify.csv\" using 1:(1000*column(%d)) with lines %s lc %d title ",
                    i || t ? ", \\\n     " : "", 2 + 2 * i + t, style[t], i + 1);
            snprintf(leg, sizeof leg, "%s %s", lab, kind[t]);
            mlpv__gp_string(&b, leg);
        }
    }
    int c0 = 2 + 2 * np, jl = m - 1;
    if (m > 0) {
        mlpv__gp(&b, "\nset format x \"%%g\"\nset xlabel \"t (s)\"\n"
                    "set ylabel \"dynamic contact force (kN)\"\nplot ");
        int js[2] = {0, jl};
        for (int q = 0; q < 2; q++)
            for (int t = 0; t < 2; t++) {
                int j = js[q];
                mlpv__gp(&b, "%s\"verify.csv\" using 1:((column(%d)-%.10g)/1000) with lines %s lc %d title ",
                        q || t ? ", \\\n     " : "", c0 + 2 * j + t, v->d[j], t ? "lw 1.2" : "dt 2", q + 1);
                snprintf(leg, sizeof leg, "W%d %s", j + 1, t ? "tuned" : "passive");
                mlpv__gp_string(&b, leg);
            }
    }
    mlpv__gp(&b, "\nunset multiplot\n");
    mlpv_status s = b.bad ? MLPV_FAIL(err, MLPV_ENOMEM, "verify.gp")
                          : mlpv_plot_script(dir, "verify.gp", b.s, "verify.png", run, err);
    free(b.s);
    return s;
}
