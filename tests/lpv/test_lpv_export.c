/* The gridded LPV export: JSON (read back with cJSON) and MAT (read back with matio) against
 * mlpv_lpv_frozen at the same points, bit for bit, with names and grids; a speed axis in
 * position-major order; bad paths, unknown extensions and unwritable folders fail with a
 * message and leave no file behind. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cjson/cJSON.h>
#include <cmocka.h>
#include <dirent.h>
#include <math.h>
#include <matio.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mlpv/analyze.h"
#include "mlpv/lpv_export.h"

/* Quotes, a backslash and a non-ASCII letter: JSON escaping and MAT's UTF-16. */
#define NAME "span \"A\" \\ \xc3\xa9"

static const char *const IN[] = {"d", "road"};
static const char *const OUT[] = {"w@5", "a@10", "W", "susp"};

/* 4-mode bridge; a quarter car with tyre damping (D != 0 for W), a sprung mass behind it. */
static mlpv_plant *make_plant(void)
{
    mlpv_error e;
    mlpv_continuum *c = NULL;
    double z = 0.02;
    assert_int_equal(mlpv_continuum_simply_supported(20, 1e4, 0, 2.0, &z, 1, 4, &c, &e), 0);
    mlpv_vehicle *v = calloc(2, sizeof *v);
    assert_non_null(v);
    assert_int_equal(mlpv_vehicle_quarter_car(&v[0], 4000, 500, 3e5, 1.2e4, 2e6, 500, &e), 0);
    assert_int_equal(mlpv_vehicle_sprung_mass_freq(&v[1], 2e4, 3, 0.1, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(&v[0], 0.0, 20, 0.5, &e), 0);
    assert_int_equal(mlpv_vehicle_set_motion(&v[1], -9.0, 20, 0.5, &e), 0);
    mlpv_plant *p = NULL;
    assert_int_equal(mlpv_plant_create(c, v, 2, NULL, 9.81, MLPV_CONTACT_BILATERAL, &p, &e), 0);
    return p;
}

static char tmpdir[64];

static int setup(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/mlpv_lpv_export_XXXXXX");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    DIR *d = opendir(tmpdir);
    if (d) {
        struct dirent *de;
        char f[512];
        while ((de = readdir(d)))
            if (strcmp(de->d_name, ".") && strcmp(de->d_name, ".."))
                snprintf(f, sizeof f, "%s/%s", tmpdir, de->d_name), unlink(f);
        closedir(d);
    }
    chmod(tmpdir, 0700);
    rmdir(tmpdir);
    return 0;
}

/* Entries of dir other than . and .. (temporary files count). */
static int count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    struct dirent *de;
    while ((de = readdir(d)))
        n += strcmp(de->d_name, ".") && strcmp(de->d_name, "..");
    closedir(d);
    return n;
}

static int same_bits(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

/* The reference at point k of the grid, as the library defines it. */
typedef struct {
    double X, V, time, zeta[8], zetadot[8];
    mlpv_ss sys;
} ref_point;

static void ref_at(const mlpv_plant *p, const mlpv_lpv_channels *ch, double X, double V,
                   ref_point *r)
{
    mlpv_error e;
    memset(r, 0, sizeof *r);
    assert_true(p->ncontacts <= 8);
    r->X = X, r->V = V;
    assert_int_equal(mlpv_analyze_contacts(p, X, V, r->zeta, r->zetadot, &r->time, &e), 0);
    assert_int_equal(mlpv_lpv_frozen(p, ch, r->zeta, r->zetadot, &r->sys, &e), 0);
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc((size_t)n + 1);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
    buf[n] = '\0';
    fclose(f);
    return buf;
}

static const cJSON *jget(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!v) fail_msg("JSON key %s missing", key);
    return v;
}

static void check_json_names(const cJSON *root, const char *key, const char (*names)[MLPV_NAME_LEN],
                             int n)
{
    const cJSON *a = jget(root, key);
    assert_int_equal(cJSON_GetArraySize(a), n);
    for (int i = 0; i < n; i++)
        assert_string_equal(cJSON_GetArrayItem(a, i)->valuestring, names[i]);
}

static void check_json_matrix(const cJSON *M, const mlpv_mat *ref)
{
    assert_int_equal(cJSON_GetArraySize(M), ref->rows);
    for (int i = 0; i < ref->rows; i++) {
        const cJSON *row = cJSON_GetArrayItem(M, i);
        assert_int_equal(cJSON_GetArraySize(row), ref->cols);
        for (int j = 0; j < ref->cols; j++) {
            const cJSON *x = cJSON_GetArrayItem(row, j);
            assert_true(cJSON_IsNumber(x));
            if (!same_bits(x->valuedouble, MLPV_AT(ref, i, j)))
                fail_msg("(%d,%d): %.17g read back, %.17g expected", i, j, x->valuedouble,
                         MLPV_AT(ref, i, j));
        }
    }
}

static void check_json(const char *path, const ref_point *r, int np, const double *pos, int npos,
                       const double *speeds, int nspeeds, int m)
{
    char *text = slurp(path);
    cJSON *root = cJSON_Parse(text);
    assert_non_null(root);
    assert_string_equal(jget(root, "format")->valuestring, MLPV_LPV_FORMAT);
    assert_int_equal(jget(root, "format_version")->valueint, MLPV_LPV_FORMAT_VERSION);
    assert_string_equal(jget(root, "name")->valuestring, NAME);
    assert_string_equal(jget(root, "realization")->valuestring, MLPV_LPV_REALIZATION);
    const mlpv_ss *s0 = &r[0].sys;
    assert_int_equal(jget(root, "npoints")->valueint, np);
    assert_int_equal(jget(root, "nx")->valueint, s0->nx);
    assert_int_equal(jget(root, "nu")->valueint, s0->nu);
    assert_int_equal(jget(root, "ny")->valueint, s0->ny);
    assert_int_equal(jget(root, "ncontacts")->valueint, m);
    check_json_names(root, "states", (const char(*)[MLPV_NAME_LEN])s0->xname, s0->nx);
    check_json_names(root, "inputs", (const char(*)[MLPV_NAME_LEN])s0->uname, s0->nu);
    check_json_names(root, "outputs", (const char(*)[MLPV_NAME_LEN])s0->yname, s0->ny);
    const cJSON *g = jget(root, "grid"), *gp = jget(g, "positions"), *gs = jget(g, "speeds");
    assert_int_equal(cJSON_GetArraySize(gp), npos);
    assert_int_equal(cJSON_GetArraySize(gs), nspeeds);
    for (int i = 0; i < npos; i++)
        assert_true(same_bits(cJSON_GetArrayItem(gp, i)->valuedouble, pos[i]));
    for (int i = 0; i < nspeeds; i++)
        assert_true(same_bits(cJSON_GetArrayItem(gs, i)->valuedouble, speeds[i]));
    const cJSON *jsp = cJSON_GetObjectItemCaseSensitive(root, "speed");
    assert_true(nspeeds ? jsp != NULL : jsp == NULL);
    const char *keys[] = {"A", "B", "C", "D"};
    for (int k = 0; k < np; k++) {
        assert_true(same_bits(cJSON_GetArrayItem(jget(root, "position"), k)->valuedouble, r[k].X));
        if (nspeeds) assert_true(same_bits(cJSON_GetArrayItem(jsp, k)->valuedouble, r[k].V));
        assert_true(same_bits(cJSON_GetArrayItem(jget(root, "time"), k)->valuedouble, r[k].time));
        const cJSON *z = cJSON_GetArrayItem(jget(root, "zeta"), k);
        const cJSON *zd = cJSON_GetArrayItem(jget(root, "zetadot"), k);
        assert_int_equal(cJSON_GetArraySize(z), m);
        for (int j = 0; j < m; j++) {
            assert_true(same_bits(cJSON_GetArrayItem(z, j)->valuedouble, r[k].zeta[j]));
            assert_true(same_bits(cJSON_GetArrayItem(zd, j)->valuedouble, r[k].zetadot[j]));
        }
        const mlpv_mat *M[] = {&r[k].sys.A, &r[k].sys.B, &r[k].sys.C, &r[k].sys.D};
        for (int q = 0; q < 4; q++) {
            const cJSON *stack = jget(root, keys[q]);
            assert_int_equal(cJSON_GetArraySize(stack), np);
            check_json_matrix(cJSON_GetArrayItem(stack, k), M[q]);
        }
    }
    cJSON_Delete(root);
    free(text);
}

/* A MAT char array as UTF-16 code units widened to unsigned (n returned). */
static int mat_units(const matvar_t *v, unsigned *u, int cap)
{
    assert_non_null(v);
    assert_int_equal(v->class_type, MAT_C_CHAR);
    assert_int_equal(v->rank, 2);
    int n = (int)(v->dims[0] * v->dims[1]);
    assert_true(n <= cap);
    for (int i = 0; i < n; i++) {
        if (v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16)
            u[i] = ((const uint16_t *)v->data)[i];
        else
            u[i] = ((const unsigned char *)v->data)[i];
    }
    return n;
}

static void check_mat_string(const matvar_t *v, const char *ascii_or_latin1, int len)
{
    unsigned u[256];
    int n = mat_units(v, u, 256);
    assert_int_equal(n, len);
    for (int i = 0; i < n; i++)
        assert_int_equal(u[i], (unsigned char)ascii_or_latin1[i]);
}

static matvar_t *mat_read(mat_t *mat, const char *name)
{
    matvar_t *v = Mat_VarRead(mat, name);
    if (!v) fail_msg("MAT variable %s missing", name);
    return v;
}

static void check_mat_double(mat_t *mat, const char *name, size_t d0, size_t d1, size_t d2,
                             const double *expect)
{
    matvar_t *v = mat_read(mat, name);
    assert_int_equal(v->class_type, MAT_C_DOUBLE);
    assert_int_equal(v->rank, d2 ? 3 : 2);
    assert_int_equal(v->dims[0], d0);
    assert_int_equal(v->dims[1], d1);
    if (d2) assert_int_equal(v->dims[2], d2);
    size_t n = d0 * d1 * (d2 ? d2 : 1);
    for (size_t i = 0; i < n; i++)
        if (!same_bits(((const double *)v->data)[i], expect[i]))
            fail_msg("%s[%zu]: %.17g read back, %.17g expected", name, i,
                     ((const double *)v->data)[i], expect[i]);
    Mat_VarFree(v);
}

static void check_mat_names(mat_t *mat, const char *name, const char (*names)[MLPV_NAME_LEN], int n)
{
    matvar_t *v = mat_read(mat, name);
    assert_int_equal(v->class_type, MAT_C_CELL);
    assert_int_equal(v->dims[0], (size_t)n);
    assert_int_equal(v->dims[1], 1);
    for (int i = 0; i < n; i++)
        check_mat_string(Mat_VarGetCell(v, i), names[i], (int)strlen(names[i]));
    Mat_VarFree(v);
}

static void check_mat(const char *path, const ref_point *r, int np, const double *pos, int npos,
                      const double *speeds, int nspeeds, int m)
{
    mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
    assert_non_null(mat);
    assert_int_equal(Mat_GetVersion(mat), MAT_FT_MAT5);
    const mlpv_ss *s0 = &r[0].sys;
    int nx = s0->nx, nu = s0->nu, ny = s0->ny;
    matvar_t *v = mat_read(mat, "format");
    check_mat_string(v, MLPV_LPV_FORMAT, (int)strlen(MLPV_LPV_FORMAT));
    Mat_VarFree(v);
    v = mat_read(mat, "realization");
    check_mat_string(v, MLPV_LPV_REALIZATION, (int)strlen(MLPV_LPV_REALIZATION));
    Mat_VarFree(v);
    v = mat_read(mat, "name"); /* U+00E9 is one UTF-16 unit, 0xE9 */
    check_mat_string(v, "span \"A\" \\ \xe9", 12);
    Mat_VarFree(v);
    double one = MLPV_LPV_FORMAT_VERSION, dn[5] = {np, nx, nu, ny, m};
    check_mat_double(mat, "format_version", 1, 1, 0, &one);
    const char *dnames[] = {"npoints", "nx", "nu", "ny", "ncontacts"};
    for (int i = 0; i < 5; i++)
        check_mat_double(mat, dnames[i], 1, 1, 0, &dn[i]);
    check_mat_names(mat, "states", (const char(*)[MLPV_NAME_LEN])s0->xname, nx);
    check_mat_names(mat, "inputs", (const char(*)[MLPV_NAME_LEN])s0->uname, nu);
    check_mat_names(mat, "outputs", (const char(*)[MLPV_NAME_LEN])s0->yname, ny);
    check_mat_double(mat, "positions", (size_t)npos, 1, 0, pos);
    check_mat_double(mat, "speeds", (size_t)nspeeds, 1, 0, speeds);
    double *buf = calloc((size_t)np * (nx * nx + 16), sizeof *buf);
    assert_non_null(buf);
    for (int k = 0; k < np; k++)
        buf[k] = r[k].X, buf[np + k] = r[k].V, buf[2 * np + k] = r[k].time;
    check_mat_double(mat, "position", (size_t)np, 1, 0, buf);
    if (nspeeds)
        check_mat_double(mat, "speed", (size_t)np, 1, 0, buf + np);
    else
        assert_null(Mat_VarReadInfo(mat, "speed"));
    check_mat_double(mat, "time", (size_t)np, 1, 0, buf + 2 * np);
    for (int k = 0; k < np; k++) /* npoints x m, column-major */
        for (int j = 0; j < m; j++) {
            buf[k + (size_t)j * np] = r[k].zeta[j];
            buf[np * m + k + (size_t)j * np] = r[k].zetadot[j];
        }
    check_mat_double(mat, "zeta", (size_t)np, (size_t)m, 0, buf);
    check_mat_double(mat, "zetadot", (size_t)np, (size_t)m, 0, buf + np * m);
    const char *keys[] = {"A", "B", "C", "D"};
    for (int q = 0; q < 4; q++) { /* M(:,:,k) is point k */
        const mlpv_mat *M0 = q == 0 ? &s0->A : q == 1 ? &s0->B : q == 2 ? &s0->C : &s0->D;
        int rows = M0->rows, cols = M0->cols;
        for (int k = 0; k < np; k++) {
            const mlpv_mat *M = q == 0   ? &r[k].sys.A
                                : q == 1 ? &r[k].sys.B
                                : q == 2 ? &r[k].sys.C
                                         : &r[k].sys.D;
            for (int j = 0; j < cols; j++)
                for (int i = 0; i < rows; i++)
                    buf[i + (size_t)j * rows + (size_t)k * rows * cols] = MLPV_AT(M, i, j);
        }
        check_mat_double(mat, keys[q], (size_t)rows, (size_t)cols, (size_t)np, buf);
    }
    free(buf);
    Mat_Close(mat);
}

static void export_and_check(const double *pos, int npos, const double *speeds, int nspeeds,
                             const char *tag)
{
    mlpv_plant *p = make_plant();
    mlpv_lpv_channels ch;
    mlpv_error e;
    assert_int_equal(mlpv_lpv_channels_parse(p, IN, 2, OUT, 4, &ch, &e), 0);
    int ns = nspeeds ? nspeeds : 1, np = npos * ns, m = p->ncontacts;
    ref_point *r = calloc((size_t)np, sizeof *r);
    assert_non_null(r);
    for (int k = 0; k < np; k++) /* position-major */
        ref_at(p, &ch, pos[k / ns], nspeeds ? speeds[k % ns] : 0, &r[k]);
    if (!nspeeds)
        for (int k = 0; k < np; k++)
            r[k].V = NAN;
    mlpv_lpv_grid g = {npos, pos, nspeeds, speeds};
    char json[128], mat[128];
    snprintf(json, sizeof json, "%s/%s.json", tmpdir, tag);
    snprintf(mat, sizeof mat, "%s/%s.MAT", tmpdir, tag); /* extensions are case-insensitive */
    int before = count_entries(tmpdir);
    assert_int_equal(mlpv_lpv_export(p, &ch, &g, NAME, json, &e), 0);
    assert_int_equal(mlpv_lpv_export(p, &ch, &g, NAME, mat, &e), 0);
    assert_int_equal(count_entries(tmpdir), before + 2); /* no temporary file left */
    struct stat st;
    assert_int_equal(stat(json, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0644);
    check_json(json, r, np, pos, npos, speeds, nspeeds, m);
    check_mat(mat, r, np, pos, npos, speeds, nspeeds, m);
    print_message("%s: %d points, %d states, %d inputs, %d outputs: JSON and MAT bit-exact\n", tag,
                  np, r[0].sys.nx, r[0].sys.nu, r[0].sys.ny);
    for (int k = 0; k < np; k++)
        mlpv_ss_clear(&r[k].sys);
    free(r);
    mlpv_lpv_channels_clear(&ch);
    mlpv_plant_free(p);
}

/* Three positions on the vehicles' own trajectories: before the span, on it, beyond. */
static void test_three_points(void **state)
{
    (void)state;
    const double pos[] = {-2.0, 7.3, 31.0};
    export_and_check(pos, 3, NULL, 0, "traj");
}

/* Two positions x three speeds: position-major, the speed axis per point. */
static void test_speed_axis(void **state)
{
    (void)state;
    const double pos[] = {4.0, 12.5}, sp[] = {10.0, 22.5, 35.0};
    export_and_check(pos, 2, sp, 3, "speeds");
}

static void expect_fail(const mlpv_plant *p, const mlpv_lpv_channels *ch, const mlpv_lpv_grid *g,
                        const char *path, mlpv_status want, const char *in_message)
{
    mlpv_error e;
    mlpv_error_clear(&e);
    mlpv_status s = mlpv_lpv_export(p, ch, g, "x", path, &e);
    if (s != want) fail_msg("%s: status %d (%s), expected %d", path, s, e.message, want);
    assert_true(e.message[0] != '\0');
    if (in_message && !strstr(e.message, in_message))
        fail_msg("%s: message '%s' lacks '%s'", path, e.message, in_message);
    print_message("%s: %s\n", path, e.message);
    assert_int_not_equal(access(path, F_OK), 0);
}

static void test_errors(void **state)
{
    (void)state;
    mlpv_plant *p = make_plant();
    mlpv_lpv_channels ch;
    mlpv_error e;
    assert_int_equal(mlpv_lpv_channels_parse(p, IN, 2, OUT, 4, &ch, &e), 0);
    const double pos[] = {0, 5, 10}, bad_speed[] = {-1};
    mlpv_lpv_grid g = {3, pos, 0, NULL};
    char path[256], sub[200];
    int before = count_entries(tmpdir);
    snprintf(path, sizeof path, "%s/plant.csv", tmpdir);
    expect_fail(p, &ch, &g, path, MLPV_EINVAL, "unknown file type");
    snprintf(path, sizeof path, "%s/json", tmpdir);
    expect_fail(p, &ch, &g, path, MLPV_EINVAL, "unknown file type");
    snprintf(path, sizeof path, "%s/no_such_folder/plant.json", tmpdir);
    expect_fail(p, &ch, &g, path, MLPV_EIO, "no_such_folder/plant.json");
    snprintf(path, sizeof path, "%s/no_such_folder/plant.mat", tmpdir);
    expect_fail(p, &ch, &g, path, MLPV_EIO, "no_such_folder/plant.mat");
    expect_fail(p, &ch, &g, "", MLPV_EINVAL, NULL);
    /* /proc refuses new files even for root */
    expect_fail(p, &ch, &g, "/proc/mlpv_lpv_export_test.json", MLPV_EIO, NULL);
    expect_fail(p, &ch, &g, "/proc/mlpv_lpv_export_test.mat", MLPV_EIO, NULL);
    /* a read-only folder (root writes anyway: then only the message-free success is seen) */
    snprintf(sub, sizeof sub, "%s/ro", tmpdir);
    assert_int_equal(mkdir(sub, 0500), 0);
    if (geteuid() != 0) {
        snprintf(path, sizeof path, "%s/plant.json", sub);
        expect_fail(p, &ch, &g, path, MLPV_EIO, "Permission denied");
        snprintf(path, sizeof path, "%s/plant.mat", sub);
        expect_fail(p, &ch, &g, path, MLPV_EIO, "Permission denied");
        assert_int_equal(count_entries(sub), 0);
    }
    assert_int_equal(rmdir(sub), 0);
    /* a failed export keeps the previous good file */
    snprintf(path, sizeof path, "%s/keep.json", tmpdir);
    assert_int_equal(mlpv_lpv_export(p, &ch, &g, "good", path, &e), 0);
    char *good = slurp(path);
    mlpv_lpv_grid bad = {3, pos, 1, bad_speed};
    assert_int_equal(mlpv_lpv_export(p, &ch, &bad, "bad", path, &e), MLPV_EINVAL);
    char *after = slurp(path);
    assert_string_equal(good, after);
    free(good), free(after);
    unlink(path);
    assert_int_equal(count_entries(tmpdir), before); /* no temporary file anywhere */
    mlpv_lpv_grid empty = {0, pos, 0, NULL};
    snprintf(path, sizeof path, "%s/empty.json", tmpdir);
    expect_fail(p, &ch, &empty, path, MLPV_EINVAL, "no position");
    mlpv_lpv_table t;
    assert_int_equal(mlpv_lpv_sample(NULL, &ch, &g, &t, &e), MLPV_EINVAL);
    mlpv_lpv_table_clear(&t);
    mlpv_lpv_table_clear(NULL);
    mlpv_lpv_channels_clear(&ch);
    mlpv_plant_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_three_points),
        cmocka_unit_test(test_speed_axis),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
