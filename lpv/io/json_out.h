/* Private: cJSON pieces shared by the lpv layer's JSON writers (cert_json.c, lpvsys_report.c) and the synth layer's (synth/io). */
#ifndef MLPV_JSON_OUT_H
#define MLPV_JSON_OUT_H

#include "mlpv/lpvsys.h"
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
/* An array of n names; the parameters of s as [{"name", "values", "rate"}] (an unbounded
 * rate's ends are null). */
cJSON *mlpv__json_strings(char (*names)[MLPV_NAME_LEN], int n);
cJSON *mlpv__json_lpvsys_parameters(const mlpv_lpvsys *s);
/* o printed into DIR/NAME atomically, then deleted (o NULL: out of memory). */
mlpv_status mlpv__json_write(const char *dir, const char *name, cJSON *o, mlpv_error *err);
/* Adds item to obj under key; returns 0 (and deletes item) on failure. */
int mlpv__json_add(cJSON *obj, const char *key, cJSON *item);

#endif
