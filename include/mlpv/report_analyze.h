/* Result files of the frozen-parameter analysis (SPEC "Output files"), written atomically
 * like every report (mlpv/report.h), and their gnuplot plots (mlpv/plot.h). Numbers are
 * printed with %.10g; infinite values as `inf`, values not computed as `nan`. */
#ifndef MLPV_REPORT_ANALYZE_H
#define MLPV_REPORT_ANALYZE_H

/* The lpv layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_LPV
#error "mlpv/report_analyze.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/analyze.h"

#ifdef __cplusplus
extern "C" {
#endif

/* DIR/analyze.csv: position,[speed,]time,abscissa,min_damping,h2,hinf,hinf_freq,lyap, one row
 * per grid point in the result's order (position-major); lyap is 1, 0, or nan (not computed
 * or failed). */
MLPV_API mlpv_status mlpv_report_analyze_csv(const char *dir, const mlpv_analysis *r, mlpv_error *err);

/* DIR/eig.csv: position,[speed,]re,im,branch: every frozen eigenvalue, nx rows per grid point;
 * branch (1..nx) numbers the curve it continues from the previous position at the same speed
 * (mlpv_eig_track), so root loci join rows of equal branch. */
MLPV_API mlpv_status mlpv_report_eig_csv(const char *dir, const mlpv_analysis *r, mlpv_error *err);

/* What the run was, for the summary. */
typedef struct {
    const char *name;            /* scenario name */
    const mlpv_lpv_channels *ch; /* expanded channels */
    const char *const *inputs;   /* the channel names as given */
    int ninputs;
    const char *const *outputs;
    int noutputs;
    int threads;
    double hinf_tol;
    const char *linearization; /* nonlinear elements: "static_equilibrium" or "linearize_at"
                                * (mlpv_plant_linearization); NULL: not reported */
} mlpv_analyze_info;

/* DIR/analyze.json: name, grid (from, to, count, speeds), channels, worst abscissa and where,
 * minimum damping and where, max H2 and H-infinity and where, point counts (stable, with a
 * Lyapunov certificate, failed), timing, and the realization the frozen results depend on. */
MLPV_API mlpv_status mlpv_report_analyze_json(const char *dir, const mlpv_analysis *r,
                                     const mlpv_analyze_info *info, mlpv_error *err);

/* Plots of analyze.csv and eig.csv (each with its .gp script, see mlpv_plot_script):
 *   stability.png   abscissa and minimum damping against position, one curve per speed
 *   norms.png       H2 and H-infinity against position, one curve per speed (log scale)
 *   heatmap.png     abscissa over position x speed (only with a speed axis)
 *   rootloci.png    eigenvalues (Re, Im > 0) over the positions, coloured by position
 *                   (with a speed axis: the first speed); only when with_eig (it reads
 *                   eig.csv) */
MLPV_API mlpv_status mlpv_plot_analyze(const char *dir, const char *title, const mlpv_analysis *r,
                              int with_eig, int run, mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
