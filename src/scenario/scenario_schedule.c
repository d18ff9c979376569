/* A gain schedule read from tune.json or a tuned scenario (mlpv/scenario.h): the names
 * and values of its "parameters", checked, into an mlpv_schedule. */
#include "mlpv/scenario.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* "c_sky@10" -> base "c_sky" and knot 10 (has = 1). */
static int split_knot(const char *name, char *base, double *knot)
{
    snprintf(base, MLPV_SYNTH_NAME, "%s", name);
    char *at = strchr(base, '@');
    if (!at) return 0;
    *at = '\0';
    char *end;
    *knot = strtod(at + 1, &end);
    return *end == '\0' && isfinite(*knot);
}

static int find_name(const mlpv_schedule *s, const char *n)
{
    for (int g = 0; g < s->ngain; g++)
        if (!strcmp(s->gain[g], n)) return g;
    return -1;
}

/* A "parameters" object: names with "@X" are the rows of knot X, others constant. */
static mlpv_status from_parameters(const cJSON *pa, mlpv_schedule *s, mlpv_error *err)
{
    int nk = 0, nkey = 0;
    for (const cJSON *e = pa->child; e; e = e->next) { /* knots and names first */
        nkey++;
        char base[MLPV_SYNTH_NAME];
        double x = 0;
        int has = split_knot(e->string, base, &x);
        if (!mlpv_schedule_name_valid(base) || strlen(e->string) >= MLPV_SYNTH_NAME)
            return MLPV_FAIL(err, MLPV_EINVAL,
                             "parameters: key %d is not a gain name (a letter or '_', then letters, "
                             "digits, '_' and '.', optionally '@' and a knot)",
                             nkey);
        if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble))
            return MLPV_FAIL(err, MLPV_EINVAL, "parameters.%s: must be a finite number", e->string);
        if (!has && strchr(e->string, '@'))
            return MLPV_FAIL(err, MLPV_EINVAL, "parameters.%s: '@' must be followed by a knot", e->string);
        if (has) {
            int j = 0;
            while (j < nk && s->knots[j] != x) j++;
            if (j == nk) {
                if (nk == MLPV_SYNTH_MAX_KNOTS) return MLPV_FAIL(err, MLPV_EINVAL, "too many knots");
                s->knots[nk++] = x;
            }
        }
        if (find_name(s, base) < 0) {
            if (s->ngain == MLPV_SYNTH_MAX_PARAMS) return MLPV_FAIL(err, MLPV_EINVAL, "too many gains");
            snprintf(s->gain[s->ngain++], MLPV_SYNTH_NAME, "%s", base);
        }
    }
    if (s->ngain == 0) return MLPV_FAIL(err, MLPV_EINVAL, "no parameters");
    for (int j = 1; j < nk; j++)
        if (!(s->knots[j] > s->knots[j - 1])) return MLPV_FAIL(err, MLPV_EINVAL, "knots are not ascending");
    s->nknots = nk ? nk : 1;
    if (!nk) s->knots[0] = 0;
    double *tmp = s->values; /* filled in place, NAN marks a missing value */
    for (size_t i = 0; i < (size_t)s->nknots * s->ngain; i++) tmp[i] = NAN;
    for (const cJSON *e = pa->child; e; e = e->next) {
        char base[MLPV_SYNTH_NAME];
        double x = 0;
        int has = split_knot(e->string, base, &x), g = find_name(s, base);
        if (has) {
            int j = 0;
            while (s->knots[j] != x) j++;
            tmp[(size_t)j * s->ngain + g] = e->valuedouble;
        } else {
            for (int j = 0; j < s->nknots; j++) tmp[(size_t)j * s->ngain + g] = e->valuedouble;
        }
    }
    for (size_t i = 0; i < (size_t)s->nknots * s->ngain; i++)
        if (isnan(tmp[i]))
            return MLPV_FAIL(err, MLPV_EINVAL, "parameter %s has no value at knot %g",
                             s->gain[i % s->ngain], s->knots[i / s->ngain]);
    return MLPV_OK;
}

mlpv_status mlpv_schedule_parse(const char *text, const char *origin, mlpv_schedule *s, mlpv_error *err)
{
    if (!text || !s) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    memset(s, 0, sizeof *s);
    size_t len = strlen(text);
    char *buf = malloc(len + 1);
    if (!buf) return MLPV_FAIL(err, MLPV_ENOMEM, "schedule");
    memcpy(buf, text, len + 1);
    mlpv_status st = mlpv_json_strip_comments(buf, err);
    cJSON *root = st ? NULL : cJSON_Parse(buf);
    free(buf);
    if (st) return st;
    if (!cJSON_IsObject(root)) {
        cJSON_Delete(root);
        return MLPV_FAIL(err, MLPV_EINVAL, "%s: not a JSON object", origin ? origin : "schedule");
    }
    const cJSON *ctl = cJSON_GetObjectItemCaseSensitive(root, "controller");
    const cJSON *pa = cJSON_GetObjectItemCaseSensitive(ctl ? ctl : root, "parameters");
    if (!cJSON_IsObject(pa))
        st = MLPV_FAIL(err, MLPV_EINVAL, "%s: neither a tune.json (\"parameters\") nor a tuned scenario "
                                         "(\"controller\")", origin ? origin : "schedule");
    else
        st = from_parameters(pa, s, err);
    s->from_scenario = ctl != NULL;
    const cJSON *nm = cJSON_GetObjectItemCaseSensitive(root, "name");
    mlpv_schedule_symbol_from(cJSON_IsString(nm) ? nm->valuestring : "", s->symbol);
    cJSON_Delete(root);
    return st;
}
