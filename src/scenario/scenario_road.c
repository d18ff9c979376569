/* Scenario road section: profiles, features, the tyre patch and table files. */
#include "scenario_impl.h"
#include "csv_table.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- road -------------------------------------------------------------------------- */

static const char *const PROFILES[] = {"smooth", "bump", "pothole", "iso8608", "table", NULL};
static const char *const SHAPES[] = {"cosine", "rectangular", NULL};
static const char *const CLASSES[] = {"A", "B", "C", "D", "E", "F", "G", "H", NULL};

/* The stretch an iso8608 profile covers: from the rearmost starting contact (or 0) to
 * the far end of the bridge (or the foremost starting contact), widened on both sides by
 * 10 m plus one second of travel at the highest speed (the simulation runs one second
 * past the last exit by default). The road is flat outside. */
static void road_range(const mlpv_vehicle *veh, int n, double L, double *from, double *to)
{
    double lo = 0, hi = L, vmax = 0;
    for (int i = 0; i < n; i++) {
        for (int k = 0; k < veh[i].nc; k++) {
            double x = mlpv_vehicle_contact_position(&veh[i], k, veh[i].position);
            if (x < lo) lo = x;
            if (x > hi) hi = x;
        }
        if (fabs(veh[i].speed) > vmax) vmax = fabs(veh[i].speed);
    }
    double margin = 10.0 + vmax * 1.0;
    *from = lo - margin;
    *to = hi + margin;
}

/* Table CSV: rows "x,h" (x ascending); blank lines and '#' comments skipped; one header
 * line (not a number) allowed before the data. */
static mlpv_status read_table(mlpv__scn_ctx *c, const cJSON *node, const char *P, const char *file,
                              mlpv_road *r)
{
    mlpv_status st = MLPV_OK;
    char full[2048];
    if ((st = mlpv__scn_full_path(c, node, P, file, full, sizeof full))) return st;
    double *x = NULL, *h = NULL;
    size_t n = 0, alloc = 0;
    int lineno = 0, header_ok = 1, got;
    mlpv__csv t;
    mlpv_error oe;
    mlpv_error_clear(&oe);
    if (mlpv__csv_open(&t, full, "road table", &oe)) return mlpv__scn_fail(c, node, P, "%s", oe.message);
    while ((got = mlpv__csv_next(&t, &oe)) > 0) {
        lineno = t.lineno;
        char *e;
        (void)strtod(t.field[0], &e);
        if (e == t.field[0] && header_ok) { /* one header row allowed before the numbers */
            header_ok = 0;
            continue;
        }
        header_ok = 0;
        double xv, hv;
        if (t.nf != 2 || !mlpv__csv_number(t.field[0], &xv) || !mlpv__csv_number(t.field[1], &hv))
            goto bad_row;
        if (!isfinite(xv) || !isfinite(hv)) {
            st = mlpv__scn_fail(c, node, P, "%s:%d: x and h must be finite", full, lineno);
            goto done;
        }
        if (n && !(xv > x[n - 1])) {
            st = mlpv__scn_fail(c, node, P, "%s:%d: x must increase (got %g after %g)", full, lineno,
                               xv, x[n - 1]);
            goto done;
        }
        if (n == alloc) {
            size_t na = alloc ? 2 * alloc : 256;
            double *nx = realloc(x, na * sizeof *nx);
            if (nx) x = nx;
            double *nh = nx ? realloc(h, na * sizeof *nh) : NULL;
            if (nh) h = nh;
            if (!nx || !nh) {
                st = MLPV_FAIL(c->err, MLPV_ENOMEM, "road table");
                goto done;
            }
            alloc = na;
        }
        x[n] = xv;
        h[n] = hv;
        n++;
        continue;
    bad_row:
        st = mlpv__scn_fail(c, node, P, "%s:%d: expected two numbers x,h", full, lineno);
        goto done;
    }
    if (got < 0) {
        st = mlpv__scn_fail(c, node, P, "%s", oe.message);
        goto done;
    }
    if (n < 2) {
        st = mlpv__scn_fail(c, node, P, "%s: needs at least two rows x,h (got %zu)", full, n);
        goto done;
    }
    if (n > INT_MAX) {
        st = mlpv__scn_fail(c, node, P, "%s: too many rows", full);
        goto done;
    }
    st = mlpv__scn_wrap(c, node, P, mlpv_road_add_table(r, (int)n, x, h, c->err));
done:
    mlpv__csv_close(&t);
    free(x);
    free(h);
    return st;
}

/* One profile object (the road itself when top, else an element of features). */
static mlpv_status add_profile(mlpv__scn_ctx *c, mlpv_road *r, const cJSON *obj, const char *P,
                               int top, const double range[2])
{
    const int R = MLPV_SCN_REQUIRED, POS = MLPV_SCN_POSITIVE;
    mlpv_status st;
    const char *prof;
    if ((st = mlpv__scn_check_object(c, obj, P)) ||
        (st = mlpv__scn_get_string(c, obj, P, "profile", top ? 0 : R, "smooth", PROFILES, NULL,
                                  &prof)))
        return st;
    const char *keys[16];
    int nk = 0;
    keys[nk++] = "profile";
    if (top) keys[nk++] = "patch", keys[nk++] = "features";
    int bump = !strcmp(prof, "bump") || !strcmp(prof, "pothole");
    int iso = !strcmp(prof, "iso8608"), table = !strcmp(prof, "table");
    if (bump) keys[nk++] = "at", keys[nk++] = "length", keys[nk++] = "height", keys[nk++] = "shape";
    if (iso)
        keys[nk++] = "class", keys[nk++] = "seed", keys[nk++] = "n0", keys[nk++] = "waviness",
        keys[nk++] = "band";
    if (table) keys[nk++] = "file";
    keys[nk] = NULL;
    char what[48];
    snprintf(what, sizeof what, "a %s road", prof);
    if ((st = mlpv__scn_check_keys(c, obj, P, keys, NULL, what))) return st;

    if (bump) {
        double at, len, height;
        const char *shape;
        if ((st = mlpv__scn_get_number(c, obj, P, "at", R, 0, &at, NULL)) ||
            (st = mlpv__scn_get_number(c, obj, P, "length", R | POS, 0, &len, NULL)) ||
            (st = mlpv__scn_get_number(c, obj, P, "height", R | POS, 0, &height, NULL)) ||
            (st = mlpv__scn_get_string(c, obj, P, "shape", 0, "cosine", SHAPES, NULL, &shape)))
            return st;
        mlpv_road_shape sh =
            !strcmp(shape, "rectangular") ? MLPV_SHAPE_RECTANGULAR : MLPV_SHAPE_COSINE;
        return mlpv__scn_wrap(
            c, obj, P,
            mlpv_road_add_bump(r, at, len, height, !strcmp(prof, "bump") ? 1 : -1, sh, c->err));
    }
    if (iso) {
        const char *cls;
        long seed;
        double n0, wav, band[2] = {0.01, 4.0};
#if LONG_MAX > 9007199254740992
        const long seed_max = 9007199254740992L; /* 2^53: exact in a JSON number */
#else
        const long seed_max = LONG_MAX;
#endif
        if ((st = mlpv__scn_get_string(c, obj, P, "class", R, NULL, CLASSES, NULL, &cls)) ||
            (st = mlpv__scn_get_int(c, obj, P, "seed", R, 0, seed_max, 0, &seed)) ||
            (st = mlpv__scn_get_number(c, obj, P, "n0", POS, 0.1, &n0, NULL)) ||
            (st = mlpv__scn_get_number(c, obj, P, "waviness", POS, 2.0, &wav, NULL)))
            return st;
        const cJSON *bd = cJSON_GetObjectItemCaseSensitive(obj, "band");
        if (bd) {
            char p[160];
            mlpv__scn_path(p, sizeof p, P, "band");
            if ((st = mlpv__scn_check_array(c, bd, p))) return st;
            if (cJSON_GetArraySize(bd) != 2)
                return mlpv__scn_fail(c, bd, p, "must be [lo, hi] (cycles/m)");
            for (int i = 0; i < 2; i++) {
                char pi[160];
                mlpv__scn_path_index(pi, sizeof pi, p, i);
                if ((st = mlpv__scn_check_number(c, cJSON_GetArrayItem(bd, i), pi, POS, &band[i])))
                    return st;
            }
            if (!(band[1] > band[0]))
                return mlpv__scn_fail(c, bd, p, "must be [lo, hi] with lo < hi (got [%g, %g])",
                                     band[0], band[1]);
        }
        return mlpv__scn_wrap(c, obj, P,
                             mlpv_road_add_iso8608(r, cls[0], (unsigned long long)seed, n0, wav,
                                                   band[0], band[1], range[0], range[1], c->err));
    }
    if (table) {
        const char *file;
        char p[160];
        mlpv__scn_path(p, sizeof p, P, "file");
        if ((st = mlpv__scn_get_string(c, obj, P, "file", R, NULL, NULL, NULL, &file))) return st;
        const cJSON *fn = cJSON_GetObjectItemCaseSensitive(obj, "file");
        if (!file[0]) return mlpv__scn_fail(c, fn, p, "must not be empty");
        return read_table(c, fn, p, file, r);
    }
    return MLPV_OK; /* smooth */
}

/* road: {profile, its keys, patch (tyre patch length, m, default 0.24, 0 disables),
 * features: [profile objects, summed]}; absent: smooth. */
mlpv_status mlpv__scn_build_road(mlpv__scn_ctx *c, const cJSON *root, const mlpv_vehicle *veh,
                                int nveh, double L, mlpv_road **out)
{
    const char *P = "road";
    mlpv_status st;
    mlpv_road *r = NULL;
    double patch = 0.24, range[2];
    road_range(veh, nveh, L, &range[0], &range[1]);
    const cJSON *rd = cJSON_GetObjectItemCaseSensitive(root, P);
    if (rd) {
        if ((st = mlpv__scn_check_object(c, rd, P)) ||
            (st = mlpv__scn_get_number(c, rd, P, "patch", MLPV_SCN_NONNEG, 0.24, &patch, NULL)))
            return st;
    }
    if ((st = mlpv__scn_wrap(c, rd, P, mlpv_road_create(patch, &r, c->err)))) return st;
    if (rd) {
        if ((st = add_profile(c, r, rd, P, 1, range))) goto fail;
        const cJSON *fe = cJSON_GetObjectItemCaseSensitive(rd, "features");
        if (fe) {
            if ((st = mlpv__scn_check_array(c, fe, "road.features"))) goto fail;
            int i = 0;
            for (const cJSON *e = fe->child; e; e = e->next, i++) {
                char p[160];
                mlpv__scn_path_index(p, sizeof p, "road.features", i);
                if ((st = add_profile(c, r, e, p, 0, range))) goto fail;
            }
        }
    }
    *out = r;
    return MLPV_OK;
fail:
    mlpv_road_free(r);
    return st;
}
