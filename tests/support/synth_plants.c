/* Small plants shared by the synthesis tests (see synth_plants.h). */
#include "synth_plants.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

mlpv_plant *synth_test_den_hartog_plant(void)
{
    mlpv_error e;
    double phi2 = 2.0 / (1e4 * 20), m = SYNTH_TEST_MU / phi2;
    mlpv_vehicle *v = calloc(1, sizeof *v);
    assert_non_null(v);
    assert_int_equal(mlpv_vehicle_sprung_mass_freq(v, m, 2.0 / (1 + SYNTH_TEST_MU), 0.1, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(v, 10, 0, 0, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(synth_test_beam(1, 0), v, 1, NULL, 9.81, 0, &p, &e), 0);
    return p;
}

void synth_test_den_hartog_spec(mlpv_tune_spec *s, const mlpv_plant *p, int ngain, const char *const *g)
{
    mlpv_error e;
    mlpv_tune_spec_default(s, p);
    snprintf(s->inputs[0], 32, "d1");
    snprintf(s->outputs[0], 32, "w@10");
    s->npos = 1, s->from = s->to = 10;
    assert_int_equal(mlpv_controller_set_suspension(&s->k, p, MLPV_SUSP_PASSIVE, 1, ngain, g, 0, NULL, &e), 0);
    for (int i = 0; i < s->k.np; i++) {
        int f = !strcmp(s->k.gain[i], "frequency");
        s->lo[i] = f ? 1.5 : 0.02;
        s->hi[i] = f ? 2.2 : 0.5;
    }
    s->max_evals = 200;
}

/* sqrt(1 + 2 / mu) x the static flexibility phi(L/2)^2 / w1^2 */
double synth_test_den_hartog_bound(void)
{
    double w1 = 2 * M_PI * 2;
    return sqrt(1 + 2 / SYNTH_TEST_MU) * 2.0 / (1e4 * 20) / (w1 * w1);
}
