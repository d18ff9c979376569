/* mlpv analyze: shared with the demo, which adds the hard platoon's stability map. */
#ifndef MLPV_CLI_ANALYZE_H
#define MLPV_CLI_ANALYZE_H

#include "mlpv/scenario.h"

/* What a run found, for callers that print their own report. */
typedef struct {
    int npoints, stable, marginal, lyapunov; /* marginal: |abscissa| <= MLPV_STABILITY_RTOL max|lambda| */
    double worst_abscissa, worst_position; /* largest frozen abscissa (1/s) and where (m) */
    double min_damping, min_damping_position;
    double max_hinf, max_hinf_position, max_hinf_freq;
    double worst_speed, min_damping_speed, max_hinf_speed; /* m/s, NAN without a speed axis */
    int ninf_hinf;                             /* points whose H-infinity norm is infinite */
    double max_finite_hinf, max_finite_hinf_position, max_finite_hinf_speed;
    double seconds;
    int certified; /* pdlf (else cqlf) certificate found: 1, not found: 0, not asked: -1 */
} cli_analyze_summary;

/* Analyze a loaded scenario (its analyze section, or the defaults) into dir: analyze.csv,
 * eig.csv, analyze.json and the plots. threads <= 0: the default (2). Prints a short report
 * unless quiet; sum may be NULL. Returns an exit status. */
int cli_run_analyze(const mlpv_scenario *sc, const char *dir, int quiet, int threads,
                    const char *label, cli_analyze_summary *sum);

int cli_analyze(int argc, char **argv);

/* The names of every file an analyze run may write (NULL-terminated): what a run did not
 * write of them is removed from DIR (cli_stage_commit). */
extern const char *const CLI_ANALYZE_FILES[];

#endif
