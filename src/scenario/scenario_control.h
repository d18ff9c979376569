/* The synthesis sections of a scenario (scenario_control.c), called by scenario.c. */
#ifndef MLPV_SCENARIO_CONTROL_H
#define MLPV_SCENARIO_CONTROL_H

#include "scenario_impl.h"

/* The controller section, if any: replaces *plant by its closed loop. */
mlpv_status mlpv__scn_apply_controller(mlpv__scn_ctx *c, const cJSON *root, mlpv_plant **plant);
/* Check the tune section, if any, with the lines of its keys (sc: plant, sim, analyze). */
mlpv_status mlpv__scn_check_tune(mlpv__scn_ctx *c, const cJSON *root, const mlpv_scenario *sc);

#endif
