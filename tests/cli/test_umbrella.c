/* The umbrella header compiles on its own and exposes the whole API. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "mlpv/mlpv.h"

static void test_status_table(void **state)
{
    assert_string_equal(mlpv_status_name(MLPV_ESCENARIO), "MLPV_ESCENARIO");
    assert_string_equal(mlpv_status_string(MLPV_OK), "success");
    assert_string_equal(mlpv_status_name((mlpv_status)-99), "MLPV_UNKNOWN");
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_status_table)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
