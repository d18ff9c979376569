/* tuned.json: the scenario as run, its tune section replaced by the controller section
 * that scenario_control.c parses back (mlpv/scenario.h). */
#include "mlpv/scenario.h"
#include "mlpv/report.h"
#include "scenario_impl.h"

#include <cjson/cJSON.h>

/* The controller section of a tuned scenario (parsed back by scenario_control.c). */
static cJSON *controller_json(const mlpv_controller *k)
{
    cJSON *c = cJSON_CreateObject();
    if (k->susp != MLPV_SUSP_NONE) {
        cJSON *s = cJSON_AddObjectToObject(c, "suspension");
        cJSON_AddStringToObject(s, "law", mlpv_susp_law_name(k->susp));
        cJSON_AddBoolToObject(s, "shared", k->shared);
        cJSON *g = cJSON_AddArrayToObject(s, "gains");
        for (int i = 0; i < k->ngain; i++) cJSON_AddItemToArray(g, cJSON_CreateString(k->gain[i]));
        if (k->nknots) {
            cJSON *sc = cJSON_AddObjectToObject(s, "schedule");
            cJSON_AddItemToObject(sc, "knots", cJSON_CreateDoubleArray(k->knots, k->nknots));
        }
    }
    if (k->structure != MLPV_STRUCT_NONE) {
        cJSON *s = cJSON_AddObjectToObject(c, "structure");
        cJSON_AddStringToObject(s, "law", mlpv_struct_law_name(k->structure));
        cJSON_AddNumberToObject(s, "sensor", k->sensor);
        cJSON_AddNumberToObject(s, "actuator", k->actuator);
        if (k->structure == MLPV_STRUCT_DYNAMIC) cJSON_AddNumberToObject(s, "order", k->order);
    }
    cJSON *p = cJSON_AddObjectToObject(c, "parameters");
    for (int i = 0; i < k->np; i++) cJSON_AddNumberToObject(p, k->name[i], k->value[i]);
    return c;
}

mlpv_status mlpv_tune_write_scenario(const char *dir, const mlpv_scenario *sc, const mlpv_controller *k,
                                     mlpv_error *err)
{
    cJSON *root = cJSON_Duplicate(mlpv__scn_doc_json(sc), 1);
    if (!root) return MLPV_FAIL(err, MLPV_ENOMEM, "tuned.json");
    cJSON_DeleteItemFromObjectCaseSensitive(root, "tune"); /* the record is tune.json */
    cJSON_DeleteItemFromObjectCaseSensitive(root, "controller");
    cJSON_AddItemToObject(root, "controller", controller_json(k));
    char *text = cJSON_Print(root);
    mlpv_status s = text ? mlpv_report_write_text(dir, "tuned.json", text, err)
                         : MLPV_FAIL(err, MLPV_ENOMEM, "tuned.json");
    cJSON_free(text);
    cJSON_Delete(root);
    return s;
}

