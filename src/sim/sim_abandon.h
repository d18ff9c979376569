/* Private: mlpv_simulate for a caller that reads the rows on another thread while they are
 * computed (`mlpv simulate`'s pipeline, src/io/simulate_pipeline.h). The rows 0..i are
 * complete when the options' progress callback is called with i / nt; on failure the result
 * is cleared (its arrays freed) before mlpv_simulate returns, so the reader is stopped first. */
#ifndef MLPV_SIM_ABANDON_H
#define MLPV_SIM_ABANDON_H

#include "mlpv/sim.h"

/* mlpv_simulate, but on a failure once the options are checked abandon(ctx) is called on
 * the calling thread before the result's arrays are freed. */
mlpv_status mlpv__simulate_abandoned(const mlpv_plant *p, const mlpv_sim_options *o,
                                     void (*abandon)(void *), void *ctx, mlpv_sim_result *res,
                                     mlpv_error *err);

#endif
