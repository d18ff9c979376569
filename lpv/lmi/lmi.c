/* Building LMI problems: variables, blocks and the terms that fill them. */
#include "lmi_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

mlpv_status mlpv_lmi_create(mlpv_lmi **out, mlpv_error *err)
{
    if (!out) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    *out = calloc(1, sizeof **out);
    if (!*out) return MLPV_FAIL(err, MLPV_ENOMEM, "LMI problem");
    return MLPV_OK;
}

void mlpv_lmi_free(mlpv_lmi *lmi)
{
    if (!lmi) return;
    for (int b = 0; b < lmi->nblocks; b++) {
        mlpv_lmi_blk *k = &lmi->blk[b];
        for (int t = 0; t < k->nterms; t++) free(k->coef[t]);
        free(k->coef), free(k->var), free(k->F0);
    }
    free(lmi->blk), free(lmi->c), free(lmi);
}

int mlpv_lmi_nvars(const mlpv_lmi *lmi)
{
    return lmi ? lmi->nvars : 0;
}

int mlpv_lmi_nblocks(const mlpv_lmi *lmi)
{
    return lmi ? lmi->nblocks : 0;
}

int mlpv_lmi_total_size(const mlpv_lmi *lmi)
{
    int s = 0;
    for (int b = 0; lmi && b < lmi->nblocks; b++) s += lmi->blk[b].size;
    return s;
}

static mlpv_status grow_vars(mlpv_lmi *lmi, int add, mlpv_error *err)
{
    if (add < 0 || lmi->nvars > MLPV_LMI_MAX_VARS - add)
        return MLPV_FAIL(err, MLPV_EINVAL, "too many variables (limit %d)", MLPV_LMI_MAX_VARS);
    int need = lmi->nvars + add;
    if (need > lmi->cap_vars) {
        int cap = need > 2 * lmi->cap_vars ? need : 2 * lmi->cap_vars;
        double *c = realloc(lmi->c, (size_t)cap * sizeof *c);
        if (!c) return MLPV_FAIL(err, MLPV_ENOMEM, "LMI variables");
        memset(c + lmi->cap_vars, 0, (size_t)(cap - lmi->cap_vars) * sizeof *c);
        lmi->c = c, lmi->cap_vars = cap;
    }
    lmi->nvars = need;
    return MLPV_OK;
}

mlpv_status mlpv_lmi_scalar(mlpv_lmi *lmi, int *var, mlpv_error *err)
{
    if (!lmi || !var) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    *var = lmi->nvars;
    return grow_vars(lmi, 1, err);
}

mlpv_status mlpv_lmi_symmetric(mlpv_lmi *lmi, int n, mlpv_lmi_sym *X, mlpv_error *err)
{
    if (!lmi || !X) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (n < 1 || n > 1000) return MLPV_FAIL(err, MLPV_EINVAL, "bad matrix size %d", n);
    X->n = n, X->first = lmi->nvars;
    return grow_vars(lmi, n * (n + 1) / 2, err);
}

mlpv_status mlpv_lmi_block(mlpv_lmi *lmi, int size, mlpv_lmi_sense sense, int *blk,
                           mlpv_error *err)
{
    if (!lmi || !blk) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (size < 1 || size > 4000) return MLPV_FAIL(err, MLPV_EINVAL, "bad block size %d", size);
    if (sense != MLPV_LMI_NSD && sense != MLPV_LMI_PSD)
        return MLPV_FAIL(err, MLPV_EINVAL, "bad sense %d", (int)sense);
    if (lmi->nblocks == lmi->cap_blocks) {
        int cap = lmi->cap_blocks ? 2 * lmi->cap_blocks : 16;
        mlpv_lmi_blk *b = realloc(lmi->blk, (size_t)cap * sizeof *b);
        if (!b) return MLPV_FAIL(err, MLPV_ENOMEM, "LMI blocks");
        lmi->blk = b, lmi->cap_blocks = cap;
    }
    mlpv_lmi_blk *b = &lmi->blk[lmi->nblocks];
    memset(b, 0, sizeof *b);
    b->F0 = calloc((size_t)size * size, sizeof *b->F0);
    if (!b->F0) return MLPV_FAIL(err, MLPV_ENOMEM, "LMI block");
    b->size = size, b->sense = sense;
    *blk = lmi->nblocks++;
    return MLPV_OK;
}

int mlpv__lmi_term(mlpv_lmi_blk *b, int var)
{
    for (int k = 0; k < b->nterms; k++) {
        int t = (b->last + k) % b->nterms;
        if (b->var[t] == var) return b->last = t;
    }
    if (b->nterms == b->cap) {
        int cap = b->cap ? 2 * b->cap : 8;
        int *v = realloc(b->var, (size_t)cap * sizeof *v);
        if (!v) return -1;
        b->var = v;
        double **c = realloc(b->coef, (size_t)cap * sizeof *c);
        if (!c) return -1;
        b->coef = c, b->cap = cap;
    }
    double *m = calloc((size_t)b->size * b->size, sizeof *m);
    if (!m) return -1;
    b->var[b->nterms] = var, b->coef[b->nterms] = m;
    return b->last = b->nterms++;
}

/* Check the placement of an r x c sub-block at (r0, c0). */
static mlpv_status check_place(const mlpv_lmi *lmi, int blk, int r0, int c0, int r, int c,
                               mlpv_error *err)
{
    if (!lmi) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (blk < 0 || blk >= lmi->nblocks) return MLPV_FAIL(err, MLPV_EINVAL, "no block %d", blk);
    int size = lmi->blk[blk].size;
    if (r0 < 0 || c0 < 0 || r < 1 || c < 1 || r0 + r > size || c0 + c > size)
        return MLPV_FAIL(err, MLPV_EINVAL, "%d x %d term at (%d, %d) does not fit block %d (%d)",
                         r, c, r0, c0, blk, size);
    if (r0 == c0 && r != c)
        return MLPV_FAIL(err, MLPV_EINVAL, "diagonal term must be square (%d x %d)", r, c);
    if (r0 != c0 && r0 < c0 + c && c0 < r0 + r)
        return MLPV_FAIL(err, MLPV_EINVAL, "off-diagonal term at (%d, %d) overlaps the diagonal",
                         r0, c0);
    return MLPV_OK;
}

/* F += coef T placed at (r0, c0): off the diagonal with its transpose, on it as (T + T')/2. */
static void place(double *F, int size, int r0, int c0, const double *T, int ldt, int r, int c,
                  double coef)
{
    for (int b = 0; b < c; b++)
        for (int a = 0; a < r; a++) {
            double v = coef * T[a + (size_t)b * ldt];
            if (v == 0) continue;
            if (r0 == c0) {
                F[(r0 + a) + (size_t)(c0 + b) * size] += 0.5 * v;
                F[(c0 + b) + (size_t)(r0 + a) * size] += 0.5 * v;
            } else {
                F[(r0 + a) + (size_t)(c0 + b) * size] += v;
                F[(c0 + b) + (size_t)(r0 + a) * size] += v;
            }
        }
}

mlpv_status mlpv_lmi_add_const(mlpv_lmi *lmi, int blk, int r0, int c0, const mlpv_mat *M,
                               double coef, mlpv_error *err)
{
    if (!M || !M->data) return MLPV_FAIL(err, MLPV_EINVAL, "M is NULL");
    mlpv_status s = check_place(lmi, blk, r0, c0, M->rows, M->cols, err);
    if (s) return s;
    if (!isfinite(coef) || !mlpv_mat_isfinite(M))
        return MLPV_FAIL(err, MLPV_EINVAL, "non-finite constant term");
    mlpv_lmi_blk *b = &lmi->blk[blk];
    place(b->F0, b->size, r0, c0, M->data, M->ld, M->rows, M->cols, coef);
    return MLPV_OK;
}

mlpv_status mlpv_lmi_add_scalar(mlpv_lmi *lmi, int blk, int r0, int c0, int var,
                                const mlpv_mat *M, int size, double coef, mlpv_error *err)
{
    int r = M ? M->rows : size, c = M ? M->cols : size;
    if (M && !M->data) return MLPV_FAIL(err, MLPV_EINVAL, "M has no data");
    mlpv_status s = check_place(lmi, blk, r0, c0, r, c, err);
    if (s) return s;
    if (!M && r0 != c0) return MLPV_FAIL(err, MLPV_EINVAL, "identity term off the diagonal");
    if (var < 0 || var >= lmi->nvars) return MLPV_FAIL(err, MLPV_EINVAL, "no variable %d", var);
    if (!isfinite(coef) || (M && !mlpv_mat_isfinite(M)))
        return MLPV_FAIL(err, MLPV_EINVAL, "non-finite term");
    mlpv_lmi_blk *b = &lmi->blk[blk];
    int t = mlpv__lmi_term(b, var);
    if (t < 0) return MLPV_FAIL(err, MLPV_ENOMEM, "LMI term");
    if (M) {
        place(b->coef[t], b->size, r0, c0, M->data, M->ld, r, c, coef);
    } else {
        for (int i = 0; i < size; i++) b->coef[t][(r0 + i) * (size_t)(b->size + 1)] += coef;
    }
    return MLPV_OK;
}

static int sym_index(mlpv_lmi_sym X, int i, int j)
{
    return i <= j ? X.first + i + j * (j + 1) / 2 : X.first + j + i * (i + 1) / 2;
}

static mlpv_status check_sym(const mlpv_lmi *lmi, mlpv_lmi_sym X, mlpv_error *err)
{
    if (X.n < 1 || X.first < 0 || X.first + X.n * (X.n + 1) / 2 > lmi->nvars)
        return MLPV_FAIL(err, MLPV_EINVAL, "bad symmetric variable (n %d, first %d)", X.n,
                         X.first);
    return MLPV_OK;
}

mlpv_status mlpv_lmi_add_sym(mlpv_lmi *lmi, int blk, int r0, int c0, mlpv_lmi_sym X,
                             const mlpv_mat *L, const mlpv_mat *R, double coef, mlpv_error *err)
{
    if (!lmi) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    mlpv_status s = check_sym(lmi, X, err);
    if (s) return s;
    int n = X.n, r = L ? L->rows : n, c = R ? R->cols : n;
    if ((L && (L->cols != n || !L->data)) || (R && (R->rows != n || !R->data)))
        return MLPV_FAIL(err, MLPV_EINVAL, "L or R does not match the %d x %d variable", n, n);
    if ((s = check_place(lmi, blk, r0, c0, r, c, err))) return s;
    if (!isfinite(coef) || (L && !mlpv_mat_isfinite(L)) || (R && !mlpv_mat_isfinite(R)))
        return MLPV_FAIL(err, MLPV_EINVAL, "non-finite term");
    mlpv_lmi_blk *b = &lmi->blk[blk];
    double *T = malloc((size_t)r * c * sizeof *T);
    if (!T) return MLPV_FAIL(err, MLPV_ENOMEM, "LMI term");
    /* L E_ij R = L(:,i) R(j,:) + L(:,j) R(i,:) (once when i = j); the diagonal placement
     * halves T + T', so double it to get L X R + R' X L' there. */
    double scale = r0 == c0 ? 2 * coef : coef;
    for (int j = 0; j < n; j++)
        for (int i = 0; i <= j; i++) {
            memset(T, 0, (size_t)r * c * sizeof *T);
            for (int pass = 0; pass < (i == j ? 1 : 2); pass++) {
                int p = pass ? j : i, q = pass ? i : j;
                for (int bb = 0; bb < c; bb++) {
                    double rv = R ? MLPV_AT(R, q, bb) : (q == bb);
                    if (rv == 0) continue;
                    for (int a = 0; a < r; a++) {
                        double lv = L ? MLPV_AT(L, a, p) : (a == p);
                        T[a + (size_t)bb * r] += lv * rv;
                    }
                }
            }
            int t = mlpv__lmi_term(b, sym_index(X, i, j));
            if (t < 0) {
                free(T);
                return MLPV_FAIL(err, MLPV_ENOMEM, "LMI term");
            }
            place(b->coef[t], b->size, r0, c0, T, r, r, c, scale);
        }
    free(T);
    return MLPV_OK;
}

mlpv_status mlpv_lmi_add_var(mlpv_lmi *lmi, int blk, int r0, mlpv_lmi_sym X, double coef,
                             mlpv_error *err)
{
    if (!lmi) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    mlpv_status s = check_sym(lmi, X, err);
    if (s || (s = check_place(lmi, blk, r0, r0, X.n, X.n, err))) return s;
    if (!isfinite(coef)) return MLPV_FAIL(err, MLPV_EINVAL, "non-finite coefficient");
    mlpv_lmi_blk *b = &lmi->blk[blk];
    for (int j = 0; j < X.n; j++)
        for (int i = 0; i <= j; i++) {
            int t = mlpv__lmi_term(b, sym_index(X, i, j));
            if (t < 0) return MLPV_FAIL(err, MLPV_ENOMEM, "LMI term");
            b->coef[t][(r0 + i) + (size_t)(r0 + j) * b->size] += coef;
            if (i != j) b->coef[t][(r0 + j) + (size_t)(r0 + i) * b->size] += coef;
        }
    return MLPV_OK;
}

mlpv_status mlpv_lmi_objective(mlpv_lmi *lmi, int var, double coef, mlpv_error *err)
{
    if (!lmi) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (var < 0 || var >= lmi->nvars) return MLPV_FAIL(err, MLPV_EINVAL, "no variable %d", var);
    if (!isfinite(coef)) return MLPV_FAIL(err, MLPV_EINVAL, "non-finite objective");
    lmi->c[var] += coef;
    return MLPV_OK;
}

mlpv_status mlpv_lmi_eval(const mlpv_lmi *lmi, int blk, const double *y, mlpv_mat *F,
                          mlpv_error *err)
{
    if (F) memset(F, 0, sizeof *F);
    if (!lmi || !y || !F) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (blk < 0 || blk >= lmi->nblocks) return MLPV_FAIL(err, MLPV_EINVAL, "no block %d", blk);
    const mlpv_lmi_blk *b = &lmi->blk[blk];
    mlpv_status s = mlpv_mat_alloc(F, b->size, b->size, err);
    if (s) return s;
    size_t nn = (size_t)b->size * b->size;
    memcpy(F->data, b->F0, nn * sizeof *F->data);
    for (int t = 0; t < b->nterms; t++)
        for (size_t e = 0; e < nn; e++) F->data[e] += y[b->var[t]] * b->coef[t][e];
    return MLPV_OK;
}

mlpv_status mlpv_lmi_sym_value(mlpv_lmi_sym X, const double *y, mlpv_mat *V, mlpv_error *err)
{
    if (V) memset(V, 0, sizeof *V);
    if (!y || !V) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (X.n < 1 || X.first < 0) return MLPV_FAIL(err, MLPV_EINVAL, "bad symmetric variable");
    mlpv_status s = mlpv_mat_alloc(V, X.n, X.n, err);
    if (s) return s;
    for (int j = 0; j < X.n; j++)
        for (int i = 0; i < X.n; i++) MLPV_AT(V, i, j) = y[sym_index(X, i, j)];
    return MLPV_OK;
}
