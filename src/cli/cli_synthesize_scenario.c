/* mlpv synthesize SCENARIO [-o DIR]: the scenario's synthesize section names the bridge's
 * generalized plant (mlpv/synthesize.h); the synthesis, the frozen check on the full plant,
 * the tuned comparison and the crossings are one library call; this file writes
 * synthesize.json and controller.json/.mat/.h with the library's writers (as the file
 * source does, cli_synthesize.c) and verify.csv/.json/.png, all staged into DIR together. */
#include "cli.h"
#include "cli_synthesize.h"

#include "mlpv/lpvctrl.h"
#include "mlpv/lpvsyn_report.h"
#include "mlpv/synthesize.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const FILES[] = {"synthesize.json", "controller.json", "controller.mat", "controller.h",
                                    "verify.csv",      "verify.json",     "verify.gp",      "verify.png",
                                    NULL};

static mlpv_status write_all(const char *w, const mlpv_scenario *sc, const mlpv_synthesize_run *r, int plot,
                             const char *prefix, mlpv_error *err)
{
    mlpv_lpvsyn_options o;
    mlpv_lpvsyn_options_default(&o);
    o.basis = r->spec.basis, o.knots = r->spec.knots, o.backoff = r->spec.backoff;
    int of = r->spec.method == MLPV_SYN_OUTPUT_FEEDBACK;
    mlpv_lpvsyn_report rep = {sc->path[0] ? sc->path : sc->name, &r->sys, &o, of ? NULL : &r->sf, of ? &r->of : NULL};
    mlpv_status s = mlpv_lpvsyn_write_json_compared(w, &rep, of ? &r->verify : NULL, err);
    mlpv_cert_status cs = of ? r->of.status : r->sf.status;
    if (!s && cs == MLPV_CERT_CERTIFIED) {
        mlpv_lpvctrl c;
        memset(&c, 0, sizeof c);
        s = of ? mlpv_lpvctrl_from_of(&r->sys, &r->of, &c, err) : mlpv_lpvctrl_from_sf(&r->sys, &r->sf, &c, err);
        if (!s) s = mlpv_lpvctrl_write_json(w, sc->name, &c, err);
        if (!s) s = mlpv_lpvctrl_write_mat(w, sc->name, &c, err);
        if (!s) s = mlpv_lpvctrl_write_header_as(w, "controller.h", sc->name, &c, prefix, err);
        mlpv_lpvctrl_clear(&c);
    }
    if (!s && r->verify.t) s = mlpv_lpv_write_verify(w, sc->name, &r->verify, plot, err);
    return s;
}

static void print_summary(const mlpv_scenario *sc, const mlpv_synthesize_run *r, const char *dir)
{
    const mlpv_lpv_verification *v = &r->verify;
    int of = r->spec.method == MLPV_SYN_OUTPUT_FEEDBACK;
    printf("%s: %s synthesis on %d states (%d of %d modes), %d positions of vehicle 1, rate [%g, %g] m/s\n",
           sc->name, of ? "output-feedback" : "state-feedback", r->sys.nx,
           r->spec.modes > 0 ? r->spec.modes : sc->plant->cont->nmodes, sc->plant->cont->nmodes, r->sys.npoints,
           r->spec.rate[0], r->spec.rate[1]);
    printf("  %s\n", of ? r->of.message : r->sf.message);
    printf("  gamma_opt %.6g, certified gamma %.6g\n", v->gamma_opt, v->gamma);
    if (of && isfinite(v->full_abscissa_max))
        printf("  full-order plant, frozen: %s, worst H-infinity %.6g, worst abscissa %.4g 1/s\n",
               v->full_stable ? "stable" : "NOT stable", v->full_hinf_max, v->full_abscissa_max);
    if (isfinite(v->tuned_gain))
        printf("  tuned %s: %s %.6g, worst frozen H-infinity %.6g (gap to gamma %+.6g)\n", v->tuned_law,
               v->tuned_param, v->tuned_gain, v->tuned_hinf_max, v->tuned_hinf_max - v->gamma);
    for (int i = 0; v->t && i < v->nz; i++)
        printf("  peak |%s|: open %.6g, LPV %.6g, tuned %.6g\n", v->zname[i], mlpv_lpv_verification_peak(v, 0, i),
               mlpv_lpv_verification_peak(v, 1, i), mlpv_lpv_verification_peak(v, 2, i));
    printf("  wrote %s\n", dir);
}

int cli_synthesize_scenario(const cli_args *a, const char *prefix)
{
    mlpv_scenario *sc = NULL;
    char dir[1024];
    int rc = cli_open_scenario(a, &sc, dir, sizeof dir);
    if (rc) return rc;
    mlpv_error err;
    mlpv_error_clear(&err);
    mlpv_synthesize_spec spec;
    mlpv_synthesize_run *r = calloc(1, sizeof *r);
    if (!r) {
        cli_error("%s: out of memory", sc->name);
        mlpv_scenario_free(sc);
        return CLI_FAILED;
    }
    rc = CLI_USAGE;
    if (!mlpv_scenario_has_synthesize(sc)) {
        cli_error("%s: no synthesize section (docs/guide.md \"The synthesize section\")", sc->name);
        goto done;
    }
    mlpv_status s = mlpv_scenario_synthesize_spec(sc, &spec, &err);
    if (s) {
        cli_report_error(sc->path, &err);
        goto done;
    }
    cli_progress *prog = cli_progress_start("synthesizing and verifying", a->quiet);
    s = mlpv_synthesize_scenario(sc, &spec, 1, r, &err);
    cli_progress_done(prog);
    if (s) {
        cli_error("%s: synthesize: %s", sc->name, err.message[0] ? err.message : mlpv_status_string(s));
        rc = s == MLPV_EINVAL ? CLI_USAGE : CLI_FAILED;
        goto done;
    }
    mlpv__stage st;
    rc = CLI_FAILED;
    if (cli_stage_open(&st, dir)) goto done;
    if ((s = write_all(st.path, sc, r, cli_gnuplot(), prefix, &err))) {
        cli_stage_fail(&st, &err);
        goto done;
    }
    if ((rc = cli_stage_commit(&st, FILES))) goto done;
    if (!a->quiet) print_summary(sc, r, dir);
    mlpv_cert_status cs = spec.method == MLPV_SYN_OUTPUT_FEEDBACK ? r->of.status : r->sf.status;
    rc = CLI_OK;
    if (cs != MLPV_CERT_CERTIFIED) {
        cli_error("%s: the synthesis found no certified controller; see %s/synthesize.json", sc->name, dir);
        rc = CLI_FAILED;
    }
done:
    mlpv_synthesize_run_clear(r);
    free(r);
    mlpv_scenario_free(sc);
    return rc;
}
