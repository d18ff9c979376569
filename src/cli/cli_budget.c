/* Work that cannot fit, refused before it starts: the memory and the result files of a
 * simulation or an analysis grid, estimated from their sizes (docs/guide.md "Size limit"). */
#include "cli.h"

#include "mlpv/sim.h"

#include <math.h>
#include <stdio.h>

/* Bytes per CSV cell: %.10g is at most 16 characters ("-1.234567891e-05"), plus a comma. */
#define CELL 17.0

static int check(const char *name, const char *what, double mem, double file, const char *fix, int large)
{
    if (large || (mem <= CLI_SIZE_LIMIT && file <= CLI_SIZE_LIMIT)) return CLI_OK;
    cli_error("%s: %s needs about %.3g GB of memory and %.3g GB of result files, above the %.0f GB "
              "limit: %s, or pass --large to run it anyway", name, what, mem * 1e-9, file * 1e-9,
              CLI_SIZE_LIMIT * 1e-9, fix);
    return CLI_USAGE;
}

int cli_check_simulate_size(const mlpv_scenario *sc, int large)
{
    const mlpv_plant *p = sc->plant;
    double T = sc->sim.duration > 0 ? sc->sim.duration : mlpv_sim_default_duration(p);
    double dt = sc->sim.output_step > 0 ? sc->sim.output_step : 1e-3;
    double rows = floor(T / dt) + 1, np = sc->sim.npoints, m = p->ncontacts, nx = p->nx;
    /* per row: t, w/v/a at each point, W and the position of each contact (+ its flag),
     * the state, the static and dynamic midspan deflections of the summary */
    double mem = rows * (8 * (1 + 3 * np + 2 * m + nx + 2) + 4 * m);
    double file = rows * CELL * (2 + 3 * np + 2 * m);
    char what[96];
    snprintf(what, sizeof what, "simulating %.3g rows", rows);
    return check(sc->name, what, mem, file, "shorten simulate.duration or raise simulate.output_step", large);
}

int cli_check_analyze_size(const mlpv_scenario *sc, int large)
{
    const mlpv_scenario_analyze *a = &sc->analyze;
    const mlpv_plant *p = sc->plant;
    double pts = (double)a->count * (a->nspeeds > 0 ? a->nspeeds : 1), m = p->ncontacts, nx = p->nx;
    /* per point: contact positions and speeds, the eigenvalues, 8 results, 3 flags;
     * analyze.csv's row and, with eig, one eig.csv row (4 cells) per eigenvalue */
    double mem = pts * (8 * (2 * m + 2 * nx + 8) + 4 * 3);
    double file = pts * CELL * (9 + (a->eig ? 4 * nx : 0));
    char what[128];
    snprintf(what, sizeof what, "the grid of %d positions x %d speeds (%.0f states)", a->count,
             a->nspeeds > 0 ? a->nspeeds : 1, nx);
    return check(sc->name, what, mem, file, "give fewer analyze.grid.count or analyze.speeds", large);
}
