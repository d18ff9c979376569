/* mlpv export SCENARIO --lpv FILE: the frozen plant over the analyze grid (lpv_export.h). */
#include "cli_export_lpv.h"
#include "cli.h"

#include "mlpv/lpv_export.h"

#include <stdlib.h>
#include <string.h>

void cli_export_lpv_usage(FILE *f)
{
    fputs("  --lpv FILE     the gridded LPV plant: the frozen generalized plant (A, B, C, D) from\n"
          "                 analyze.inputs to analyze.outputs at every point of the analyze grid\n"
          "                 (analyze.grid positions x analyze.speeds, position-major), with the\n"
          "                 grid, times, contact positions zeta and speeds zetadot per point,\n"
          "                 channel and state names. FILE.json: A[k][i][j] = A_k(i,j), numbers\n"
          "                 that read back exactly; FILE.mat (MAT 5 for MATLAB, Octave, SciPy):\n"
          "                 A(:,:,k) is point k. Frozen matrices depend on the SPEC realization\n"
          "                 x = [q; qdot; vehicle states].\n",
          f);
}

/* The folder of file, created like -o DIR (nothing to do for a bare file name). */
static int make_parent(const char *file, mlpv_error *err)
{
    const char *slash = strrchr(file, '/');
    if (!slash || slash == file) return MLPV_OK;
    char dir[1024];
    size_t n = (size_t)(slash - file);
    if (n >= sizeof dir) return MLPV_FAIL(err, MLPV_EINVAL, "%s: path is too long", file);
    memcpy(dir, file, n), dir[n] = '\0';
    return mlpv_report_mkdir(dir, err);
}

int cli_export_lpv(const char *scenario, const char *file, const char *const *sets, int nsets,
                   int quiet)
{
    if (!scenario || !file || !file[0]) {
        cli_error("export: expected SCENARIO --lpv FILE (see mlpv export --help)");
        return CLI_USAGE;
    }
    if (!mlpv_lpv_export_format(file)) { /* before the work: a usage error */
        cli_error("export: --lpv %s: unknown file type (expected FILE.json or FILE.mat)", file);
        return CLI_USAGE;
    }
    mlpv_error err;
    mlpv_error_clear(&err);
    mlpv_scenario *sc = NULL;
    mlpv_lpv_channels ch;
    memset(&ch, 0, sizeof ch);
    double *pos = NULL;
    mlpv_status s = mlpv_scenario_load(scenario, sets, nsets, &sc, &err);
    if (s && !strcmp(err.path, "parameters")) { /* a tune.json: say what is needed instead */
        cli_error("export: %s is a tuning result (tune.json), not a scenario: --lpv needs a "
                  "scenario, e.g. the tuned.json beside it",
                  scenario);
        return CLI_USAGE;
    }
    if (s) {
        cli_report_error(scenario, &err);
        return cli_load_status(s);
    }
    int rc = CLI_FAILED;
    const mlpv_scenario_analyze *a = &sc->analyze;
    const char *in[MLPV_MAX_CHANNELS], *out[MLPV_MAX_CHANNELS];
    for (int i = 0; i < a->ninputs; i++)
        in[i] = a->inputs[i];
    for (int i = 0; i < a->noutputs; i++)
        out[i] = a->outputs[i];
    if ((s = mlpv_lpv_channels_parse(sc->plant, in, a->ninputs, out, a->noutputs, &ch, &err))) {
        cli_report_error(scenario, &err);
        rc = CLI_USAGE; /* the scenario checks its channels already */
        goto done;
    }
    if (!(pos = malloc((size_t)a->count * sizeof *pos))) {
        cli_error("%s: out of memory for %d grid points", sc->name, a->count);
        goto done;
    }
    for (int i = 0; i < a->count; i++) /* the grid of mlpv analyze, both ends exact */
        pos[i] = a->count == 1 ? a->from
                               : (i == a->count - 1
                                      ? a->to
                                      : a->from + (a->to - a->from) * i / (double)(a->count - 1));
    mlpv_lpv_grid g = {a->count, pos, a->nspeeds, a->speeds};
    if ((s = make_parent(file, &err)) ||
        (s = mlpv_lpv_export(sc->plant, &ch, &g, sc->name, file, &err))) {
        cli_report_error(NULL, &err);
        rc = s == MLPV_ESCENARIO ? CLI_USAGE : CLI_FAILED;
        goto done;
    }
    if (!quiet) {
        int np = a->count * (a->nspeeds ? a->nspeeds : 1);
        printf("%s: wrote %s: the frozen plant at %d point%s (%d position%s", sc->name, file, np,
               np == 1 ? "" : "s", a->count, a->count == 1 ? "" : "s");
        if (a->nspeeds) printf(" x %d speed%s", a->nspeeds, a->nspeeds == 1 ? "" : "s");
        printf("), %d states, %d input%s, %d output%s\n", sc->plant->nx, ch.nu,
               ch.nu == 1 ? "" : "s", ch.ny, ch.ny == 1 ? "" : "s");
    }
    rc = CLI_OK;
done:
    free(pos);
    mlpv_lpv_channels_clear(&ch);
    mlpv_scenario_free(sc);
    return rc;
}
