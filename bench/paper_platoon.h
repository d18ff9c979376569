/* The paper's hard platoon for the benchmarks (examples/paper_hard.json built in C): a
 * 20 m simply supported span, 1e4 kg/m, first frequency 2 Hz, 5 % modal damping; five
 * 30 t sprung masses at 15 Hz, 10 % damping, 30 m/s, 15 m apart (the front one at x = 0
 * at t = 0); bilateral contact, g = 9.81. The programs keep their own helpers: they see
 * the public headers only. */
#ifndef MLPV_BENCH_PAPER_PLATOON_H
#define MLPV_BENCH_PAPER_PLATOON_H

#include <stdio.h>
#include <stdlib.h>

#include "mlpv/sim.h"

#define PAPER_NVEH 5

/* NULL with the message in *e (or "vehicles" for memory) on failure. */
static inline mlpv_plant *paper_platoon(int modes, mlpv_error *e)
{
    mlpv_continuum *c = NULL;
    double z = 0.05;
    if (mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, modes, &c, e)) return NULL;
    mlpv_vehicle *v = calloc(PAPER_NVEH, sizeof *v);
    if (!v) {
        mlpv_continuum_free(c);
        snprintf(e->message, sizeof e->message, "vehicles: out of memory");
        return NULL;
    }
    for (int i = 0; i < PAPER_NVEH; i++)
        if (mlpv_vehicle_sprung_mass_freq(&v[i], 3e4, 15.0, 0.10, e) ||
            mlpv_vehicle_set_motion(&v[i], -15.0 * i, 30.0, 0, e))
            return NULL;
    mlpv_plant *p = NULL;
    if (mlpv_plant_create(c, v, PAPER_NVEH, NULL, 9.81, MLPV_CONTACT_BILATERAL, &p, e)) return NULL;
    return p;
}

#endif
