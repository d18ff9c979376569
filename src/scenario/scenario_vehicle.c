/* Scenario: one vehicle object -> a vehicle model with its motion.
 * half_car: front and rear are objects with the quarter-car axle keys (tyre_damping
 * optional, 0). state_space: A, B, C, D row-major nested arrays (one row per state for
 * A and B, per axle for C and D), stored column-major; A's rows give the number of
 * states, axle_offsets the number of contacts; D may be left out (zero), static_share
 * too when there is one axle (1).
 * Every stiffness and damping key of sprung_mass, quarter_car and half_car axles may be a
 * number (linear) or a law object (mlpv/element.h, parsed in element_law_scenario.c).
 * train (SPEC "Trains"): "axles" [[offset, load], ...] or "hslm" "A1".."A10";
 * "representation" forces (default) or sprung_axles, the latter with "axle_model": the
 * half_car axle keys (numbers), the sprung mass of each axle following from its load. */
#include "scenario_impl.h"

#include "mlpv/element.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const VEH_MODELS[] = {"force",       "sprung_mass", "quarter_car", "half_car",
                                         "state_space", "train",       NULL};
static const char *const FORCE_KEYS[] = {"model",        "position", "speed",
                                         "acceleration", "mass",     NULL};
static const char *const SPRUNG_KEYS[] = {"model",         "position",  "speed",   "acceleration",
                                          "mass",          "stiffness", "damping", "frequency",
                                          "damping_ratio", NULL};
static const char *const QC_KEYS[] = {"model",
                                      "position",
                                      "speed",
                                      "acceleration",
                                      "body_mass",
                                      "axle_mass",
                                      "suspension_stiffness",
                                      "suspension_damping",
                                      "tyre_stiffness",
                                      "tyre_damping",
                                      NULL};
static const char *const HC_KEYS[] = {
    "model",        "position",    "speed", "acceleration", "body_mass", "pitch_inertia",
    "axle_spacing", "cg_to_front", "front", "rear",         NULL};
static const char *const AXLE_KEYS[] = {"axle_mass",          "suspension_stiffness",
                                        "suspension_damping", "tyre_stiffness",
                                        "tyre_damping",       NULL};
static const char *const TRAIN_KEYS[] = {"model", "position",       "speed",      "acceleration",
                                         "axles", "hslm",           "representation", "axle_model",
                                         NULL};
static const char *const TRAIN_REPRESENTATIONS[] = {"forces", "sprung_axles", NULL};
static const char *const HSLM_NAMES[] = {"A1", "A2", "A3", "A4", "A5", "A6", "A7", "A8", "A9", "A10", NULL};
static const char *const SS_KEYS[] = {
    "model", "position", "speed",        "acceleration", "A", "B", "C",
    "D",     "mass",     "axle_offsets", "static_share", NULL};

static mlpv_status build_sprung_laws(mlpv__scn_ctx *c, const cJSON *v, const char *P,
                                     mlpv_vehicle *out)
{
    static const char *const MODAL[] = {"frequency", "damping_ratio", NULL};
    for (int i = 0; MODAL[i]; i++) {
        const cJSON *o = cJSON_GetObjectItemCaseSensitive(v, MODAL[i]);
        char p[160];
        mlpv__scn_path(p, sizeof p, P, MODAL[i]);
        if (o)
            return mlpv__scn_fail(c, o, p, "cannot be combined with a stiffness or damping law");
    }
    double m;
    mlpv_law l[2];
    mlpv_law_linear(&l[0], 0), mlpv_law_linear(&l[1], 0);
    mlpv_status st;
    if ((st = mlpv__scn_get_number(c, v, P, "mass", MLPV_SCN_REQUIRED | MLPV_SCN_POSITIVE, 0, &m,
                                  NULL)) ||
        (st = mlpv__scn_get_law(c, v, P, "stiffness", MLPV_SCN_REQUIRED | MLPV_SCN_POSITIVE, 1, 0, &l[0],
                      NULL)) ||
        (st = mlpv__scn_get_law(c, v, P, "damping", MLPV_SCN_REQUIRED | MLPV_SCN_NONNEG, 0, 0, &l[1], NULL)))
        goto done;
    st = mlpv__scn_wrap(c, v, P,
                       mlpv_vehicle_sprung_mass_laws(out, m, &l[0], &l[1], c->gravity, c->err));
done:
    mlpv__scn_clear_laws(l, 2);
    return st;
}

static mlpv_status build_sprung(mlpv__scn_ctx *c, const cJSON *v, const char *P, mlpv_vehicle *out)
{
    static const char *const LAW_KEYS[] = {"stiffness", "damping", NULL};
    if (mlpv__scn_any_law(v, LAW_KEYS)) return build_sprung_laws(c, v, P, out);
    const int R = MLPV_SCN_REQUIRED;
    mlpv_status st;
    double m, k, cc, f, z;
    int has_k, has_c, has_f, has_z;
    if ((st = mlpv__scn_get_number(c, v, P, "mass", R | MLPV_SCN_POSITIVE, 0, &m, NULL)) ||
        (st = mlpv__scn_get_number(c, v, P, "stiffness", MLPV_SCN_POSITIVE, 0, &k, &has_k)) ||
        (st = mlpv__scn_get_number(c, v, P, "damping", MLPV_SCN_NONNEG, 0, &cc, &has_c)) ||
        (st = mlpv__scn_get_number(c, v, P, "frequency", MLPV_SCN_POSITIVE, 0, &f, &has_f)) ||
        (st = mlpv__scn_get_number(c, v, P, "damping_ratio", MLPV_SCN_RATIO, 0, &z, &has_z)))
        return st;
    int physical = has_k || has_c, modal = has_f || has_z;
    char p[160];
    if (physical && modal) {
        const char *key = has_f ? "frequency" : "damping_ratio";
        mlpv__scn_path(p, sizeof p, P, key);
        return mlpv__scn_fail(c, cJSON_GetObjectItemCaseSensitive(v, key), p,
                             "give stiffness and damping, or frequency and damping_ratio, not a "
                             "mix");
    }
    if (!physical && !modal)
        return mlpv__scn_fail(c, v, P,
                             "a sprung_mass needs stiffness and damping, or frequency and "
                             "damping_ratio");
    if (physical && (!has_k || !has_c)) {
        mlpv__scn_path(p, sizeof p, P, has_k ? "damping" : "stiffness");
        return mlpv__scn_fail(c, v, p, "is required with %s", has_k ? "stiffness" : "damping");
    }
    if (modal && (!has_f || !has_z)) {
        mlpv__scn_path(p, sizeof p, P, has_f ? "damping_ratio" : "frequency");
        return mlpv__scn_fail(c, v, p, "is required with %s", has_f ? "frequency" : "damping_ratio");
    }
    st = physical ? mlpv_vehicle_sprung_mass(out, m, k, cc, c->err)
                  : mlpv_vehicle_sprung_mass_freq(out, m, f, z, c->err);
    return mlpv__scn_wrap(c, v, P, st);
}

static mlpv_status build_quarter(mlpv__scn_ctx *c, const cJSON *v, const char *P, mlpv_vehicle *out)
{
    const int R = MLPV_SCN_REQUIRED, POS = MLPV_SCN_POSITIVE, NN = MLPV_SCN_NONNEG;
    mlpv_status st;
    double mb, ma, ks, cs, kt, ct;
    if (mlpv__scn_any_law(v, MLPV__SCN_AXLE_LAW_KEYS)) {
        mlpv_law l[4];
        if ((st = mlpv__scn_get_number(c, v, P, "body_mass", R | POS, 0, &mb, NULL)) ||
            (st = mlpv__scn_get_number(c, v, P, "axle_mass", R | POS, 0, &ma, NULL)) ||
            (st = mlpv__scn_get_axle_laws(c, v, P, l)))
            return st;
        st = mlpv__scn_wrap(c, v, P,
                           mlpv_vehicle_quarter_car_laws(out, mb, ma, l, c->gravity, c->err));
        mlpv__scn_clear_laws(l, 4);
        return st;
    }
    if ((st = mlpv__scn_get_number(c, v, P, "body_mass", R | POS, 0, &mb, NULL)) ||
        (st = mlpv__scn_get_number(c, v, P, "axle_mass", R | POS, 0, &ma, NULL)) ||
        (st = mlpv__scn_get_number(c, v, P, "suspension_stiffness", R | POS, 0, &ks, NULL)) ||
        (st = mlpv__scn_get_number(c, v, P, "suspension_damping", R | NN, 0, &cs, NULL)) ||
        (st = mlpv__scn_get_number(c, v, P, "tyre_stiffness", R | POS, 0, &kt, NULL)) ||
        (st = mlpv__scn_get_number(c, v, P, "tyre_damping", NN, 0, &ct, NULL)))
        return st;
    return mlpv__scn_wrap(c, v, P, mlpv_vehicle_quarter_car(out, mb, ma, ks, cs, kt, ct, c->err));
}

/* front / rear of a half_car: an object with the quarter-car axle keys. */
static mlpv_status get_axle(mlpv__scn_ctx *c, const cJSON *v, const char *P, const char *key,
                            mlpv_axle *ax)
{
    const int R = MLPV_SCN_REQUIRED, POS = MLPV_SCN_POSITIVE, NN = MLPV_SCN_NONNEG;
    const cJSON *o = cJSON_GetObjectItemCaseSensitive(v, key);
    char p[160];
    mlpv__scn_path(p, sizeof p, P, key);
    if (!o) return mlpv__scn_fail(c, v, p, "is required (an object with the axle's keys)");
    mlpv_status st;
    if ((st = mlpv__scn_check_object(c, o, p)) ||
        (st = mlpv__scn_check_keys(c, o, p, AXLE_KEYS, NULL, "a half_car axle")) ||
        (st = mlpv__scn_get_number(c, o, p, "axle_mass", R | POS, 0, &ax->axle_mass, NULL)) ||
        (st = mlpv__scn_get_number(c, o, p, "suspension_stiffness", R | POS, 0,
                                  &ax->suspension_stiffness, NULL)) ||
        (st = mlpv__scn_get_number(c, o, p, "suspension_damping", R | NN, 0, &ax->suspension_damping,
                                  NULL)) ||
        (st = mlpv__scn_get_number(c, o, p, "tyre_stiffness", R | POS, 0, &ax->tyre_stiffness,
                                  NULL)) ||
        (st = mlpv__scn_get_number(c, o, p, "tyre_damping", NN, 0, &ax->tyre_damping, NULL)))
        return st;
    return MLPV_OK;
}

static mlpv_status build_half(mlpv__scn_ctx *c, const cJSON *v, const char *P, mlpv_vehicle *out)
{
    const int RP = MLPV_SCN_REQUIRED | MLPV_SCN_POSITIVE;
    mlpv_status st;
    double mb, I, L, a;
    mlpv_axle front, rear;
    if ((st = mlpv__scn_get_number(c, v, P, "body_mass", RP, 0, &mb, NULL)) ||
        (st = mlpv__scn_get_number(c, v, P, "pitch_inertia", RP, 0, &I, NULL)) ||
        (st = mlpv__scn_get_number(c, v, P, "axle_spacing", RP, 0, &L, NULL)) ||
        (st = mlpv__scn_get_number(c, v, P, "cg_to_front", RP, 0, &a, NULL)))
        return st;
    if (!(a < L)) {
        char p[160];
        mlpv__scn_path(p, sizeof p, P, "cg_to_front");
        return mlpv__scn_fail(c, cJSON_GetObjectItemCaseSensitive(v, "cg_to_front"), p,
                             "must be < axle_spacing = %g (the centre of gravity lies between "
                             "the axles; got %g)",
                             L, a);
    }
    const cJSON *fo = cJSON_GetObjectItemCaseSensitive(v, "front");
    const cJSON *ro = cJSON_GetObjectItemCaseSensitive(v, "rear");
    if ((fo && mlpv__scn_any_law(fo, MLPV__SCN_AXLE_LAW_KEYS)) || (ro && mlpv__scn_any_law(ro, MLPV__SCN_AXLE_LAW_KEYS))) {
        mlpv_law lf[4], lr[4];
        char pf[160], pr[160];
        mlpv__scn_path(pf, sizeof pf, P, "front");
        mlpv__scn_path(pr, sizeof pr, P, "rear");
        const cJSON *ax[2] = {fo, ro};
        const char *pa[2] = {pf, pr};
        double *mass[2] = {&front.axle_mass, &rear.axle_mass};
        for (int i = 0; i < 2; i++) { /* the axle's object, its keys and mass, as for numbers */
            if (!ax[i]) return mlpv__scn_fail(c, v, pa[i], "is required (an object with the axle's keys)");
            if ((st = mlpv__scn_check_object(c, ax[i], pa[i])) ||
                (st = mlpv__scn_check_keys(c, ax[i], pa[i], AXLE_KEYS, NULL, "a half_car axle")) ||
                (st = mlpv__scn_get_number(c, ax[i], pa[i], "axle_mass",
                                          MLPV_SCN_REQUIRED | MLPV_SCN_POSITIVE, 0, mass[i], NULL)))
                return st;
        }
        if ((st = mlpv__scn_get_axle_laws(c, fo, pf, lf))) return st;
        if ((st = mlpv__scn_get_axle_laws(c, ro, pr, lr))) {
            mlpv__scn_clear_laws(lf, 4);
            return st;
        }
        st = mlpv__scn_wrap(c, v, P,
                           mlpv_vehicle_half_car_laws(out, mb, I, L, a, front.axle_mass,
                                                      rear.axle_mass, lf, lr, c->gravity, c->err));
        mlpv__scn_clear_laws(lf, 4), mlpv__scn_clear_laws(lr, 4);
        return st;
    }
    if ((st = get_axle(c, v, P, "front", &front)) || (st = get_axle(c, v, P, "rear", &rear)))
        return st;
    return mlpv__scn_wrap(c, v, P, mlpv_vehicle_half_car(out, mb, I, L, a, &front, &rear, c->err));
}

/* Member `key`: an array of numbers; n entries when n >= 0, else 1..MLPV_MAX_CONTACTS. */
static mlpv_status get_vector(mlpv__scn_ctx *c, const cJSON *v, const char *P, const char *key,
                              int n, int flags, double *out, int *count)
{
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(v, key);
    char p[160];
    mlpv__scn_path(p, sizeof p, P, key);
    mlpv_status st;
    if (!a) return mlpv__scn_fail(c, v, p, "is required");
    if ((st = mlpv__scn_check_array(c, a, p))) return st;
    int got = cJSON_GetArraySize(a);
    if (n >= 0 && got != n)
        return mlpv__scn_fail(c, a, p, "must have %d entr%s, one per axle (got %d)", n,
                             n == 1 ? "y" : "ies", got);
    if (n < 0 && (got < 1 || got > MLPV_MAX_CONTACTS))
        return mlpv__scn_fail(c, a, p, "must have 1..%d entries, one per axle (got %d)",
                             MLPV_MAX_CONTACTS, got);
    int i = 0;
    for (const cJSON *e = a->child; e; e = e->next, i++) {
        char pe[160];
        mlpv__scn_path_index(pe, sizeof pe, p, i);
        if ((st = mlpv__scn_check_number(c, e, pe, flags, &out[i]))) return st;
    }
    if (count) *count = got;
    return MLPV_OK;
}

/* Member `key`: `rows` arrays of `cols` numbers (row-major, as written), stored
 * column-major into out (rows x cols). Absent and optional: zeros. */
static mlpv_status get_matrix(mlpv__scn_ctx *c, const cJSON *v, const char *P, const char *key,
                              int rows, int cols, const char *rows_are, int required, double *out)
{
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(v, key);
    char p[160];
    mlpv__scn_path(p, sizeof p, P, key);
    mlpv_status st;
    if (!a) return required ? mlpv__scn_fail(c, v, p, "is required") : MLPV_OK;
    if ((st = mlpv__scn_check_array(c, a, p))) return st;
    if (cJSON_GetArraySize(a) != rows)
        return mlpv__scn_fail(c, a, p, "must have %d row%s, one per %s (got %d)", rows,
                             rows == 1 ? "" : "s", rows_are, cJSON_GetArraySize(a));
    int i = 0;
    for (const cJSON *row = a->child; row; row = row->next, i++) {
        char pr[160];
        mlpv__scn_path_index(pr, sizeof pr, p, i);
        if ((st = mlpv__scn_check_array(c, row, pr))) return st;
        if (cJSON_GetArraySize(row) != cols)
            return mlpv__scn_fail(c, row, pr, "must have %d entr%s (got %d)", cols,
                                 cols == 1 ? "y" : "ies", cJSON_GetArraySize(row));
        int j = 0;
        for (const cJSON *e = row->child; e; e = e->next, j++) {
            char pe[160];
            mlpv__scn_path_index(pe, sizeof pe, pr, j);
            if ((st = mlpv__scn_check_number(c, e, pe, 0, &out[i + (size_t)j * rows]))) return st;
        }
    }
    return MLPV_OK;
}

/* A state_space vehicle: A gives the number of states (its rows), axle_offsets the number
 * of contacts. D is optional (zero); static_share may be left out for one axle. */
static mlpv_status build_state_space(mlpv__scn_ctx *c, const cJSON *v, const char *P,
                                     mlpv_vehicle *out)
{
    enum { MAX_NS = 1024 }; /* far above any lumped vehicle; bounds the allocation */
    mlpv_status st;
    double mass, off[MLPV_MAX_CONTACTS], share[MLPV_MAX_CONTACTS] = {1};
    double *A = NULL, *B = NULL, *C = NULL, *D = NULL;
    int nc = 0;
    char p[160];
    if ((st = mlpv__scn_get_number(c, v, P, "mass", MLPV_SCN_REQUIRED | MLPV_SCN_POSITIVE, 0, &mass,
                                  NULL)) ||
        (st = get_vector(c, v, P, "axle_offsets", -1, 0, off, &nc)))
        return st;
    mlpv__scn_path(p, sizeof p, P, "axle_offsets");
    const cJSON *ao = cJSON_GetObjectItemCaseSensitive(v, "axle_offsets");
    for (int k = 0; k < nc; k++) {
        char pk[160];
        mlpv__scn_path_index(pk, sizeof pk, p, k);
        const cJSON *e = cJSON_GetArrayItem(ao, k);
        if (k == 0 && off[0] != 0)
            return mlpv__scn_fail(c, e, pk,
                                 "must be 0 (offsets are measured from the front "
                                 "contact; got %g)",
                                 off[0]);
        if (k > 0 && off[k] < off[k - 1])
            return mlpv__scn_fail(c, e, pk, "must be >= the offset before it (%g; got %g)",
                                 off[k - 1], off[k]);
    }
    mlpv__scn_path(p, sizeof p, P, "static_share");
    const cJSON *sh = cJSON_GetObjectItemCaseSensitive(v, "static_share");
    if (sh || nc > 1) {
        if ((st = get_vector(c, v, P, "static_share", nc, MLPV_SCN_NONNEG, share, NULL))) return st;
        double sum = 0;
        for (int k = 0; k < nc; k++)
            sum += share[k];
        if (!(fabs(sum - 1) <= 1e-9))
            return mlpv__scn_fail(c, sh, p, "must sum to 1 (got %.12g)", sum);
    }
    mlpv__scn_path(p, sizeof p, P, "A");
    const cJSON *aj = cJSON_GetObjectItemCaseSensitive(v, "A");
    if (!aj) return mlpv__scn_fail(c, v, p, "is required");
    if ((st = mlpv__scn_check_array(c, aj, p))) return st;
    int ns = cJSON_GetArraySize(aj);
    if (ns > MAX_NS)
        return mlpv__scn_fail(c, aj, p, "too many states (%d rows, at most %d)", ns, MAX_NS);
    size_t a = (size_t)ns * ns, b = (size_t)ns * nc;
    A = calloc(a ? a : 1, sizeof *A), B = calloc(b ? b : 1, sizeof *B);
    C = calloc(b ? b : 1, sizeof *C), D = calloc((size_t)nc * nc, sizeof *D);
    if (!A || !B || !C || !D) {
        st = MLPV_FAIL(c->err, MLPV_ENOMEM, "state_space matrices (%d states)", ns);
        goto done;
    }
    if ((st = get_matrix(c, v, P, "A", ns, ns, "state", 1, A)) ||
        (st = get_matrix(c, v, P, "B", ns, nc, "state", 1, B)) ||
        (st = get_matrix(c, v, P, "C", nc, ns, "axle", 1, C)) ||
        (st = get_matrix(c, v, P, "D", nc, nc, "axle", 0, D)))
        goto done;
    st = mlpv__scn_wrap(c, v, P,
                       mlpv_vehicle_state_space(out, ns, nc, A, B, C, D, off, mass, share, c->err));
done:
    free(A), free(B), free(C), free(D);
    return st;
}

/* A train's "axles": [[offset, load], ...], offsets from 0 non-decreasing, loads > 0. */
mlpv_status mlpv__scn_get_train_axles(mlpv__scn_ctx *c, const cJSON *v, const char *P,
                                      double *off, double *load, int *n)
{
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(v, "axles");
    char p[160];
    mlpv__scn_path(p, sizeof p, P, "axles");
    mlpv_status st;
    if ((st = mlpv__scn_check_array(c, a, p))) return st;
    int got = cJSON_GetArraySize(a);
    if (got < 1 || got > MLPV_MAX_CONTACTS)
        return mlpv__scn_fail(c, a, p, "must have 1..%d entries [offset, load], one per axle (got %d)",
                              MLPV_MAX_CONTACTS, got);
    int i = 0;
    for (const cJSON *e = a->child; e; e = e->next, i++) {
        char pe[160], px[160];
        mlpv__scn_path_index(pe, sizeof pe, p, i);
        if ((st = mlpv__scn_check_array(c, e, pe))) return st;
        if (cJSON_GetArraySize(e) != 2)
            return mlpv__scn_fail(c, e, pe,
                                  "must be [offset, load] (m behind the front axle, N; got %d "
                                  "entr%s)",
                                  cJSON_GetArraySize(e), cJSON_GetArraySize(e) == 1 ? "y" : "ies");
        mlpv__scn_path_index(px, sizeof px, pe, 0);
        if ((st = mlpv__scn_check_number(c, e->child, px, 0, &off[i]))) return st;
        if (i == 0 && off[0] != 0)
            return mlpv__scn_fail(c, e->child, px,
                                  "must be 0 (offsets are measured from the front axle; got %g)",
                                  off[0]);
        if (i > 0 && off[i] < off[i - 1])
            return mlpv__scn_fail(c, e->child, px, "must be >= the offset before it (%g; got %g)",
                                  off[i - 1], off[i]);
        mlpv__scn_path_index(px, sizeof px, pe, 1);
        if ((st = mlpv__scn_check_number(c, e->child->next, px, MLPV_SCN_POSITIVE, &load[i])))
            return st;
    }
    *n = got;
    return MLPV_OK;
}

/* A train: its axles (a list or a built-in HSLM-A train) as moving forces or sprung axles. */
static mlpv_status build_train(mlpv__scn_ctx *c, const cJSON *v, const char *P, mlpv_vehicle *out)
{
    const cJSON *ax = cJSON_GetObjectItemCaseSensitive(v, "axles");
    const cJSON *hs = cJSON_GetObjectItemCaseSensitive(v, "hslm");
    char p[160];
    mlpv_status st;
    int n = 0;
    if (!ax == !hs) {
        mlpv__scn_path(p, sizeof p, P, ax ? "hslm" : "axles");
        return mlpv__scn_fail(c, ax ? hs : v, p,
                              ax ? "cannot be combined with axles (give one of the two)"
                                 : "is required: give the axles [[offset, load], ...] or a "
                                   "built-in train \"hslm\": \"A1\" .. \"A10\"");
    }
    double offs[MLPV_MAX_CONTACTS], loads[MLPV_MAX_CONTACTS];
    if (ax) {
        if ((st = mlpv__scn_get_train_axles(c, v, P, offs, loads, &n))) return st;
    } else {
        const char *name;
        if ((st = mlpv__scn_get_string(c, v, P, "hslm", MLPV_SCN_REQUIRED, NULL, HSLM_NAMES, NULL,
                                       &name)))
            return st;
        n = mlpv_hslm_a(atoi(name + 1), offs, loads);
    }
    const char *rep;
    if ((st = mlpv__scn_get_string(c, v, P, "representation", 0, "forces", TRAIN_REPRESENTATIONS,
                                   NULL, &rep)))
        return st;
    const cJSON *am = cJSON_GetObjectItemCaseSensitive(v, "axle_model");
    mlpv__scn_path(p, sizeof p, P, "axle_model");
    if (!strcmp(rep, "forces")) {
        if (am)
            return mlpv__scn_fail_key(c, am, p,
                                      "is only used with \"representation\": \"sprung_axles\" "
                                      "(forces have no suspension)");
        return mlpv__scn_wrap(c, v, P, mlpv_vehicle_train(out, n, offs, loads, c->gravity, NULL, c->err));
    }
    if (!am)
        return mlpv__scn_fail(c, v, p,
                              "is required with sprung_axles (an object with axle_mass, "
                              "suspension_stiffness, suspension_damping, tyre_stiffness and "
                              "tyre_damping of one axle)");
    if ((st = mlpv__scn_check_object(c, am, p))) return st;
    const cJSON *bm = cJSON_GetObjectItemCaseSensitive(am, "body_mass");
    if (bm) {
        char pb[160];
        mlpv__scn_path(pb, sizeof pb, p, "body_mass");
        return mlpv__scn_fail_key(c, bm, pb,
                                  "is not given for a train: each axle's sprung mass follows from "
                                  "its load (load / gravity - axle_mass)");
    }
    const int R = MLPV_SCN_REQUIRED, POS = MLPV_SCN_POSITIVE, NN = MLPV_SCN_NONNEG;
    mlpv_axle a;
    if ((st = mlpv__scn_check_keys(c, am, p, AXLE_KEYS, NULL, "a train's axle_model")) ||
        (st = mlpv__scn_get_number(c, am, p, "axle_mass", R | POS, 0, &a.axle_mass, NULL)) ||
        (st = mlpv__scn_get_number(c, am, p, "suspension_stiffness", R | POS, 0,
                                   &a.suspension_stiffness, NULL)) ||
        (st = mlpv__scn_get_number(c, am, p, "suspension_damping", R | NN, 0, &a.suspension_damping,
                                   NULL)) ||
        (st = mlpv__scn_get_number(c, am, p, "tyre_stiffness", R | POS, 0, &a.tyre_stiffness, NULL)) ||
        (st = mlpv__scn_get_number(c, am, p, "tyre_damping", NN, 0, &a.tyre_damping, NULL)))
        return st;
    for (int k = 0; k < n; k++)
        if (!(loads[k] / c->gravity > a.axle_mass)) {
            char pa[160];
            mlpv__scn_path(pa, sizeof pa, p, "axle_mass");
            return mlpv__scn_fail(c, cJSON_GetObjectItemCaseSensitive(am, "axle_mass"), pa,
                                  "must be < the mass each axle carries (axle %d: load %g N / g "
                                  "= %g kg; the sprung mass is load / g - axle_mass; got %g)",
                                  k + 1, loads[k], loads[k] / c->gravity, a.axle_mass);
        }
    return mlpv__scn_wrap(c, v, P, mlpv_vehicle_train(out, n, offs, loads, c->gravity, &a, c->err));
}

/* One vehicle: its model's keys, then the motion. A vehicle must move: speed or
 * acceleration must be non-zero (a parked load has no crossing to simulate or analyse). */
mlpv_status mlpv__scn_build_vehicle(mlpv__scn_ctx *c, const cJSON *v, const char *P,
                                   mlpv_vehicle *out)
{
    mlpv_status st;
    const char *model;
    if ((st = mlpv__scn_check_object(c, v, P)) ||
        (st = mlpv__scn_get_string(c, v, P, "model", MLPV_SCN_REQUIRED, NULL, VEH_MODELS, NULL,
                                  &model)))
        return st;
    const char *const *keys = !strcmp(model, "force")         ? FORCE_KEYS
                              : !strcmp(model, "sprung_mass") ? SPRUNG_KEYS
                              : !strcmp(model, "quarter_car") ? QC_KEYS
                              : !strcmp(model, "half_car")    ? HC_KEYS
                              : !strcmp(model, "train")       ? TRAIN_KEYS
                                                              : SS_KEYS;
    char what[48];
    snprintf(what, sizeof what, "a %s", model);
    double x0, speed, acc;
    if ((st = mlpv__scn_check_keys(c, v, P, keys, NULL, what)) ||
        (st = mlpv__scn_get_number(c, v, P, "position", MLPV_SCN_REQUIRED, 0, &x0, NULL)) ||
        (st = mlpv__scn_get_number(c, v, P, "speed", MLPV_SCN_REQUIRED, 0, &speed, NULL)) ||
        (st = mlpv__scn_get_number(c, v, P, "acceleration", 0, 0, &acc, NULL)))
        return st;
    if (speed == 0 && acc == 0) {
        char p[160];
        mlpv__scn_path(p, sizeof p, P, "speed");
        return mlpv__scn_fail(c, cJSON_GetObjectItemCaseSensitive(v, "speed"), p,
                             "must not be 0 without an acceleration (the vehicle never moves)");
    }
    if (!strcmp(model, "force")) {
        double m;
        if ((st = mlpv__scn_get_number(c, v, P, "mass", MLPV_SCN_REQUIRED | MLPV_SCN_POSITIVE, 0, &m,
                                      NULL)))
            return st;
        st = mlpv__scn_wrap(c, v, P, mlpv_vehicle_force(out, m, c->err));
    } else if (!strcmp(model, "sprung_mass")) {
        st = build_sprung(c, v, P, out);
    } else if (!strcmp(model, "quarter_car")) {
        st = build_quarter(c, v, P, out);
    } else if (!strcmp(model, "half_car")) {
        st = build_half(c, v, P, out);
    } else if (!strcmp(model, "train")) {
        st = build_train(c, v, P, out);
    } else {
        st = build_state_space(c, v, P, out);
    }
    if (st) return st;
    return mlpv__scn_wrap(c, v, P, mlpv_vehicle_set_motion(out, x0, speed, acc, c->err));
}
