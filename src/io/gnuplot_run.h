/* Private: running gnuplot (mlpv/plot.h), in the background while a command writes its
 * other files.
 *
 * A job runs `gnuplot -e "outfile='.NAME.png.tmp.XXXXXX'" SCRIPT` inside a folder (no
 * shell: no path or name is ever on a command line), by gnuplot's absolute path, its
 * messages captured; or it is a session: a gnuplot started early in the folder, fed
 * `reset`, `outfile = '...'`, `load 'SCRIPT'`, `unset output` per script on its standard
 * input (file names through mlpv__gp_string), which draws what `gnuplot SCRIPT` would. Waiting for it checks its exit status and that the PNG is complete
 * (signature and IEND: gnuplot exits 0 when its write fails), then renames the PNG into
 * place; a failure is an error naming the script and quoting gnuplot's first messages.
 * Children are registered for the signal handler (mlpv_report_remove_temporaries kills
 * and reaps them before removing files). At most MLPV__GNUPLOT_RUNNING run at once: a
 * further start first waits for the oldest (its result kept for the next wait). */
#ifndef MLPV_GNUPLOT_RUN_H
#define MLPV_GNUPLOT_RUN_H

#include "mlpv/status.h"

#include <stddef.h>

#define MLPV__GNUPLOT_RUNNING 4
#define MLPV__GNUPLOT_SESSION_PLOTS 8 /* scripts one early-started gnuplot takes */

/* gnuplot's absolute path from the absolute entries of PATH into buf; 1 if found. */
int mlpv__gnuplot_find(char *buf, size_t size);

/* Start a gnuplot in dir now, before its scripts exist, reading commands from a socket
 * (a session): its start-up (~30 ms of loading libraries) overlaps the caller's work, and
 * the scripts later started in dir go to it, one after another, each after a `reset`.
 * Returns a job id >= 0, or -1 with err set (later starts then run gnuplot themselves). */
int mlpv__gnuplot_prestart(const char *dir, mlpv_error *err);
/* Draw dir/png by script (a file name in dir): in a session of dir if one is open (the one
 * with the fewest scripts), else in a gnuplot started for it. Returns a job id >= 0, or -1
 * with err set (it could not be started). */
int mlpv__gnuplot_start(const char *dir, const char *script, const char *png, mlpv_error *err);
/* Wait for job id (-1: every job; a session: all its scripts, its input ended), rename its
 * PNGs when gnuplot succeeded and all are complete; the first failure (in start order) is
 * returned, every job is reaped either way. */
mlpv_status mlpv__gnuplot_wait(int id, mlpv_error *err);
/* Kill and reap every job, removing their temporary PNGs (a run that gives up). */
void mlpv__gnuplot_cancel(void);

#endif
