/* Private: the output-feedback synthesis's plant views, controller reconstruction and check
 * (lpvsyn_of_ctrl.c), shared with the SDP (lpvsyn_of.c). */
#ifndef MLPV_LPVSYN_OF_IMPL_H
#define MLPV_LPVSYN_OF_IMPL_H

/* Point k's blocks, column-major with leading dimensions n (A, B*) and ldc (C*, D*), and the
 * controller's coordinates there: N (constant over the grid) and M' = N^-1 (I - Y X), both n x n
 * (NULL: N = I, M' = I - Y X). */
typedef struct {
    int n, nw, nu, nz, ny, ldc;
    const double *A, *B1, *B2, *C1, *C2, *D11, *D12, *D21, *D22;
    const double *N, *Mt;
} mlpv__of_plant;

/* B (n x m) := N^-1 B by LU (no inverse formed). Returns LAPACK's info, or -1 when memory is short. */
int mlpv__of_lsolve(int n, int m, const double *N, double *B);

#define MLPV__EL(M, i, j, ld) ((M)[(i) + (size_t)(j) * (ld)])

/* The controller at one point from X, Y and the SDP's Ah, Bh, Ch, Dh (n x n, n x ny, nu x n,
 * nu x ny, column-major): AK0 (without the Y' X term), BK, CK, DK, Z = X M'^-1 (so that
 * A_K = AK0 - N^-1 Y' Z) and cond(M'). Returns 0, or non-zero when M' or N is singular or
 * memory is short. */
int mlpv__of_controller(const mlpv__of_plant *p, const double *X, const double *Y, const double *Ah,
                        const double *Bh, const double *Ch, const double *Dh, double *AK,
                        double *BK, double *CK, double *DK, double *Z, double *condm);

/* W (n x n) near M' = N^-1 (I - Y X) (N NULL: I; X, Y symmetric), refined from W0 (NULL:
 * I - Y X) in double-double, and eb with |W - M'| <= eb elementwise (lpvsyn_of_mexact.c).
 * Returns 0, or -1 when N is singular, too ill-conditioned for a bound, or memory is short. */
int mlpv__of_exact_m(int n, const double *X, const double *Y, const double *N, const double *W0, long double *W,
                     double *eb);

/* Our check at one point and rate vertex (lpvsyn_of_check.c): the closed loop's bounded-real
 * LMI, formed from the computed controller (AK including its rate term) and gamma, with the
 * exact symmetric completion P of X, Y and N (Xd = X', Yd = Y' its rate term), after the
 * congruence Pi1 = [X I; M' 0]; every rounding bounded. Returns the scale-free value (< 0
 * holds, the bound included), +INFINITY if unusable; *bound: the bound's part of it (the
 * rounding of forming the LMI and of the eigensolver, scale-free). Also [X I; I Y]'s value
 * (P > 0; sign -1: holds when negative) in *coupling and the frozen closed-loop abscissa in
 * *absc. *fail on an eigenvalue or memory failure. */
double mlpv__of_check(const mlpv__of_plant *p, const double *X, const double *Y, const double *Xd,
                      const double *Yd, const double *AK, const double *BK, const double *CK,
                      const double *DK, double gamma, double *coupling, double *absc, double *bound,
                      int *fail);

#endif
