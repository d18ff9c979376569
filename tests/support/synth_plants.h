/* Small plants shared by the synthesis tests. */
#ifndef MLPV_TEST_SYNTH_PLANTS_H
#define MLPV_TEST_SYNTH_PLANTS_H

#include "mlpv/plant.h"

/* The 20 m, 1e4 kg/m, 2 Hz simply supported beam with `modes` modes of damping zeta. */
mlpv_continuum *synth_test_beam(int modes, double zeta);
/* Two quarter cars (4000 / 500 kg, 3e5 / 1e4 suspension, 2e6 tyre) 12 m apart at 20 m/s on
 * the 6-mode beam with 2 % damping; g = 9.81, bilateral contact. */
mlpv_plant *synth_test_quarter_cars(void);

#endif
