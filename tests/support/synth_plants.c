/* Small plants shared by the synthesis tests (see synth_plants.h). */
#include "synth_plants.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <stdlib.h>

mlpv_continuum *synth_test_beam(int modes, double zeta)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2, &zeta, 1, modes, &c, &e), 0);
    return c;
}

mlpv_plant *synth_test_quarter_cars(void)
{
    mlpv_error e;
    mlpv_vehicle *v = calloc(2, sizeof *v);
    assert_non_null(v);
    for (int i = 0; i < 2; i++) {
        assert_int_equal(mlpv_vehicle_quarter_car(&v[i], 4000, 500, 3e5, 1.0e4, 2e6, 0, &e), 0);
        assert_int_equal(mlpv_vehicle_set_motion(&v[i], -12.0 * i, 20, 0, &e), 0);
    }
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(synth_test_beam(6, 0.02), v, 2, NULL, 9.81, 0, &p, &e), 0);
    return p;
}
