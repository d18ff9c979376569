/* Lyapunov certificates (cqlf, pdlf, l2gain) of an analyze run: certificate.json. */
#ifndef MLPV_CLI_CERTIFY_H
#define MLPV_CLI_CERTIFY_H

#include "mlpv/lpv.h"
#include "mlpv/scenario.h"

#include "stage.h"

typedef struct {
    int computed[3];  /* cqlf, pdlf, l2gain */
    int certified[3];
    double margin[3], gamma, seconds;
    int modes, nx, ngrid;
} cli_cert_summary;

/* Certificates the scenario's analyze.compute asks for, over the analysis grid pos (npos
 * positions of vehicle 1's front contact), for the reduced model of analyze.modes (default
 * min(4, modes): the SDP grows as states^2 per grid point). Writes certificate.json into
 * the run's stage (st->path; st->dir is the DIR printed);
 * "not certified" is a result, not a failure. Returns an exit status. */
int cli_run_certify(const mlpv_scenario *sc, const mlpv_lpv_channels *ch, const double *pos,
                    int npos, const mlpv__stage *st, int quiet, cli_cert_summary *sum);

#endif
