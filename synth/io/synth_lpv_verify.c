/* verify.csv, verify.json and verify.png of a full-order LPV synthesis (mlpv/synth_lpv.h):
 * the crossing open loop, with the LPV controller and with the tuned fixed-structure law. */
#include "mlpv/synth_lpv.h"

#include "synth_impl.h"

#include "mlpv/plot.h"
#include "mlpv/report.h"
#include "afile.h"
#include "gpbuf.h"
#include "json_out.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const RUN[3] = {"open", "lpv", "tuned"};

void mlpv_lpv_verification_clear(mlpv_lpv_verification *v)
{
    if (!v) return;
    free(v->t);
    for (int r = 0; r < 3; r++) free(v->z[r]), free(v->u[r]);
    memset(v, 0, sizeof *v);
}

static double peak(const double *x, int nt, int ld, int col)
{
    if (!x) return NAN;
    double p = 0;
    for (int t = 0; t < nt; t++) p = fmax(p, fabs(x[(size_t)t * ld + col]));
    return p;
}

double mlpv_lpv_verification_peak(const mlpv_lpv_verification *v, int r, int i)
{
    if (!v || r < 0 || r > 2 || i < 0 || i >= v->nz) return NAN;
    return peak(v->z[r], v->nt, v->nz, i);
}

static mlpv_status write_csv(const char *dir, const mlpv_lpv_verification *v, mlpv_error *err)
{
    mlpv__afile f;
    mlpv_status s = mlpv__afile_open(&f, dir, "verify.csv", err);
    if (s) return s;
    fprintf(f.f, "t");
    for (int i = 0; i < v->nz; i++)
        for (int r = 0; r < 3; r++)
            if (v->z[r]) fprintf(f.f, ",%s:%s", v->zname[i], RUN[r]);
    for (int a = 0; v->u[1] && a < v->nu; a++) fprintf(f.f, ",u%d:lpv", a + 1);
    if (v->u[2]) fprintf(f.f, ",u:tuned");
    fprintf(f.f, "\n");
    for (int t = 0; t < v->nt; t++) {
        fprintf(f.f, "%.10g", v->t[t]);
        for (int i = 0; i < v->nz; i++)
            for (int r = 0; r < 3; r++)
                if (v->z[r]) fprintf(f.f, ",%.10g", v->z[r][(size_t)t * v->nz + i]);
        for (int a = 0; v->u[1] && a < v->nu; a++) fprintf(f.f, ",%.10g", v->u[1][(size_t)t * v->nu + a]);
        if (v->u[2]) fprintf(f.f, ",%.10g", v->u[2][t]);
        fprintf(f.f, "\n");
    }
    return mlpv__afile_commit(&f, err);
}

cJSON *mlpv__lpv_verification_json(const mlpv_lpv_verification *v)
{
    cJSON *root = cJSON_CreateObject(), *pk = cJSON_AddObjectToObject(root, "peaks");
    for (int i = 0; i < v->nz; i++) {
        cJSON *o = cJSON_AddObjectToObject(pk, v->zname[i]);
        double p[3];
        for (int r = 0; r < 3; r++) {
            p[r] = mlpv_lpv_verification_peak(v, r, i);
            mlpv__json_add(o, RUN[r], mlpv__json_num(p[r]));
        }
        mlpv__json_add(o, "reduction_lpv", mlpv__json_num(p[0] > 0 ? 1 - p[1] / p[0] : NAN));
        mlpv__json_add(o, "reduction_tuned", mlpv__json_num(p[0] > 0 ? 1 - p[2] / p[0] : NAN));
    }
    cJSON *pu = cJSON_AddObjectToObject(root, "peak_control_force");
    for (int a = 0; a < v->nu; a++) {
        char lab[32];
        snprintf(lab, sizeof lab, "u%d:lpv", a + 1);
        mlpv__json_add(pu, lab, mlpv__json_num(peak(v->u[1], v->nt, v->nu, a)));
    }
    mlpv__json_add(pu, "u:tuned", mlpv__json_num(peak(v->u[2], v->nt, 1, 0)));
    cJSON *fz = cJSON_AddObjectToObject(root, "full_order_frozen");
    mlpv__json_add(fz, "hinf_max", mlpv__json_num(v->full_hinf_max));
    mlpv__json_add(fz, "abscissa_max", mlpv__json_num(v->full_abscissa_max));
    cJSON_AddBoolToObject(fz, "stable", v->full_stable);
    mlpv__json_add(root, "gamma", mlpv__json_num(v->gamma));
    mlpv__json_add(root, "gamma_opt", mlpv__json_num(v->gamma_opt));
    cJSON *tu = cJSON_AddObjectToObject(root, "tuned");
    cJSON_AddStringToObject(tu, "controller", v->tuned_what);
    if (v->tuned_law[0]) {
        cJSON_AddStringToObject(tu, "law", v->tuned_law);
        cJSON_AddStringToObject(tu, "parameter", v->tuned_param);
        cJSON *b = cJSON_AddArrayToObject(tu, "bounds");
        for (int i = 0; b && i < 2; i++) cJSON_AddItemToArray(b, mlpv__json_num(v->tuned_bounds[i]));
        cJSON_AddStringToObject(tu, "algorithm", v->tuned_algorithm);
        cJSON_AddNumberToObject(tu, "evaluations", v->tuned_evals);
        mlpv__json_add(tu, "open_loop_hinf_max", mlpv__json_num(v->tuned_open_hinf_max));
    }
    mlpv__json_add(tu, "gain", mlpv__json_num(v->tuned_gain));
    mlpv__json_add(tu, "frozen_hinf_max", mlpv__json_num(v->tuned_hinf_max));
    mlpv__json_add(tu, "constant_p_bound", mlpv__json_num(v->tuned_bound));
    mlpv__json_add(tu, "gap_to_gamma", mlpv__json_num(v->tuned_hinf_max - v->gamma));
    return root;
}

static mlpv_status write_json(const char *dir, const mlpv_lpv_verification *v, mlpv_error *err)
{
    cJSON *root = mlpv__lpv_verification_json(v);
    char *text = root ? cJSON_Print(root) : NULL;
    mlpv_status s = text ? mlpv_report_write_text(dir, "verify.json", text, err)
                         : MLPV_FAIL(err, MLPV_ENOMEM, "verify.json");
    cJSON_free(text);
    cJSON_Delete(root);
    return s;
}

/* Above: each performance output, open (dashed), LPV (solid), tuned (dotted); below: the
 * control forces. Columns as write_csv lays them out. */
static mlpv_status plot(const char *dir, const char *title, const mlpv_lpv_verification *v, int run,
                        mlpv_error *err)
{
    mlpv_gpbuf b = {0};
    char leg[96];
    mlpv__gp(&b, "# Drawn by mlpv synthesize: open loop (dashed), LPV controller (solid), tuned\n"
                "# fixed-structure law (dotted). Reads verify.csv; rerun with: gnuplot verify.gp\n");
    mlpv__gp_preamble(&b, "verify.png", 1000, 800);
    mlpv__gp(&b, "set multiplot layout 2,1 title ");
    mlpv__gp_string2(&b, title ? title : "synthesize", ": open loop, LPV and tuned controllers");
    mlpv__gp(&b, "\nset grid\nset key outside right top\nset lmargin 12\nset rmargin 28\n"
                "set ylabel \"performance output (mm; a: m/s^2)\"\nset format x \"\"\nplot ");
    int col = 2, nrun = 0, first = 1;
    for (int r = 0; r < 3; r++) nrun += v->z[r] != NULL;
    const char *style[3] = {"dt 2", "lw 1.5", "dt 3 lw 1.5"};
    for (int i = 0; i < v->nz; i++)
        for (int r = 0; r < 3; r++) {
            if (!v->z[r]) continue;
            double sc = v->zname[i][0] == 'a' ? 1 : 1000;
            mlpv__gp(&b, "%s\"verify.csv\" using 1:(%g*column(%d)) with lines %s lc %d title ", first ? "" : ", \\\n     ",
                     sc, col++, style[r], i + 1);
            first = 0;
            snprintf(leg, sizeof leg, "%s %s", v->zname[i], RUN[r]);
            mlpv__gp_string(&b, leg);
        }
    (void)nrun;
    mlpv__gp(&b, "\nset format x \"%%g\"\nset xlabel \"t (s)\"\nset ylabel \"control force (kN, down +)\"\nplot ");
    first = 1;
    for (int a = 0; v->u[1] && a < v->nu; a++, first = 0) {
        mlpv__gp(&b, "%s\"verify.csv\" using 1:(column(%d)/1000) with lines lw 1.5 lc %d title ",
                 first ? "" : ", \\\n     ", col++, a + 1);
        snprintf(leg, sizeof leg, "u%d lpv", a + 1);
        mlpv__gp_string(&b, leg);
    }
    if (v->u[2]) {
        mlpv__gp(&b, "%s\"verify.csv\" using 1:(column(%d)/1000) with lines dt 3 lw 1.5 lc 7 title ",
                 first ? "" : ", \\\n     ", col++);
        mlpv__gp_string(&b, "u tuned");
    }
    mlpv__gp(&b, "\nunset multiplot\n");
    mlpv_status s = b.bad ? MLPV_FAIL(err, MLPV_ENOMEM, "verify.gp")
                          : mlpv_plot_script(dir, "verify.gp", b.s, "verify.png", run, err);
    free(b.s);
    return s;
}

mlpv_status mlpv_lpv_write_verify(const char *dir, const char *title, const mlpv_lpv_verification *v,
                                  int run_plot, mlpv_error *err)
{
    if (!dir || !v || !v->t || !v->z[0]) return MLPV_FAIL(err, MLPV_EINVAL, "no verification crossing");
    mlpv_status s;
    if ((s = write_csv(dir, v, err)) || (s = write_json(dir, v, err))) return s;
    return plot(dir, title, v, run_plot, err);
}
