/* Private: cJSON pieces shared by the lpv layer's JSON writers (cert_json.c, lpvnorm_json.c). */
#ifndef MLPV_JSON_OUT_H
#define MLPV_JSON_OUT_H

#include "mlpv/matrix.h"

#include <cjson/cJSON.h>

/* %.17g as raw text (every double reads back bit for bit); null when not finite. */
cJSON *mlpv__json_num(double v);
cJSON *mlpv__json_matrix(const mlpv_mat *M); /* rows as nested arrays */
cJSON *mlpv__json_vector(const double *v, int n);
/* An array of n matrices (mlpv__json_matrix each). */
cJSON *mlpv__json_matrices(const mlpv_mat *P, int n);
/* {"variables", "blocks", "size", "csdp_code", "seconds"}: an SDP's statistics. */
cJSON *mlpv__json_sdp(int vars, int blocks, int size, int code, double seconds);
/* Adds item to obj under key; returns 0 (and deletes item) on failure. */
int mlpv__json_add(cJSON *obj, const char *key, cJSON *item);

#endif
