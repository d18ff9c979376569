/* Private: cJSON pieces shared by the lpv layer's JSON writers (cert_json.c, lpvnorm_json.c). */
#ifndef MLPV_JSON_OUT_H
#define MLPV_JSON_OUT_H

#include "mlpv/matrix.h"

#include <cjson/cJSON.h>

/* %.17g as raw text (every double reads back bit for bit); null when not finite. */
cJSON *mlpv__json_num(double v);
cJSON *mlpv__json_matrix(const mlpv_mat *M); /* rows as nested arrays */
cJSON *mlpv__json_vector(const double *v, int n);
/* Adds item to obj under key; returns 0 (and deletes item) on failure. */
int mlpv__json_add(cJSON *obj, const char *key, cJSON *item);

#endif
