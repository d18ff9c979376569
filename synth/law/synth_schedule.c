/* Gain schedules: the knot table of a controller, its evaluation and its gain names. The
 * export is synth/io/synth_schedule_write.c; reading one from JSON is the scenario
 * layer's (src/scenario/scenario_schedule.c). */
#include "synth_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mlpv_schedule_from_controller(const mlpv_controller *k, mlpv_schedule *s)
{
    memset(s, 0, sizeof *s);
    int nk = k->nknots ? k->nknots : 1, n = k->ngain;
    s->nknots = nk;
    for (int j = 0; j < nk; j++) s->knots[j] = k->nknots ? k->knots[j] : 0;
    for (int set = 0; set < (k->susp ? k->nsets : 0); set++)
        for (int g = 0; g < n; g++) {
            char *nm = s->gain[s->ngain];
            snprintf(nm, MLPV_SYNTH_NAME, "%s", k->name[(set * nk) * n + g]);
            nm[strcspn(nm, "@")] = '\0';
            for (int j = 0; j < nk; j++)
                s->values[(size_t)j * MLPV_SYNTH_MAX_PARAMS + s->ngain] = k->value[(set * nk + j) * n + g];
            s->ngain++;
        }
    for (int i = k->nsusp; i < k->np; i++) { /* the structure's gains: constant */
        snprintf(s->gain[s->ngain], MLPV_SYNTH_NAME, "%s", k->name[i]);
        for (int j = 0; j < nk; j++) s->values[(size_t)j * MLPV_SYNTH_MAX_PARAMS + s->ngain] = k->value[i];
        s->ngain++;
    }
    /* pack rows to ngain entries */
    for (int j = 0; j < nk; j++)
        memmove(s->values + (size_t)j * s->ngain, s->values + (size_t)j * MLPV_SYNTH_MAX_PARAMS,
                (size_t)s->ngain * sizeof(double));
}

void mlpv_schedule_eval(const mlpv_schedule *s, double x, double *gains)
{
    int n = s->nknots, g = s->ngain, j = 0;
    double f = 0;
    if (!(x > s->knots[0])) j = 0; /* clamped, NaN too */
    else if (x >= s->knots[n - 1]) j = n - 1;
    else {
        while (x >= s->knots[j + 1]) j++;
        f = (x - s->knots[j]) / (s->knots[j + 1] - s->knots[j]);
    }
    for (int i = 0; i < g; i++) {
        double a = s->values[(size_t)j * g + i], b = f > 0 ? s->values[(size_t)(j + 1) * g + i] : a;
        gains[i] = a + f * (b - a);
    }
}

/* A gain name as the laws make them: a letter or '_', then letters, digits, '_' and '.'
 * ("c_sky", "front.k_body", "suspension_damping.rebound"). Anything else is refused, so
 * no name can close a C comment, a JSON string or a CSV field. */
int mlpv_schedule_name_valid(const char *n)
{
    size_t len = strlen(n);
    if (len == 0 || len >= MLPV_SYNTH_NAME) return 0;
    for (size_t i = 0; i < len; i++) {
        char c = n[i];
        int alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
        int digit = c >= '0' && c <= '9';
        if (!(alpha || (i > 0 && (digit || c == '.')))) return 0;
    }
    return 1;
}
