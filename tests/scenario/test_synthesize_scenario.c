#include "mlpv/mlpv.h"
#include "mlpv/scenario.h"
#include "mlpv/synthesize.h"
#include <stdio.h>
#include <math.h>
int main(int argc, char **argv) {
    mlpv_error err; mlpv_scenario *sc = NULL;
    const char *sets[8]; int ns = 0; for (int i = 2; i < argc; i++) sets[ns++] = argv[i];
    if (mlpv_scenario_load(argv[1], sets, ns, &sc, &err)) { printf("load: %s (%s)\n", err.message, err.path); return 2; }
    mlpv_synthesize_spec s; if (mlpv_scenario_synthesize_spec(sc, &s, &err)) { printf("spec: %s\n", err.message); return 2; }
    mlpv_synthesize_run r;
    mlpv_status st = mlpv_synthesize_scenario(sc, &s, 1, &r, &err);
    printf("st %d %s\n", st, st ? err.message : "");
    printf("status %d msg %s gamma %g opt %g check %g cond %g secs %g sdp %d vars %d size\n", r.of.status, r.of.message, r.of.gamma, r.of.gamma_opt, r.of.check, r.of.max_cond_m, r.of.seconds, r.of.sdp_vars, r.of.sdp_size);
    mlpv_lpv_verification *v = &r.verify;
    { mlpv_lpvsys cl; double rate = sc->plant->veh[0].speed;
      if (!mlpv_synthesize_close_frozen(&r.sys, &r.of, rate, &cl, &err)) {
        mlpv_lpvsys_frozen_result fr; mlpv_lpvsys_frozen_analysis(&cl, 0, cl.nu, 0, cl.ny, &fr, &err);
        for (int k = 0; k < fr.npoints; k++) printf("reduced k %d absc %g hinf %g\n", k, fr.abscissa[k], fr.hinf[k]);
        mlpv_lpvsys_frozen_result_clear(&fr); mlpv_lpvsys_clear(&cl);} else printf("close: %s\n", err.message); }
    printf("full hinf %g absc %g stable %d tuned g %g hinf %g bound %g\n", v->full_hinf_max, v->full_abscissa_max, v->full_stable, v->tuned_gain, v->tuned_hinf_max, v->tuned_bound);
    for (int i = 0; i < v->nz; i++) printf("%s peaks %g %g %g\n", v->zname[i], mlpv_lpv_verification_peak(v,0,i), mlpv_lpv_verification_peak(v,1,i), mlpv_lpv_verification_peak(v,2,i));
    if (v->t) mlpv_lpv_write_verify("/tmp/synscn-scratch", sc->name, v, 1, &err);
    mlpv_synthesize_run_clear(&r); mlpv_scenario_free(sc); return 0;
}
