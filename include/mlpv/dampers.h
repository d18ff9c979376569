/* The general non-self-adjoint continuum (seed paper Eqs. 3-8): a real-mode beam with
 * discrete viscous dampers to ground, whose damping is not proportional. */
#ifndef MLPV_DAMPERS_H
#define MLPV_DAMPERS_H

/* The bridge layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_BRIDGE
#error "mlpv/dampers.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/continuum.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Makes the undamped-mode (real, mass-normalised) base continuum with `nmodes` modes, or
 * returns a status; used to grow the Galerkin basis until the kept eigenvalues converge. */
typedef mlpv_status (*mlpv_continuum_factory)(void *ctx, int nmodes, mlpv_continuum **out,
                                              mlpv_error *err);

/* Dampers c[k] >= 0 (N s/m) at x[k] in [0, L]. The Galerkin model on the base's modes is
 * reduced to its complex modes: lambda_n, right eigenfunctions phi_n(x) and left ones,
 * normalised biorthogonally; the `nkeep` pairs of smallest |lambda| are kept, in the real
 * 2N form [q^R; q^I] with blocks [alpha -eta; eta alpha]. The basis grows from 2 nkeep
 * modes, doubling while it stays <= max_basis, until a doubling changes every kept
 * eigenvalue by less than 1e-6 relative (else MLPV_ENUMERIC); *basis_used (may be NULL)
 * receives the size that converged. Without dampers the base's modes are kept as they are. */
MLPV_API mlpv_status mlpv_continuum_with_dampers(mlpv_continuum_factory make_base, void *ctx, int nd,
                                        const double *x, const double *c, int nkeep,
                                        int max_basis, mlpv_continuum **out, int *basis_used,
                                        mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
