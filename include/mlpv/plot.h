/* Plots with gnuplot: each PNG comes with the script that drew it.
 *
 * A script NAME.gp is written next to its data (it reads e.g. simulate.csv from its own
 * directory), so users can restyle and rerun it with `gnuplot NAME.gp` inside DIR. When
 * asked to run it, the library starts gnuplot itself (no shell: no path or name is ever
 * on a command line) with the output redirected to a temporary file that is renamed onto
 * the PNG only when gnuplot succeeded and the PNG is complete (atomic like every other
 * result). gnuplot's own messages are captured into the error, never printed. Every
 * string in a script is a gnuplot single-quoted string, which gnuplot never evaluates. */
#ifndef MLPV_PLOT_H
#define MLPV_PLOT_H

/* The io layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_IO
#error "mlpv/plot.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/plant.h"
#include "mlpv/report.h"
#include "mlpv/sim.h"

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 1 if an executable `gnuplot` is in an absolute entry of PATH (relative entries are
 * skipped: gnuplot runs inside the output folder). Call it once and keep the answer. */
MLPV_API int mlpv_plot_gnuplot_available(void);

/* Write DIR/script_name (text) atomically; if run, execute it in DIR, the script's
 * `outfile` variable pointing at a temporary file renamed onto DIR/png_name once gnuplot
 * succeeded and the PNG is complete. Scripts should start with:
 * if (!exists("outfile")) outfile = 'NAME.png'. The PNG is in place on return, except in
 * the staging folder of an mlpv command (its private src/io/stage.h), where gnuplot draws
 * in the background while the command writes on, and the command waits for it.
 * script_name and png_name are plain names (letters, digits, '.', '_', '-', not starting
 * with '.' or '-'): anything else is MLPV_EINVAL, nothing written or run. */
MLPV_API mlpv_status mlpv_plot_script(const char *dir, const char *script_name, const char *text,
                             const char *png_name, int run, mlpv_error *err);

/* simulate.gp -> simulate.png (bridge deflection at the output points above, the deck
 * acceleration there in the middle, contact forces below with the times when a contact
 * is in the air shaded, at most MLPV_PLOT_MAX_LIFTOFFS bands; shared time axis) and
 * positions.gp -> positions.png (contact positions against time, the span 0..L shaded).
 * Both read DIR/MLPV_PLOT_DATA, written here from res: plot-sized data, per curve the
 * smallest and the largest sample of each of 1000 equal time bins in time order (the
 * curve's exact extremes among them; every sample of a curve of at most 2002), as native
 * float64 pairs (t, value), one curve after another, each value in its axis's unit
 * (deflection mm, acceleration m/s^2, force kN, position m). simulate.csv is not read. */
#define MLPV_PLOT_MAX_LIFTOFFS 500
/* A panel's legend lists at most this many curves: with more (a train's 50 axles) only the
 * first and the last are named, "... N curves" between them, so the key fits its panel. */
#define MLPV_PLOT_MAX_KEY 12
#define MLPV_PLOT_DATA "simulate_plot.bin"
MLPV_API mlpv_status mlpv_plot_simulate(const char *dir, const char *title, const mlpv_plant *p,
                               const mlpv_sim_result *res, int run, mlpv_error *err);

/* envelope.gp -> envelope.png: the envelope along the span of a simulation with at least
 * MLPV_PLOT_ENVELOPE_MIN_POINTS output points (fewer: nothing is written, MLPV_OK). Above,
 * the largest |deck acceleration| at each point (m/s^2), its maximum marked; below, the
 * largest and smallest deflection (mm). The values are in the script (a datablock from
 * sum, as simulate.json's "envelope"), so it needs no other file. */
#define MLPV_PLOT_ENVELOPE_MIN_POINTS 5
MLPV_API mlpv_status mlpv_plot_envelope(const char *dir, const char *title, const mlpv_plant *p,
                                        const mlpv_sim_result *res, const mlpv_sim_summary *sum,
                                        int run, mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
