/* tuned.json: the scenario as run, its tune section replaced by the controller section
 * that scenario_control.c parses back, its analyze section set to the tune's grid and
 * channels (mlpv/scenario.h). */
#include "mlpv/scenario.h"
#include "mlpv/report.h"
#include "scenario_impl.h"

#include <cjson/cJSON.h>
#include <string.h>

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

static cJSON *names_json(const char (*names)[32], int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; a && i < n; i++)
        if (!cJSON_AddItemToArray(a, cJSON_CreateString(names[i]))) return cJSON_Delete(a), NULL;
    return a;
}

static int has_string(const cJSON *a, const char *s)
{
    for (const cJSON *e = a ? a->child : NULL; e; e = e->next)
        if (cJSON_IsString(e) && !strcmp(e->valuestring, s)) return 1;
    return 0;
}

/* The analyze section of tuned.json: the scenario's own, with the tune's grid and
 * channels, so that `mlpv analyze tuned.json` computes what the tune reported (no speed
 * axis and no stream: the tune analyses the crossing at the vehicles' own speeds). */
static int analyze_json(cJSON *root, const mlpv_tune_spec *spec)
{
    cJSON *a = cJSON_GetObjectItemCaseSensitive(root, "analyze");
    if (!cJSON_IsObject(a)) {
        cJSON_DeleteItemFromObjectCaseSensitive(root, "analyze");
        a = cJSON_AddObjectToObject(root, "analyze");
    }
    if (!a) return 0;
    static const char *const DROP[] = {"grid", "inputs", "outputs", "speeds", "stream"};
    for (size_t i = 0; i < sizeof DROP / sizeof *DROP; i++) cJSON_DeleteItemFromObjectCaseSensitive(a, DROP[i]);
    cJSON *g = cJSON_AddObjectToObject(a, "grid");
    int ok = g && cJSON_AddNumberToObject(g, "from", spec->from) && cJSON_AddNumberToObject(g, "to", spec->to) &&
             cJSON_AddNumberToObject(g, "count", spec->npos) &&
             cJSON_AddItemToObject(a, "inputs", names_json(spec->inputs, spec->ninputs)) &&
             cJSON_AddItemToObject(a, "outputs", names_json(spec->outputs, spec->noutputs));
    cJSON *c = cJSON_GetObjectItemCaseSensitive(a, "compute");
    if (ok && c) { /* the user's list, with what the objective and the abscissa need */
        const char *need[2] = {"eig", spec->objective == MLPV_OBJ_H2_MEAN ? "h2" : "hinf"};
        for (int i = 0; i < 2 && ok; i++)
            if (!has_string(c, need[i])) ok = cJSON_AddItemToArray(c, cJSON_CreateString(need[i]));
    }
    return ok;
}

mlpv_status mlpv_tune_write_scenario(const char *dir, const mlpv_scenario *sc, const mlpv_tune_spec *spec,
                                     const mlpv_controller *k, mlpv_error *err)
{
    cJSON *root = cJSON_Duplicate(mlpv__scn_doc_json(sc), 1);
    if (!root) return MLPV_FAIL(err, MLPV_ENOMEM, "tuned.json");
    cJSON_DeleteItemFromObjectCaseSensitive(root, "tune"); /* the record is tune.json */
    cJSON_DeleteItemFromObjectCaseSensitive(root, "controller");
    int ok = !spec || analyze_json(root, spec);
    cJSON_AddItemToObject(root, "controller", controller_json(k));
    char *text = ok ? cJSON_Print(root) : NULL;
    mlpv_status s = text ? mlpv_report_write_text(dir, "tuned.json", text, err)
                         : MLPV_FAIL(err, MLPV_ENOMEM, "tuned.json");
    cJSON_free(text);
    cJSON_Delete(root);
    return s;
}

