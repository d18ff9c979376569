/* The gridded LPV plant (SPEC "mlpv export SCENARIO --lpv FILE"): the frozen generalized plant
 * (A, B, C, D) of mlpv_lpv_frozen sampled over a grid of positions (x speeds), for tools
 * outside mlpv (MATLAB, Octave, SciPy, any JSON reader).
 *
 * Grid points follow mlpv/analyze.h: point k = i * max(1, nspeeds) + s for position i and
 * speed s (position-major, the row order of analyze.csv), contacts from
 * mlpv_analyze_contacts. The point axis is flat: a speed axis does not add a fourth array
 * dimension, every point carries its own position and speed instead.
 *
 * Files (chosen by the extension of path, case-insensitive; anything else is MLPV_EINVAL):
 *   .json  {"format": "mlpv-lpv", "format_version": 1, "name", "realization",
 *           "npoints", "nx", "nu", "ny", "ncontacts",
 *           "states": [nx], "inputs": [nu], "outputs": [ny]   (channel and state names),
 *           "grid": {"positions": [npos], "speeds": [nspeeds] ([] without a speed axis),
 *                    "order": "position-major"},
 *           "position": [npoints], "speed": [npoints] (only with a speed axis),
 *           "time": [npoints], "zeta": [npoints][m], "zetadot": [npoints][m],
 *           "A": [npoints][nx][nx], "B": [npoints][nx][nu], "C": [npoints][ny][nx],
 *           "D": [npoints][ny][nu]}
 *          nested row-major as people read them: A[k][i][j] = A_k(i, j). Numbers are printed
 *          with 17 significant digits, so every double reads back bit for bit; a number
 *          that is not finite (a time that cannot be extrapolated) is null.
 *   .mat   MAT 5 (uncompressed, through matio), readable by MATLAB, Octave and SciPy. The
 *          same names as variables: A nx x nx x npoints (A(:,:,k) is point k), B, C, D
 *          likewise; positions npos x 1, speeds nspeeds x 1 (0 x 1 without a speed axis),
 *          position, speed (only with a speed axis), time npoints x 1, zeta, zetadot
 *          npoints x m (row k is point k); states, inputs, outputs cell arrays (n x 1) of
 *          strings; name, realization, format strings; format_version, npoints, nx, nu, ny,
 *          ncontacts doubles. A time that is not finite is NaN.
 * Both are written atomically (a temporary file in the target folder, renamed once complete
 * and, for .mat, read back): on error no partial file is left and an existing FILE is kept.
 * The target folder must exist. Numbers are printed in the C locale's format: a program that
 * changes LC_NUMERIC should switch it back around the JSON export.
 *
 * Frozen matrices depend on the realization (SPEC "The realization"): x = [q; qdot; vehicle
 * states in vehicle order]; both files say so in "realization". */
#ifndef MLPV_LPV_EXPORT_H
#define MLPV_LPV_EXPORT_H

/* The lpv layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_LPV
#error "mlpv/lpv_export.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/lpv.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MLPV_LPV_FORMAT "mlpv-lpv"
#define MLPV_LPV_FORMAT_VERSION 1
#define MLPV_LPV_REALIZATION                                                                       \
    "SPEC realization: x = [q; qdot; vehicle states]; frozen results depend on it"

/* The grid: positions of vehicle 1's front contact, optionally times speeds (m/s, > 0: every
 * vehicle at that constant speed; nspeeds = 0: the vehicles' own trajectories). */
typedef struct {
    int npos;
    const double *position;
    int nspeeds;
    const double *speeds;
} mlpv_lpv_grid;

/* The sampled plant. Matrices are stacked column-major, MATLAB's layout:
 * A_k(i, j) = A[i + j * nx + k * nx * nx], B_k(i, j) = B[i + j * nx + k * nx * nu],
 * C_k(i, j) = C[i + j * ny + k * ny * nx], D_k(i, j) = D[i + j * ny + k * ny * nu]. */
typedef struct {
    int npos, nspeeds, npoints, nx, nu, ny, ncontacts;
    double *positions, *speeds; /* the axes: npos, nspeeds */
    double *position, *speed;   /* npoints; speed NAN without a speed axis */
    double *time;               /* npoints (s; NAN where it cannot be extrapolated) */
    double *zeta, *zetadot;     /* npoints x ncontacts, point k at k * ncontacts */
    double *A, *B, *C, *D;
    char (*xname)[MLPV_NAME_LEN]; /* nx state names (mlpv_lpv_frozen's) */
    char (*uname)[MLPV_NAME_LEN]; /* nu input names */
    char (*yname)[MLPV_NAME_LEN]; /* ny output names */
} mlpv_lpv_table;

/* Sample mlpv_lpv_frozen at every grid point. t is filled (free with mlpv_lpv_table_clear, also
 * after an error). Errors: MLPV_EINVAL (arguments, grid: no position, a value not finite, a
 * speed <= 0, too many points), MLPV_ENOMEM, and those of mlpv_lpv_frozen. */
MLPV_API mlpv_status mlpv_lpv_sample(const mlpv_plant *p, const mlpv_lpv_channels *ch,
                            const mlpv_lpv_grid *grid, mlpv_lpv_table *t, mlpv_error *err);
MLPV_API void mlpv_lpv_table_clear(mlpv_lpv_table *t); /* NULL and a zeroed struct accepted */

/* Write a sampled plant; name (may be NULL: "") is the scenario name. MLPV_EIO when the file
 * cannot be created, written or renamed (the message names the file). */
MLPV_API mlpv_status mlpv_lpv_write_json(const mlpv_lpv_table *t, const char *name, const char *path,
                                mlpv_error *err);
MLPV_API mlpv_status mlpv_lpv_write_mat(const mlpv_lpv_table *t, const char *name, const char *path,
                               mlpv_error *err);

/* 1 for a .json path, 2 for .mat, 0 for anything else. */
MLPV_API int mlpv_lpv_export_format(const char *path);

/* Sample and write, the format chosen by the extension (checked before any work). */
MLPV_API mlpv_status mlpv_lpv_export(const mlpv_plant *p, const mlpv_lpv_channels *ch,
                            const mlpv_lpv_grid *grid, const char *name, const char *path,
                            mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
