/* A gridded LPV controller (what mlpv synthesize writes as controller.json, .mat and .h):
 * from the measurements y to the controls u, on the plant's tensor grid,
 *   x_K' = (A(rho) + sum_i rho_i' A_rate_i(rho)) x_K + B(rho) y,   u = C(rho) x_K + D(rho) y,
 * built from an output-feedback result (nk = nx states; A_rate when the controller depends on
 * rho') or a state-feedback one (a static gain: nk = 0, y is the plant's state, D = K).
 * Between grid points the matrices are interpolated multilinearly (each parameter linear
 * between its two neighbouring values), outside the grid clamped to its edge: that is what
 * mlpv_lpvctrl_eval and the generated C header compute. The gridded LMIs certify the grid
 * points; between them the interpolated controller is what a scheduled implementation runs. */
#ifndef MLPV_LPVCTRL_H
#define MLPV_LPVCTRL_H

/* The synth layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_SYNTH
#error "mlpv/lpvctrl.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/lpvsyn.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Stacks column-major per point as in mlpv_lpvsys: A_k(i, j) = A[i + j nk + k nk nk],
 * B_k = B[.. + k nk ny], C_k = C[.. + k nu nk], D_k(i, j) = D[i + j nu + k nu ny]; A_rate block
 * (k nparams + i) is d A / d rho_i' at point k (nk x nk). */
typedef struct {
    int nparams, npoints, nk, ny, nu;
    mlpv_lpvsys_param *param;     /* the plant's names, values and rate bounds (copies) */
    double *A, *B, *C, *D;
    double *A_rate;               /* NULL: the controller does not depend on rho' */
    char (*xname)[MLPV_NAME_LEN]; /* nk: "xK1", .. */
    char (*yname)[MLPV_NAME_LEN]; /* ny inputs: the plant's measurement (or state) names */
    char (*uname)[MLPV_NAME_LEN]; /* nu outputs: the plant's control names */
} mlpv_lpvctrl;

MLPV_API void mlpv_lpvctrl_clear(mlpv_lpvctrl *c); /* NULL and a zeroed struct accepted */

/* The controller of a synthesis on plant s (its grid, names and partition). The result must
 * hold its matrices (any status but a failure before the SDP). Errors: MLPV_EINVAL,
 * MLPV_ENOMEM. c is zeroed on error. */
MLPV_API mlpv_status mlpv_lpvctrl_from_of(const mlpv_lpvsys *s, const mlpv_lpvsyn_of_result *r,
                                          mlpv_lpvctrl *c, mlpv_error *err);
MLPV_API mlpv_status mlpv_lpvctrl_from_sf(const mlpv_lpvsys *s, const mlpv_lpvsyn_sf_result *r,
                                          mlpv_lpvctrl *c, mlpv_error *err);

/* The matrices at rho (nparams values) and rho' (rate, nparams values; NULL: 0), column-major
 * A (nk x nk), B (nk x ny), C (nu x nk), D (nu x ny); any may be NULL. Multilinear between
 * grid values, clamped outside (a NaN parameter counts as below the first value). */
MLPV_API void mlpv_lpvctrl_eval(const mlpv_lpvctrl *c, const double *rho, const double *rate,
                                double *A, double *B, double *C, double *D);

/* ---- Files (synth/io), written atomically into the existing folder dir ---- */

/* controller.json: mlpv-lpv format 2 (docs/guide.md "mlpv synthesize"): "parameters" with the
 * plant's values and rates, "states", "inputs" (y), "outputs" (u), A, B, C, D per point, and
 * "A_rate": [npoints][nparams][nk][nk] when the controller depends on rho'. 17 digits: the
 * numbers read back exactly. source: where the plant came from (a string in the file). */
MLPV_API mlpv_status mlpv_lpvctrl_write_json(const char *dir, const char *source,
                                             const mlpv_lpvctrl *c, mlpv_error *err);
/* controller.mat: the same as MAT 5 variables (format 2 layout of the mlpv-lpv reader;
 * A_rate nk x nk x npoints x nparams). */
MLPV_API mlpv_status mlpv_lpvctrl_write_mat(const char *dir, const char *source,
                                            const mlpv_lpvctrl *c, mlpv_error *err);
/* controller.h: a self-contained C header defining
 *   void lpvctrl_eval(const double *rho, const double *rate, double *A, double *B, double *C,
 *                     double *D)
 * which computes what mlpv_lpvctrl_eval computes (the same operations in the same order).
 * Identifiers are the tool's own; names from the file appear only in comments, reduced to
 * letters, digits and "_.@" (anything else is '?'). */
MLPV_API mlpv_status mlpv_lpvctrl_write_header(const char *dir, const char *source,
                                               const mlpv_lpvctrl *c, mlpv_error *err);

/* The same as dir/name (a plain file name) with every name of the header carrying prefix
 * instead of "lpvctrl": PREFIX_eval, static tables PREFIX_A .., macros PREFIX_NK .. and the
 * include guard upper-cased, so that controllers with different prefixes link into one
 * program. mlpv_lpvctrl_write_header is this with "controller.h" and MLPV_LPVCTRL_PREFIX.
 * A prefix that mlpv_lpvctrl_prefix_valid refuses is MLPV_EINVAL (nothing written). */
#define MLPV_LPVCTRL_PREFIX "lpvctrl"
#define MLPV_LPVCTRL_PREFIX_MAX 32
#define MLPV_LPVCTRL_PREFIX_RULE                                                                  \
    "1 to 32 of a-z, 0-9 and '_', starting with a letter, not ending with '_', no \"__\"; not "  \
    "starting with a name C reserves (is, to, str, mem, wcs, sig, pri, scn, e + a letter or "    \
    "digit) or mlpv, and not lc, fe, atomic, cnd, mtx, thrd or tss, alone or followed by '_'"
MLPV_API mlpv_status mlpv_lpvctrl_write_header_as(const char *dir, const char *name,
                                                  const char *source, const mlpv_lpvctrl *c,
                                                  const char *prefix, mlpv_error *err);

/* 1 if prefix may name a header's identifiers (MLPV_LPVCTRL_PREFIX_RULE): lower case only, so
 * that two valid prefixes never give the same upper-case macros; the starts C11 reserves for
 * its library (7.31) once "_eval" or "_NPARAMS" follows are refused. */
MLPV_API int mlpv_lpvctrl_prefix_valid(const char *prefix);

#ifdef __cplusplus
}
#endif
#endif
