/* Reading mlpv-lpv files (SPEC "Generic LPV systems"): the gridded LPV plant that mlpv export
 * --lpv writes (format 1) or any gridded LPV system (format 2), as JSON or as MAT 5 (matio),
 * into an mlpv_lpvsys. Layouts: docs/guide.md "LPV files as input".
 *
 * Format 1: the parameter is "position" (grid.positions), its rate the speed of vehicle 1's
 * front contact (the interval of zetadot[k][0] over the points; unbounded without zetadot);
 * with a speed axis a second parameter "speed" (grid.speeds, rate [0, 0]) follows and the
 * position's rate is the interval of the speeds.
 * Format 2: "parameters" (name, values, optional rate), A, B, C, D per point, optional state
 * and channel names, basis and partition.
 * Files are hostile: every size is checked before allocation, every value for type and
 * finiteness; errors are MLPV_ESCENARIO with a message naming the file, the variable and
 * the grid point. */
#ifndef MLPV_LPV_FILE_H
#define MLPV_LPV_FILE_H

/* The scenario layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_SCENARIO
#error "mlpv/lpv_file.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/lpvctrl.h"
#include "mlpv/lpvsys.h"

#ifdef __cplusplus
extern "C" {
#endif

/* 1 if path is an mlpv-lpv file: a .mat name, or JSON whose top-level "format" is
 * "mlpv-lpv" (a scenario, JSON with comments or any other object, is 0). */
MLPV_API int mlpv_lpv_file_detect(const char *path);

/* Read path (.mat by its extension, else JSON) into s (free with mlpv_lpvsys_clear, also
 * after an error). Errors: MLPV_EIO (cannot be opened, too large, not a regular file),
 * MLPV_ESCENARIO (malformed), MLPV_ENOMEM. */
MLPV_API mlpv_status mlpv_lpv_file_read(const char *path, mlpv_lpvsys *s, mlpv_error *err);

/* The same from JSON text (len bytes); name is the file name for messages. */
MLPV_API mlpv_status mlpv_lpv_file_parse_json(const char *text, size_t len, const char *name,
                                              mlpv_lpvsys *s, mlpv_error *err);

/* A controller file: controller.json as mlpv synthesize writes it ("kind": "controller",
 * format 2: parameters, "states", "inputs", "outputs" whose counts are the sizes, A, B, C, D
 * per point, optional A_rate [npoints][nparams][nk][nk]) into c (free with
 * mlpv_lpvctrl_clear), and its "source" into *source (malloc'd, "" when absent; free it).
 * .mat controllers are refused (their .json holds the same numbers). Errors: MLPV_EIO,
 * MLPV_ESCENARIO naming the file, the key, the point and the entry; MLPV_ENOMEM. On error c
 * is zeroed and *source NULL. */
MLPV_API mlpv_status mlpv_lpvctrl_read(const char *path, mlpv_lpvctrl *c, char **source,
                                       mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
