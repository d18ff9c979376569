/* The synthesis's Lyapunov basis, from its options through the analysis's basis builder. */
#include "lpvsyn_impl.h"

mlpv_status mlpv__lpvsyn_basis(const mlpv_lpvsys *s, const mlpv_lpvsyn_options *o, mlpv__lpvn_basis *b,
                               char *note, size_t note_size, mlpv_error *err)
{
    mlpv_lpvnorm_options bo;
    mlpv_lpvnorm_options_default(&bo);
    bo.basis = o->basis, bo.knots = o->knots;
    return mlpv__lpvn_basis_make(s, &bo, b, note, note_size, err);
}
