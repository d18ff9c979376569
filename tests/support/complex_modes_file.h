/* Writing any continuum as a complex_modes file (docs/guide.md, Bridge): for tests and for
 * regenerating examples/damped_bridge_complex_modes.csv. */
#ifndef MLPV_TEST_COMPLEX_MODES_FILE_H
#define MLPV_TEST_COMPLEX_MODES_FILE_H

#include "mlpv/continuum.h"

/* Write c's N modes at the n points x (x[0] = 0, increasing, x[n-1] = c->length) to path,
 * each number with `digits` significant digits, after the '#' comment lines in `comment`
 * (may be NULL; '\n' separates lines). Every 2x2 block must have complex eigenvalues. With
 * r = [1; (lambda - a11) / a12] the block's right eigenvector and l^H = [lambda - a22, a12]
 * its left one, the paper's Eqs. (3)-(5) give phi = cw_n . r and
 * conj(psi) = 2 lambda (l^H bw_n) / (l^H r): for a [alpha -eta; eta alpha] block exactly
 * the state mlpv_continuum_complex_modes builds, so bw, cw, cv, cx agree entry by entry.
 * Returns 0, or -1 (the reason printed by cmocka's print_error). */
int write_complex_modes(const mlpv_continuum *c, int n, const double *x, const char *path,
                        const char *comment, int digits);

#endif
