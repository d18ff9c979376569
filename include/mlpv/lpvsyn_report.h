/* synthesize.json: what a full-order LPV synthesis (mlpv/lpvsyn.h) found, for mlpv synthesize
 * (SPEC "Full-order LPV synthesis"; keys: docs/guide.md "mlpv synthesize"). */
#ifndef MLPV_LPVSYN_REPORT_H
#define MLPV_LPVSYN_REPORT_H

/* The synth layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_SYNTH
#error "mlpv/lpvsyn_report.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/lpvsyn.h"
#include "mlpv/synth_lpv.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One synthesis: exactly one of sf and of is set. */
typedef struct {
    const char *source;              /* the file or scenario it came from (for the reader) */
    const mlpv_lpvsys *plant;        /* the generalized plant, with its partition */
    const mlpv_lpvsyn_options *opts; /* as solved */
    const mlpv_lpvsyn_sf_result *sf;
    const mlpv_lpvsyn_of_result *of;
} mlpv_lpvsyn_report;

/* DIR/synthesize.json, atomically: source, method, status, message, gamma (null unless
 * certified), gamma_opt, parameters (name, values, rate), partition, basis, solver statistics
 * and the re-verification. Numbers with 17 digits, non-finite ones null. */
MLPV_API mlpv_status mlpv_lpvsyn_write_json(const char *dir, const mlpv_lpvsyn_report *rep,
                                            mlpv_error *err);
/* The same for a scenario, with "comparison": the crossings and the tuned fixed-structure
 * law (the numbers of verify.json, mlpv/synth_lpv.h; verify may be NULL: none). */
MLPV_API mlpv_status mlpv_lpvsyn_write_json_compared(const char *dir, const mlpv_lpvsyn_report *rep,
                                                     const mlpv_lpv_verification *verify, mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
