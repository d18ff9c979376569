/* Private: what the state- and output-feedback syntheses share. */
#ifndef MLPV_LPVSYN_IMPL_H
#define MLPV_LPVSYN_IMPL_H

#include "lpvnorm_impl.h"
#include "mlpv/lpvsyn.h"

/* X(rho)'s basis for the synthesis options (as mlpv_lpvnorm builds it); note says what was
 * left out. */
mlpv_status mlpv__lpvsyn_basis(const mlpv_lpvsys *s, const mlpv_lpvsyn_options *o, mlpv__lpvn_basis *b,
                               char *note, size_t note_size, mlpv_error *err);

/* The plant in the coordinates x = T x~, T = diag(t): A~ = T^-1 A T, B~ = T^-1 B, C~ = C T (all
 * inputs and outputs) into As, Bs, Cs (the sizes of s's arrays). */
void mlpv__lpvsyn_scale_states(const mlpv_lpvsys *s, const double *t, double *As, double *Bs, double *Cs);

#endif
