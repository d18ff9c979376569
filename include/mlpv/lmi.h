/* Linear matrix inequalities over scalar and symmetric-matrix decision variables, solved as a
 * semidefinite program by CSDP behind our own adapter (lpv/lmi/sdp_csdp.c).
 *
 * A problem has decision variables y (scalars; a symmetric n x n variable X is n(n+1)/2 of
 * them) and constraint blocks, each an affine symmetric matrix
 *     F(y) = F0 + sum_i y_i F_i,   with F(y) >= 0 (MLPV_LMI_PSD) or F(y) <= 0 (MLPV_LMI_NSD),
 * built by adding terms to sub-blocks. The objective is minimise c'y.
 *
 * The solver only proposes y: the caller must check its own inequalities (the certificate layer
 * does so with LAPACK eigenvalues in the original coordinates). Nothing here prints, reads
 * files or exits; CSDP calls are serialised by one static mutex (CSDP is not thread-safe). */
#ifndef MLPV_LMI_H
#define MLPV_LMI_H

/* The lpv layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_LPV
#error "mlpv/lmi.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include <stddef.h>

#include "mlpv/matrix.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Problems above these sizes are refused (MLPV_EINVAL) before CSDP sees them: CSDP calls exit()
 * when an allocation fails, so we never let it try a large one. Its storage is about
 * 8 (k^2 + 14 sum_b size_b^2 + 3 nnz) bytes for k variables. */
#define MLPV_LMI_MAX_VARS 8000
#define MLPV_LMI_MAX_BYTES ((size_t)1 << 30)

typedef struct mlpv_lmi mlpv_lmi;

/* A symmetric matrix variable: entry (i, j), i <= j, is scalar first + i + j (j + 1) / 2. */
typedef struct {
    int n, first;
} mlpv_lmi_sym;

typedef enum { MLPV_LMI_NSD = -1, MLPV_LMI_PSD = 1 } mlpv_lmi_sense;

MLPV_API mlpv_status mlpv_lmi_create(mlpv_lmi **out, mlpv_error *err);
MLPV_API void mlpv_lmi_free(mlpv_lmi *lmi);

/* New decision variables. */
MLPV_API mlpv_status mlpv_lmi_scalar(mlpv_lmi *lmi, int *var, mlpv_error *err);
MLPV_API mlpv_status mlpv_lmi_symmetric(mlpv_lmi *lmi, int n, mlpv_lmi_sym *X, mlpv_error *err);
MLPV_API int mlpv_lmi_nvars(const mlpv_lmi *lmi);
MLPV_API int mlpv_lmi_nblocks(const mlpv_lmi *lmi);
MLPV_API int mlpv_lmi_total_size(const mlpv_lmi *lmi); /* sum of the block sizes */

/* New constraint block of the given size (starts as F = 0). */
MLPV_API mlpv_status mlpv_lmi_block(mlpv_lmi *lmi, int size, mlpv_lmi_sense sense, int *blk,
                           mlpv_error *err);

/* Terms. Each adds to the sub-block at rows r0.., columns c0.. of block blk. Off the diagonal
 * (r0 != c0) the sub-blocks must not overlap the diagonal and the transpose is added at
 * (c0, r0) as well, so F stays symmetric. On the diagonal (r0 == c0) a term T is added as
 * T + T' for the structured term below and as (T + T')/2 for the others.
 *   add_const:  coef M                          (constant part F0)
 *   add_scalar: coef y_var M   (M NULL: identity of size `size`)
 *   add_sym:    coef L X R     (L, R NULL: identity); on the diagonal coef (L X R + R' X L'),
 *               so A'P + P A is add_sym(P, L = A', R = NULL, coef 1)
 *   add_var:    coef X         (a symmetric variable itself on a diagonal sub-block) */
MLPV_API mlpv_status mlpv_lmi_add_const(mlpv_lmi *lmi, int blk, int r0, int c0, const mlpv_mat *M,
                               double coef, mlpv_error *err);
MLPV_API mlpv_status mlpv_lmi_add_scalar(mlpv_lmi *lmi, int blk, int r0, int c0, int var,
                                const mlpv_mat *M, int size, double coef, mlpv_error *err);
MLPV_API mlpv_status mlpv_lmi_add_sym(mlpv_lmi *lmi, int blk, int r0, int c0, mlpv_lmi_sym X,
                             const mlpv_mat *L, const mlpv_mat *R, double coef, mlpv_error *err);
MLPV_API mlpv_status mlpv_lmi_add_var(mlpv_lmi *lmi, int blk, int r0, mlpv_lmi_sym X, double coef,
                             mlpv_error *err);

/* Objective: minimise sum_i c_i y_i; adds coef to c_var. */
MLPV_API mlpv_status mlpv_lmi_objective(mlpv_lmi *lmi, int var, double coef, mlpv_error *err);

/* What CSDP said. SOLVED (CSDP 0) and REDUCED (3, reduced accuracy) are candidates only. */
typedef enum {
    MLPV_SDP_SOLVED = 0,
    MLPV_SDP_INFEASIBLE, /* CSDP 2: the LMIs have no solution (dual infeasible) */
    MLPV_SDP_UNBOUNDED,  /* CSDP 1: the objective is unbounded below */
    MLPV_SDP_REDUCED,    /* CSDP 3 */
    MLPV_SDP_FAILED      /* CSDP 4..10: iterations, stuck, singular, NaN */
} mlpv_sdp_outcome;

typedef struct {
    int max_iter;  /* CSDP maxiter (default 100) */
    double tol;    /* CSDP axtol = atytol = objtol (default 1e-8) */
} mlpv_sdp_options;

typedef struct {
    mlpv_sdp_outcome outcome;
    int code;          /* CSDP return code */
    double pobj, dobj; /* CSDP primal and dual objectives (dobj = c'y) */
    double seconds;    /* wall time inside CSDP, including waiting for the lock */
    int nvars, nblocks, total_size;
    int iterations;    /* CSDP's iterations (counted through its per-iteration hook user_exit;
                        * -1 when not known: CSDP did not run, or another user_exit bound first) */
} mlpv_sdp_info;

MLPV_API void mlpv_sdp_options_default(mlpv_sdp_options *o);
MLPV_API const char *mlpv_sdp_outcome_name(mlpv_sdp_outcome o);

/* Solve: y (nvars entries) receives CSDP's y for every outcome (meaningful for SOLVED and
 * REDUCED). opts may be NULL (defaults). Returns MLPV_OK whenever CSDP ran; MLPV_EINVAL for an
 * empty problem, a variable that appears in no block, or a problem above the size limits;
 * MLPV_ENOMEM. */
MLPV_API mlpv_status mlpv_lmi_solve(mlpv_lmi *lmi, const mlpv_sdp_options *opts, double *y,
                           mlpv_sdp_info *info, mlpv_error *err);

/* F(y) of block blk (allocated here, size x size). */
MLPV_API mlpv_status mlpv_lmi_eval(const mlpv_lmi *lmi, int blk, const double *y, mlpv_mat *F,
                          mlpv_error *err);
/* The value of a symmetric variable (allocated here, n x n). */
MLPV_API mlpv_status mlpv_lmi_sym_value(mlpv_lmi_sym X, const double *y, mlpv_mat *V, mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
