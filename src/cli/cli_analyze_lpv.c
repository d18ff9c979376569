/* mlpv analyze FILE for an mlpv-lpv file (.json or .mat, SPEC "Generic LPV systems"): the
 * frozen analysis at every grid point and the certificates with the file's rate bounds and
 * basis (mlpv/lpvsys.h). Norms and l2gain are from the disturbances to the performance
 * outputs when the file has a partition, else from every input to every output. */
#include "cli_analyze_lpv.h"
#include "cli_analyze.h"
#include "cli.h"

#include "mlpv/lpv_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Without --compute the certificates are computed for systems up to this order: their SDPs
 * grow as nx^2 variables per basis function (nx = 30, 21 points: minutes). */
#define DEFAULT_CERT_MAX_NX 12

/* --compute LIST: eig,h2,hinf,lyap (always computed: one pass) and cqlf,pdlf,l2gain. */
static int parse_compute(const char *list, int nx, int want[3])
{
    want[0] = want[1] = want[2] = nx <= DEFAULT_CERT_MAX_NX;
    if (!list) return CLI_OK;
    want[0] = want[1] = want[2] = 0;
    const char *p = list;
    while (*p) {
        size_t n = strcspn(p, ",");
        const char *names[7] = {"eig", "h2", "hinf", "lyap", "cqlf", "pdlf", "l2gain"};
        int found = -1;
        for (int i = 0; i < 7; i++)
            if (strlen(names[i]) == n && !strncmp(p, names[i], n)) found = i;
        if (found < 0) {
            cli_error("analyze: --compute: unknown item '%.*s' (eig, h2, hinf, lyap, cqlf, pdlf, "
                      "l2gain)", (int)(n > 40 ? 40 : n), p);
            return CLI_USAGE;
        }
        if (found >= 4) want[found - 4] = 1;
        p += n + (p[n] == ',');
    }
    return CLI_OK;
}

static const char *base_name(const char *path, char *buf, size_t size)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    snprintf(buf, size, "%s", b);
    char *dot = strrchr(buf, '.');
    if (dot && dot != buf) *dot = 0;
    return buf;
}

static void print_frozen(const mlpv_lpvsys *s, const mlpv_lpvsys_frozen_result *r)
{
    int worst = 0, stable = 0, hk = -1;
    for (int k = 0; k < r->npoints; k++) {
        if (r->abscissa[k] > r->abscissa[worst]) worst = k;
        stable += r->abscissa[k] < 0;
        if (!isnan(r->hinf[k]) && (hk < 0 || r->hinf[k] > r->hinf[hk])) hk = k;
    }
    char where[200];
    mlpv_lpvsys_point_label(s, worst, where, sizeof where);
    printf("  %d grid points, %d frozen stable; worst abscissa %.6g 1/s at %s\n", r->npoints,
           stable, r->abscissa[worst], where);
    if (hk >= 0) {
        mlpv_lpvsys_point_label(s, hk, where, sizeof where);
        printf("  largest frozen H-infinity norm %.6g at %s (inputs %d.., outputs %d..)\n",
               r->hinf[hk], where, r->u0 + 1, r->y0 + 1);
    }
}

int cli_analyze_lpv(const char *path, const char *outdir, int quiet, const char *compute)
{
    int want[3] = {0, 0, 0}, rc;
    mlpv_error err;
    mlpv_error_clear(&err);
    mlpv_lpvsys s;
    mlpv_lpvsys_frozen_result fr;
    mlpv_lpvnorm_result res[3];
    mlpv__stage stage; /* the run's files, moved into dir together at the end */
    memset(&stage, 0, sizeof stage);
    memset(&fr, 0, sizeof fr);
    memset(res, 0, sizeof res);
    mlpv_status st = mlpv_lpv_file_read(path, &s, &err);
    if (st) {
        cli_report_error(NULL, &err);
        mlpv_lpvsys_clear(&s);
        return cli_load_status(st);
    }
    if ((rc = parse_compute(compute, s.nx, want))) {
        mlpv_lpvsys_clear(&s);
        return rc;
    }
    char dir[1024], name[256];
    base_name(path, name, sizeof name);
    if (outdir) snprintf(dir, sizeof dir, "%s", outdir);
    else cli_default_outdir(dir, sizeof dir, name);
    rc = CLI_FAILED;
    if ((rc = cli_prepare_outdir(dir, sizeof dir))) goto done;
    rc = CLI_FAILED;
    int u0 = 0, nu = s.nu, y0 = 0, ny = s.ny;
    if (s.partition[0] >= 0) nu = s.partition[0], ny = s.partition[2];
    if ((st = mlpv_lpvsys_frozen_analysis(&s, u0, nu, y0, ny, &fr, &err))) {
        cli_error("%s: analysis failed: %s", path, err.message);
        goto done;
    }
    if (cli_stage_open(&stage, dir)) goto done;
    if ((st = mlpv_lpvsys_write_frozen(stage.path, &s, &fr, &err))) {
        mlpv__stage_name_dir(&stage, &err);
        cli_error("%s: analysis failed: %s", path, err.message);
        goto done;
    }
    if (!quiet) {
        printf("%s: mlpv-lpv format %d, %d states, %d parameter%s\n", path, s.format_version, s.nx,
               s.nparams, s.nparams == 1 ? "" : "s");
        print_frozen(&s, &fr);
    }
    mlpv_lpvnorm_options o;
    mlpv_lpvnorm_options_default(&o);
    const char *kname[3] = {"cqlf", "pdlf", "l2gain"};
    for (int i = 0; i < 3; i++) {
        if (!want[i]) continue;
        if (i == 2 && (nu < 1 || ny < 1)) {
            cli_error("%s: l2gain needs inputs and outputs", path);
            rc = CLI_USAGE;
            goto done;
        }
        o.basis = i == 0 ? MLPV_LPVNORM_CONSTANT : s.nbasis ? MLPV_LPVNORM_FILE_BASIS : MLPV_LPVNORM_PWL;
        o.u0 = u0, o.nu = nu, o.y0 = y0, o.ny = ny;
        st = mlpv_lpvnorm(&s, i == 2 ? MLPV_LPVNORM_L2 : MLPV_LPVNORM_STABILITY, &o, &res[i], &err);
        if (st) {
            cli_error("%s: %s: %s", path, kname[i], err.message);
            goto done;
        }
    }
    if ((want[0] || want[1] || want[2]) &&
        (st = mlpv_lpvnorm_write_json(stage.path, name, &s, want[0] ? &res[0] : NULL,
                                      want[1] ? &res[1] : NULL, want[2] ? &res[2] : NULL, &err))) {
        cli_stage_fail(&stage, &err);
        goto done;
    }
    if (cli_stage_commit(&stage, CLI_ANALYZE_FILES)) goto done;
    if (!quiet) {
        for (int i = 0; i < 3; i++) {
            if (!want[i]) continue;
            printf("  %-6s %s", kname[i], mlpv_cert_status_name(res[i].status));
            if (i == 2 && res[i].status == MLPV_CERT_CERTIFIED)
                printf(" (induced L2 gain <= %.6g; basis of %d function%s)", res[i].gamma,
                       res[i].nbasis, res[i].nbasis == 1 ? "" : "s");
            if (res[i].message[0]) printf(": %s", res[i].message);
            if (res[i].status == MLPV_CERT_CERTIFIED && isfinite(res[i].dense_check))
                printf("; on the grid refined %dx (not part of the certificate): %s (check %.3g)",
                       o.dense, res[i].dense_check < -o.min_margin ? "holds" : "fails",
                       res[i].dense_check);
            printf("\n");
        }
        if (!compute && !want[0])
            printf("  certificates not computed for %d > %d states (--compute cqlf,pdlf,l2gain "
                   "asks for them)\n", s.nx, DEFAULT_CERT_MAX_NX);
        printf("  wrote %s/analyze.csv, eig.csv%s\n", dir,
               want[0] || want[1] || want[2] ? ", certificate.json" : "");
    }
    rc = CLI_OK;
done:
    mlpv__stage_abort(&stage); /* after a failure: nothing of this run in dir */
    for (int i = 0; i < 3; i++) mlpv_lpvnorm_result_clear(&res[i]);
    mlpv_lpvsys_frozen_result_clear(&fr);
    mlpv_lpvsys_clear(&s);
    return rc;
}
