/* Scenario files (SPEC "Scenario file"): JSON with comments, checked key by key. */
#ifndef MLPV_SCENARIO_H
#define MLPV_SCENARIO_H

#include "mlpv/plant.h"
#include "mlpv/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MLPV_MAX_POINTS 64
#define MLPV_MAX_CHANNELS 32
#define MLPV_MAX_SPEEDS 64

typedef struct {
    int present;            /* the section was given */
    double from, to;        /* grid of vehicle 1's front-contact position (m) */
    int count;              /* default 201 */
    int grid_given;
    int nspeeds;
    double speeds[MLPV_MAX_SPEEDS];
    int ninputs, noutputs;
    char inputs[MLPV_MAX_CHANNELS][32], outputs[MLPV_MAX_CHANNELS][32];
    int eig, h2, hinf, lyap, cqlf, pdlf, l2gain; /* compute flags (default eig, h2, hinf, lyap) */
    int modes;              /* 0: all */
    double stream_spacing;  /* > 0: periodic-stream analysis */
    int knots;              /* pdlf knots (default 5) */
    int rate_given;
    double rate[2];
} mlpv_analyze_options;

typedef struct {
    char name[128];
    char path[1024];          /* file it came from ("" for text) */
    double gravity;
    mlpv_plant *plant;        /* built from bridge, vehicles, platoon, road, contact */
    mlpv_sim_options sim;     /* sim.points points at `points` below */
    int npoints;
    double points[MLPV_MAX_POINTS];
    int duration_given;
    mlpv_analyze_options analyze;
    void *json;               /* the parsed document (cJSON *), after --set overrides */
} mlpv_scenario;

/* Parse scenario text; `origin` names it in messages (a file name or "<demo>").
 * sets[k] are "PATH=VALUE" overrides (SPEC --set), applied before checking.
 * Errors: MLPV_ESCENARIO with err->path (JSON path) and err->line set. */
mlpv_status mlpv_scenario_parse(const char *text, const char *origin, const char *const *sets,
                                int nsets, mlpv_scenario **out, mlpv_error *err);
/* Read and parse a file (MLPV_EIO if it cannot be read). */
mlpv_status mlpv_scenario_load(const char *file, const char *const *sets, int nsets,
                               mlpv_scenario **out, mlpv_error *err);
void mlpv_scenario_free(mlpv_scenario *s);

/* Blank // and / * * / comments with spaces, keeping every newline and every string intact.
 * Works in place; returns MLPV_ESCENARIO (with the line) for an unterminated comment. */
mlpv_status mlpv_json_strip_comments(char *text, mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
