/* certificate.json: structure, round trip of P, null for what is not certified. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mlpv/cert.h"

static void test_json(void **state)
{
    const double A[9] = {-1, 2, 0, -3, -0.5, 1, 0, 0, -20}, B[3] = {1, 0, 100};
    const double C[3] = {1e-3, 1, 0.01};
    mlpv_cert_grid g;
    mlpv_error e;
    assert_int_equal(mlpv_cert_grid_alloc(&g, 3, 1, 1, 4, 1, &e), 0);
    for (int k = 0; k < 4; k++) {
        g.theta[k] = k;
        memcpy(g.A[k].data, A, sizeof A);
        memcpy(g.B[k].data, B, sizeof B), memcpy(g.C[k].data, C, sizeof C);
    }
    mlpv_cert_result r[3];
    assert_int_equal(mlpv_cert_cqlf(&g, NULL, &r[0], &e), 0);
    mlpv_cert_options o;
    mlpv_cert_options_default(&o);
    o.knots = 3;
    assert_int_equal(mlpv_cert_pdlf(&g, &o, &r[1], &e), 0);
    assert_int_equal(mlpv_cert_l2gain(&g, &o, &r[2], &e), 0);
    for (int i = 0; i < 3; i++) assert_int_equal(r[i].status, MLPV_CERT_CERTIFIED);
    r[2].status = MLPV_CERT_NOT_CERTIFIED; /* written without P and gamma */
    char *text = NULL;
    assert_int_equal(mlpv_cert_json_text(&g, &r[0], &r[1], &r[2], &text, &e), 0);
    cJSON *root = cJSON_Parse(text);
    assert_non_null(root);
    cJSON *cq = cJSON_GetObjectItem(root, "cqlf"), *pd = cJSON_GetObjectItem(root, "pdlf");
    cJSON *l2 = cJSON_GetObjectItem(root, "l2gain");
    assert_string_equal(cJSON_GetObjectItem(cq, "status")->valuestring, "certified");
    assert_true(cJSON_IsString(cJSON_GetObjectItem(cq, "message")));
    assert_true(fabs(cJSON_GetObjectItem(cq, "margin")->valuedouble - r[0].margin) <=
                1e-14 * fabs(r[0].margin));
    cJSON *P = cJSON_GetObjectItem(cq, "P");
    assert_int_equal(cJSON_GetArraySize(P), 3);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            assert_true(cJSON_GetArrayItem(cJSON_GetArrayItem(P, i), j)->valuedouble ==
                        MLPV_AT(&r[0].P[0], i, j));
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(pd, "knots")), 3);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(pd, "P")), 3);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(pd, "rate")), 2);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetArrayItem(cJSON_GetObjectItem(pd, "P"), 2)), 3);
    assert_string_equal(cJSON_GetObjectItem(l2, "status")->valuestring, "not_certified");
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(l2, "gamma")));
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(l2, "P")));
    assert_int_equal(cJSON_GetObjectItem(root, "modes")->valueint, 0);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(root, "states")), 3);
    assert_string_equal(cJSON_GetArrayItem(cJSON_GetObjectItem(root, "states"), 0)->valuestring, "x1");
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(root, "grid")), 4);
    cJSON_Delete(root);
    free(text);
    /* a certificate left out is absent; mismatched sizes are refused */
    char *t1 = NULL;
    assert_int_equal(mlpv_cert_json_text(&g, &r[0], NULL, NULL, &t1, &e), 0);
    cJSON *j = cJSON_Parse(t1);
    assert_non_null(cJSON_GetObjectItem(j, "cqlf"));
    assert_null(cJSON_GetObjectItem(j, "pdlf"));
    cJSON_Delete(j);
    free(t1);
    r[1].nx = 7;
    assert_int_equal(mlpv_cert_json_text(&g, &r[0], &r[1], NULL, &t1, &e), MLPV_EINVAL);
    assert_null(t1);
    /* the file: DIR/NAME, atomically, the same text */
    char *t2 = NULL;
    r[1].nx = 3;
    assert_int_equal(mlpv_cert_json_text(&g, &r[0], &r[1], &r[2], &t2, &e), 0);
    assert_int_equal(mlpv_cert_write_json(".", "test_cert_json.json", &g, &r[0], &r[1], &r[2], &e), 0);
    FILE *f = fopen("test_cert_json.json", "r");
    assert_non_null(f);
    char *back = calloc(strlen(t2) + 16, 1);
    size_t got = fread(back, 1, strlen(t2) + 8, f);
    fclose(f);
    remove("test_cert_json.json");
    assert_int_equal(got, strlen(t2));
    assert_string_equal(back, t2);
    free(back), free(t2);
    r[1].nx = 3;
    for (int i = 0; i < 3; i++) mlpv_cert_result_clear(&r[i]);
    mlpv_cert_grid_clear(&g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_json)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
