/* The analyze command's certificates: grid from the plant, the SDPs, certificate.json. */
#include "cli_certify.h"
#include "cli.h"

#include "mlpv/analyze.h"
#include "mlpv/cert.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEFAULT_CERT_MODES 4

int cli_run_certify(const mlpv_scenario *sc, const mlpv_lpv_channels *ch, const double *pos,
                    int npos, const mlpv__stage *st, int quiet, cli_cert_summary *sum)
{
    const mlpv_scenario_analyze *a = &sc->analyze;
    const mlpv_plant *p = sc->plant;
    mlpv_error err;
    mlpv_error_clear(&err);
    int rc = CLI_FAILED, m = p->ncontacts;
    mlpv_cert_grid g;
    mlpv_cert_result res[3];
    memset(&g, 0, sizeof g);
    memset(res, 0, sizeof res);
    cli_cert_summary su;
    memset(&su, 0, sizeof su);
    double *zeta = malloc((size_t)npos * (size_t)(m ? m : 1) * sizeof *zeta);
    double *zd = malloc((size_t)npos * (size_t)(m ? m : 1) * sizeof *zd);
    if (!zeta || !zd) {
        cli_error("%s: out of memory for the certificate grid", sc->name);
        goto done;
    }
    mlpv_status s = MLPV_OK;
    for (int k = 0; k < npos && !s; k++)
        s = mlpv_analyze_contacts(p, pos[k], 0, zeta + (size_t)k * m, zd + (size_t)k * m, NULL,
                                  &err);
    int modes = a->modes > 0 ? a->modes : DEFAULT_CERT_MODES;
    if (modes > p->cont->nmodes) modes = p->cont->nmodes;
    double lo = a->rate_given ? a->rate[0] : NAN, hi = a->rate_given ? a->rate[1] : NAN;
    if (!s)
        s = mlpv_cert_grid_from_plant(p, a->l2gain ? ch : NULL, npos, pos, zeta, zd, lo, hi, modes,
                                      &g, &err);
    if (s) {
        cli_error("%s: certificates: %s", sc->name, err.message[0] ? err.message : mlpv_status_string(s));
        goto done;
    }
    mlpv_cert_options o;
    mlpv_cert_options_default(&o);
    o.knots = a->knots > 1 ? a->knots : 5;
    int want[3] = {a->cqlf, a->pdlf, a->l2gain};
    mlpv_status (*run[3])(const mlpv_cert_grid *, const mlpv_cert_options *, mlpv_cert_result *,
                          mlpv_error *) = {mlpv_cert_cqlf, mlpv_cert_pdlf, mlpv_cert_l2gain};
    for (int i = 0; i < 3; i++) {
        if (!want[i]) continue;
        if ((s = run[i](&g, &o, &res[i], &err))) {
            cli_error("%s: %s: %s", sc->name, mlpv_cert_kind_name((mlpv_cert_kind)i),
                      err.message[0] ? err.message : mlpv_status_string(s));
            goto done;
        }
        su.computed[i] = 1;
        su.certified[i] = res[i].status == MLPV_CERT_CERTIFIED;
        su.margin[i] = res[i].margin;
        su.seconds += res[i].seconds;
        if (i == 2) su.gamma = res[i].gamma;
    }
    su.modes = modes, su.nx = g.nx, su.ngrid = npos;
    if ((s = mlpv_cert_write_json(st->path, "certificate.json", &g, want[0] ? &res[0] : NULL,
                                  want[1] ? &res[1] : NULL, want[2] ? &res[2] : NULL, &err))) {
        mlpv__stage_name_dir(st, &err);
        cli_report_error(NULL, &err);
        goto done;
    }
    if (!quiet) {
        printf("  Lyapunov certificates (%d modes kept, %d states, %d grid points, %.1f s; "
               "each checked independently):\n", modes, g.nx, npos, su.seconds);
        for (int i = 0; i < 3; i++) {
            if (!want[i]) continue;
            printf("    %-6s %s", mlpv_cert_kind_name((mlpv_cert_kind)i),
                   mlpv_cert_status_name(res[i].status));
            if (res[i].status == MLPV_CERT_CERTIFIED && i < 2)
                printf(" (decay rate >= %.3g 1/s)", res[i].margin);
            if (res[i].status == MLPV_CERT_CERTIFIED && i == 2)
                printf(" (induced L2 gain <= %.4g)", res[i].gamma);
            if (res[i].status != MLPV_CERT_CERTIFIED && res[i].message[0])
                printf(": %s", res[i].message);
            printf("\n");
        }
        printf("  wrote %s/certificate.json\n", st->dir);
    }
    if (sum) *sum = su;
    rc = CLI_OK;
done:
    for (int i = 0; i < 3; i++) mlpv_cert_result_clear(&res[i]);
    mlpv_cert_grid_clear(&g);
    free(zeta), free(zd);
    return rc;
}
