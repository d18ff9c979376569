/* Small plants shared by the synthesis tests. */
#ifndef MLPV_TEST_SYNTH_PLANTS_H
#define MLPV_TEST_SYNTH_PLANTS_H

#include "mlpv/plant.h"
#include "mlpv/synth.h"

/* The 20 m, 1e4 kg/m, 2 Hz simply supported beam with `modes` modes of damping zeta. */
mlpv_continuum *synth_test_beam(int modes, double zeta);
/* Two quarter cars (4000 / 500 kg, 3e5 / 1e4 suspension, 2e6 tyre) 12 m apart at 20 m/s on
 * the 6-mode beam with 2 % damping; g = 9.81, bilateral contact. */
mlpv_plant *synth_test_quarter_cars(void);

/* Den Hartog's problem: the one-mode undamped beam (2 Hz) and a sprung mass parked at
 * midspan with mass ratio mu = m phi(L/2)^2 = SYNTH_TEST_MU, at 2 / (1 + mu) Hz and 10 %
 * damping. */
#define SYNTH_TEST_MU 0.05
mlpv_plant *synth_test_den_hartog_plant(void);
/* Its spec: passive law on the ngain gains g (frequency in [1.5, 2.2] Hz, damping_ratio in
 * [0.02, 0.5]), hinf_max from the force d1 to w@10 at the one position 10 m, 200
 * evaluations. The fixed-point bound of the norm is synth_test_den_hartog_bound(). */
void synth_test_den_hartog_spec(mlpv_tune_spec *s, const mlpv_plant *p, int ngain, const char *const *g);
double synth_test_den_hartog_bound(void);

#endif
