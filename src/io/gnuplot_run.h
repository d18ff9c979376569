/* Private: running gnuplot (mlpv/plot.h), in the background while a command writes its
 * other files.
 *
 * A job runs `gnuplot -e "outfile='.NAME.png.tmp.XXXXXX'" SCRIPT` inside a folder (no
 * shell: no path or name is ever on a command line), by gnuplot's absolute path, its
 * messages captured. Waiting for it checks its exit status and that the PNG is complete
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

/* gnuplot's absolute path from the absolute entries of PATH into buf; 1 if found. */
int mlpv__gnuplot_find(char *buf, size_t size);

/* Start gnuplot on script (a file name in dir) drawing dir/png. Returns a job id >= 0, or
 * -1 with err set (it could not be started). */
int mlpv__gnuplot_start(const char *dir, const char *script, const char *png, mlpv_error *err);
/* Wait for job id (-1: every job), rename the PNGs that are complete; the first failure
 * (in start order) is returned, every job is reaped either way. */
mlpv_status mlpv__gnuplot_wait(int id, mlpv_error *err);
/* Kill and reap every job, removing their temporary PNGs (a run that gives up). */
void mlpv__gnuplot_cancel(void);

#endif
