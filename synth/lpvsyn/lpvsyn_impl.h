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

/* The uniform state scale c (x = c x~) that equalises the traces of the controllability
 * Gramian of (A, B1) and the observability Gramian of (A, C1), each summed over the points
 * where A is Hurwitz: c^4 = sum tr Wc / sum tr Wo (under x = c x~, Wc -> Wc / c^2,
 * Wo -> c^2 Wo), rounded to a power of 2 (the scaling is then exact, and a plant within a
 * factor 2^(1/2) of balance is left as it is). 1 when either sum is empty or zero. */
double mlpv__lpvsyn_gramian_scale(const mlpv_lpvsys *s);

#endif
