/* Result files written atomically (temporary file, then rename) and the simulation
 * summary behind simulate.json. */
#include "mlpv/report.h"
#include "afile.h"
#include "util.h"

#include "mlpv/continuum.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

mlpv_status mlpv_report_mkdir(const char *dir, mlpv_error *err)
{
    if (!dir || !dir[0]) return MLPV_FAIL(err, MLPV_EINVAL, "directory name is empty");
    char buf[1024];
    if (strlen(dir) >= sizeof buf) return MLPV_FAIL(err, MLPV_EINVAL, "directory name is too long");
    strcpy(buf, dir);
    for (char *p = buf + 1;; p++) {
        if (*p != '/' && *p != '\0') continue;
        char save = *p;
        *p = '\0';
        struct stat st;
        if (stat(buf, &st) == 0) {
            if (!S_ISDIR(st.st_mode))
                return MLPV_FAIL(err, MLPV_EIO, "%s: exists and is not a directory", buf);
        } else if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
            return MLPV_FAIL(err, MLPV_EIO, "cannot create directory %s: %s", buf, strerror(errno));
        }
        *p = save;
        if (save == '\0') break;
        while (p[1] == '/')
            p++;
        if (p[1] == '\0') break;
    }
    return MLPV_OK;
}

mlpv_status mlpv__afile_open(mlpv__afile *a, const char *dir, const char *name, mlpv_error *err)
{
    if (!a || !dir || !name || !name[0] || strchr(name, '/'))
        return MLPV_FAIL(err, MLPV_EINVAL, "bad output file name");
    memset(a, 0, sizeof *a);
    a->slot = -1;
    int n1 = snprintf(a->final, sizeof a->final, "%s/%s", dir, name);
    int n2 = snprintf(a->tmp, sizeof a->tmp, "%s/.%s.tmp.XXXXXX", dir, name);
    if (n1 < 0 || n2 < 0 || (size_t)n1 >= sizeof a->final || (size_t)n2 >= sizeof a->tmp)
        return MLPV_FAIL(err, MLPV_EINVAL, "output path is too long");
    a->slot = -1;
    int fd = mkstemp(a->tmp);
    if (fd < 0) {
        mlpv_status s = MLPV_FAIL(err, MLPV_EIO, "cannot create %s: %s", a->final, strerror(errno));
        a->tmp[0] = '\0';
        return s;
    }
    a->slot = mlpv__tmp_register(a->tmp);
    (void)fchmod(fd, 0644); /* mkstemp makes 0600; results are meant to be shared */
    a->f = fdopen(fd, "w");
    if (!a->f) {
        mlpv_status s = MLPV_FAIL(err, MLPV_EIO, "cannot open %s: %s", a->tmp, strerror(errno));
        close(fd);
        unlink(a->tmp);
        mlpv__tmp_release(a->slot);
        a->tmp[0] = '\0', a->slot = -1;
        return s;
    }
    return MLPV_OK;
}

void mlpv__afile_abort(mlpv__afile *a)
{
    if (!a) return;
    if (a->f) fclose(a->f);
    a->f = NULL;
    if (a->tmp[0]) unlink(a->tmp);
    if (a->tmp[0]) mlpv__tmp_release(a->slot);
    a->tmp[0] = '\0', a->slot = -1;
}

mlpv_status mlpv__afile_commit(mlpv__afile *a, mlpv_error *err)
{
    if (!a || !a->f) return MLPV_FAIL(err, MLPV_EINVAL, "file is not open");
    int bad = ferror(a->f) || fflush(a->f) != 0;
    int e = errno;
    if (fclose(a->f) != 0 && !bad) bad = 1, e = errno;
    a->f = NULL;
    if (bad) {
        mlpv_status s = MLPV_FAIL(err, MLPV_EIO, "cannot write %s: %s", a->final, strerror(e));
        mlpv__afile_abort(a);
        return s;
    }
    mlpv__tmp_stage_note(a->final); /* before the rename: a signal in between finds it */
    if (rename(a->tmp, a->final) != 0) {
        mlpv_status s =
            MLPV_FAIL(err, MLPV_EIO, "cannot rename onto %s: %s", a->final, strerror(errno));
        mlpv__afile_abort(a);
        return s;
    }
    mlpv__tmp_release(a->slot);
    a->tmp[0] = '\0', a->slot = -1;
    return MLPV_OK;
}

mlpv_status mlpv_report_write_text(const char *dir, const char *name, const char *text,
                                   mlpv_error *err)
{
    mlpv__afile a;
    mlpv_status s = mlpv__afile_open(&a, dir, name, err);
    if (s) return s;
    fputs(text ? text : "", a.f);
    return mlpv__afile_commit(&a, err);
}

void mlpv__report_point_label(char *buf, size_t size, const char *prefix, double x)
{
    snprintf(buf, size, "%s@%g", prefix, x);
}

void mlpv_sim_summary_clear(mlpv_sim_summary *sum)
{
    if (!sum) return;
    free(sum->max_w), free(sum->min_w), free(sum->max_W), free(sum->min_W);
    free(sum->max_dynamic_force), free(sum->static_force), free(sum->w_mid),
        free(sum->w_static_mid);
    free(sum->max_abs_a), free(sum->max_body_acc), free(sum->t_max_body_acc),
        free(sum->body_state), free(sum->max_actuator_force);
    memset(sum, 0, sizeof *sum);
}

static void warn(mlpv_sim_summary *sum, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void warn(mlpv_sim_summary *sum, const char *fmt, ...)
{
    if (sum->nwarnings >= MLPV_SIM_MAX_WARNINGS) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(sum->warnings[sum->nwarnings++], sizeof sum->warnings[0], fmt, ap);
    va_end(ap);
}

/* The warnings of mlpv_sim_summary (report.h), from the contact positions of the rows. */
static void find_warnings(const mlpv_plant *p, const mlpv_sim_result *res, mlpv_sim_summary *sum)
{
    int m = res->ncontacts, nt = res->nt;
    double L = p->cont->length;
    for (int v = 0; v < p->nveh; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        if (mlpv_vehicle_parked(veh)) continue; /* an actuator */
        if (fabs(veh->speed) > 150)
            warn(sum, "vehicle %d: speed %g m/s is above 150 m/s (%g km/h): was it given in km/h?",
                 v + 1, veh->speed, 3.6 * veh->speed);
        int on = 0, at_end = 0;
        for (int j = 0; j < m; j++) {
            if (p->contact_veh[j] != v) continue;
            for (int r = 0; r < nt && !on; r++) {
                double z = res->zeta[(size_t)r * m + j];
                on = z >= 0 && z <= L;
            }
            double ze = res->zeta[(size_t)(nt - 1) * m + j];
            at_end |= ze > 0 && ze < L;
        }
        if (!on)
            warn(sum, "vehicle %d never reaches the span [0, %g] m during the run: check its "
                      "position and the direction of its speed", v + 1, L);
        if (at_end)
            warn(sum, "vehicle %d is still on the span at the end (t = %g s): the peaks and the "
                      "DAF are of a truncated run (give a longer simulate.duration)", v + 1,
                 res->t[nt - 1]);
    }
    if (sum->rail && !sum->modes.enough) {
        const mlpv_en1991_modes *md = &sum->modes;
        if (md->kept < 3)
            warn(sum, "bridge modes: %d kept, but EN 1991-2 asks for modes up to max(30 Hz, "
                      "1.5 n0, n3), the third mode included: give bridge.modes >= 3 (and enough "
                      "to pass %g Hz)", md->kept, md->cutoff);
        else
            warn(sum, "bridge modes: the %d kept reach %g Hz, below EN 1991-2's cut-off max(30 "
                      "Hz, 1.5 n0, n3) = %g Hz (n0 = %g Hz): the deck acceleration misses modes; "
                      "give more bridge.modes", md->kept, md->highest, md->cutoff, md->n0);
    }
    double *lo = malloc(2 * sizeof(double) * (size_t)(p->nveh ? p->nveh : 1));
    if (!lo) return; /* the overlap warning only: the run's results are complete */
    double *hi = lo + p->nveh;
    for (int v = 0; v < p->nveh; v++) lo[v] = INFINITY, hi[v] = -INFINITY;
    for (int j = 0; j < m; j++) { /* each vehicle's contacts at t = 0 */
        int v = p->contact_veh[j];
        lo[v] = fmin(lo[v], res->zeta[j]), hi[v] = fmax(hi[v], res->zeta[j]);
    }
    for (int v = 0; v < p->nveh; v++)
        for (int u = v + 1; u < p->nveh; u++)
            if (!mlpv_vehicle_parked(&p->veh[v]) && !mlpv_vehicle_parked(&p->veh[u]) &&
                lo[v] <= hi[u] && lo[u] <= hi[v])
                warn(sum, "vehicles %d and %d overlap at t = 0 (contacts in [%g, %g] m and [%g, %g] "
                          "m): is the platoon spacing shorter than a vehicle?",
                     v + 1, u + 1, lo[v], hi[v], lo[u], hi[u]);
    free(lo);
}

/* A body velocity state: sprung_mass "vz", quarter_car and half_car "v_b", a train's
 * sprung axles "v_b1" .. "v_bn" (mlpv/vehicle.h). */
static int is_body_state(const char *name)
{
    if (!strcmp(name, "vz")) return 1;
    if (strncmp(name, "v_b", 3)) return 0;
    for (const char *c = name + 3; *c; c++)
        if (*c < '0' || *c > '9') return 0;
    return 1;
}

/* max_body_acc and the rest (report.h): the body states' derivatives from the right-hand
 * side at each row, with the row's contact flags. */
static mlpv_status body_accelerations(const mlpv_plant *p, const mlpv_sim_result *res,
                                      mlpv_sim_summary *sum, mlpv_error *err)
{
    int nv = p->nveh, nx = p->nx, m = p->ncontacts;
    size_t vn = (size_t)(nv ? nv : 1);
    sum->nveh = nv;
    sum->max_body_acc = malloc(vn * sizeof(double));
    sum->t_max_body_acc = malloc(vn * sizeof(double));
    sum->body_state = malloc(vn * sizeof(int));
    if (!sum->max_body_acc || !sum->t_max_body_acc || !sum->body_state)
        return MLPV_FAIL(err, MLPV_ENOMEM, "simulation summary");
    for (int v = 0; v < nv; v++) {
        const mlpv_vehicle *veh = &p->veh[v];
        int has = 0;
        for (int i = 0; i < veh->ns && !has && !mlpv_vehicle_parked(veh); i++)
            has = is_body_state(veh->state_name[i]);
        sum->max_body_acc[v] = has ? 0 : NAN;
        sum->t_max_body_acc[v] = has ? 0 : NAN;
        sum->body_state[v] = -1;
        sum->nbody += has;
    }
    if (sum->nbody == 0) return MLPV_OK;
    mlpv_plant_work *w = NULL;
    double *xdot = malloc((size_t)nx * sizeof(double));
    mlpv_status s = xdot ? mlpv_plant_work_create(p, &w, err)
                         : MLPV_FAIL(err, MLPV_ENOMEM, "simulation summary");
    for (int k = 0; !s && k < res->nt; k++) {
        mlpv_plant_rhs(p, w, res->t[k], res->x + (size_t)k * nx,
                       m ? res->contact + (size_t)k * m : NULL, xdot, NULL);
        for (int v = 0; v < nv; v++) {
            const mlpv_vehicle *veh = &p->veh[v];
            if (isnan(sum->max_body_acc[v])) continue;
            const double *xd = xdot + p->veh_offset[v];
            for (int i = 0; i < veh->ns; i++) {
                if (!is_body_state(veh->state_name[i])) continue;
                double a = fabs(xd[i]);
                if (a > sum->max_body_acc[v] || sum->body_state[v] < 0)
                    sum->max_body_acc[v] = a, sum->t_max_body_acc[v] = res->t[k],
                    sum->body_state[v] = i;
            }
        }
    }
    mlpv_plant_work_free(w);
    free(xdot);
    return s;
}

mlpv_status mlpv_sim_summarize(const mlpv_plant *p, const mlpv_sim_result *res,
                               mlpv_sim_summary *sum, mlpv_error *err)
{
    if (!p || !res || !sum) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    memset(sum, 0, sizeof *sum);
    mlpv_status s = MLPV_OK;
    int np = res->npoints, m = res->ncontacts, nt = res->nt, nx = res->nx;
    if (nt < 1 || m != p->ncontacts || nx != p->nx)
        return MLPV_FAIL(err, MLPV_EINVAL, "the result does not belong to this plant");
    int mr = mlpv_plant_road_contacts(p), na = m - mr; /* then the actuators */
    size_t pn = (size_t)(np ? np : 1), mn = (size_t)(m ? m : 1);
    sum->npoints = np, sum->ncontacts = mr, sum->nt = nt, sum->t_end = res->t[nt - 1];
    sum->nactuators = na;
    sum->max_actuator_force = calloc((size_t)(na ? na : 1), sizeof(double));
    sum->max_w = malloc(pn * sizeof(double)), sum->min_w = malloc(pn * sizeof(double));
    sum->max_W = malloc(mn * sizeof(double)), sum->min_W = malloc(mn * sizeof(double));
    sum->max_dynamic_force = malloc(mn * sizeof(double));
    sum->static_force = malloc(mn * sizeof(double));
    sum->w_mid = malloc((size_t)nt * sizeof(double));
    sum->w_static_mid = malloc((size_t)nt * sizeof(double));
    sum->max_abs_a = malloc(pn * sizeof(double));
    if (!sum->max_w || !sum->min_w || !sum->max_W || !sum->min_W || !sum->max_dynamic_force ||
        !sum->static_force || !sum->w_mid || !sum->w_static_mid || !sum->max_abs_a ||
        !sum->max_actuator_force) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "simulation summary");
        goto done;
    }
    for (int i = 0; i < np; i++)
        sum->max_w[i] = -INFINITY, sum->min_w[i] = INFINITY, sum->max_abs_a[i] = 0;
    sum->i_max_a = -1, sum->max_a_deck = 0, sum->x_max_a_deck = NAN, sum->t_max_a_deck = NAN;
    for (int j = 0; j < mr; j++) {
        sum->max_W[j] = -INFINITY, sum->min_W[j] = INFINITY, sum->max_dynamic_force[j] = 0;
        sum->static_force[j] = p->d[j];
    }
    double L = p->cont->length;
    sum->mid = mlpv_continuum_midspan(p->cont); /* the longest span's middle */
    int imid = -1; /* is midspan an output point? */
    for (int i = 0; i < np; i++)
        if (fabs(res->points[i] - sum->mid) <= 1e-12 * L) imid = i;
    sum->max_w_mid = -INFINITY, sum->max_w_static_mid = -INFINITY;
    for (int k = 0; k < nt; k++) {
        const double *w = res->w + (size_t)k * np, *W = res->W + (size_t)k * m;
        const double *a = res->a + (size_t)k * np;
        for (int i = 0; i < np; i++) {
            if (w[i] > sum->max_w[i]) sum->max_w[i] = w[i];
            if (w[i] < sum->min_w[i]) sum->min_w[i] = w[i];
            double aa = fabs(a[i]);
            if (aa > sum->max_abs_a[i]) sum->max_abs_a[i] = aa;
            if (aa > sum->max_a_deck || sum->i_max_a < 0)
                sum->max_a_deck = aa, sum->i_max_a = i, sum->x_max_a_deck = res->points[i],
                sum->t_max_a_deck = res->t[k];
        }
        for (int j = 0; j < mr; j++) {
            if (W[j] > sum->max_W[j]) sum->max_W[j] = W[j];
            if (W[j] < sum->min_W[j]) sum->min_W[j] = W[j];
            double dyn = fabs(W[j] - p->d[j]);
            if (dyn > sum->max_dynamic_force[j]) sum->max_dynamic_force[j] = dyn;
        }
        for (int q = 0; q < na; q++) /* weightless: W is the actuator's force */
            sum->max_actuator_force[q] = fmax(sum->max_actuator_force[q], fabs(W[mr + q]));
        double wm;
        if (imid >= 0)
            wm = w[imid];
        else
            mlpv_plant_bridge(p, res->x + (size_t)k * nx, NULL, sum->mid, &wm, NULL, NULL);
        double ws = 0;
        if (m > 0 && (s = mlpv_continuum_static(p->cont, m, res->zeta + (size_t)k * m, p->d,
                                                sum->mid, &ws, err)))
            goto done;
        sum->w_mid[k] = wm, sum->w_static_mid[k] = ws;
        if (wm > sum->max_w_mid) sum->max_w_mid = wm, sum->t_max_w_mid = res->t[k];
        if (ws > sum->max_w_static_mid) sum->max_w_static_mid = ws, sum->t_max_static = res->t[k];
    }
    sum->DAF = sum->max_w_static_mid > 0 ? sum->max_w_mid / sum->max_w_static_mid : NAN;
    mlpv_en1991_mode_cutoff(p->cont, &sum->modes);
    for (int v = 0; v < p->nveh; v++)
        sum->rail |= !strcmp(p->veh[v].model, "train");
    if ((s = body_accelerations(p, res, sum, err))) goto done;
    find_warnings(p, res, sum);
done:
    if (s) mlpv_sim_summary_clear(sum);
    return s;
}

mlpv_status mlpv_report_simulate_csv(const char *dir, const mlpv_plant *p,
                                     const mlpv_sim_result *res, const mlpv_sim_summary *sum,
                                     mlpv_error *err)
{
    if (!dir || !p || !res || !sum) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    mlpv__afile a;
    mlpv_status s = mlpv__afile_open(&a, dir, "simulate.csv", err);
    if (s) return s;
    int np = res->npoints, m = res->ncontacts, mr = sum->ncontacts;
    char lab[64];
    FILE *f = a.f;
    fputs("t", f);
    for (int i = 0; i < np; i++)
        mlpv__report_point_label(lab, sizeof lab, "w", res->points[i]), fprintf(f, ",%s", lab);
    for (int j = 0; j < mr; j++)
        fprintf(f, ",W%d", j + 1);
    for (int i = 0; i < np; i++)
        mlpv__report_point_label(lab, sizeof lab, "v", res->points[i]), fprintf(f, ",%s", lab);
    for (int i = 0; i < np; i++)
        mlpv__report_point_label(lab, sizeof lab, "a", res->points[i]), fprintf(f, ",%s", lab);
    for (int j = 0; j < mr; j++)
        fprintf(f, ",pos%d", j + 1);
    mlpv__report_point_label(lab, sizeof lab, "w_static", sum->mid);
    fprintf(f, ",%s", lab);
    for (int j = mr; j < m; j++)
        fprintf(f, ",actuator%d", j - mr + 1);
    fputc('\n', f);
    /* each row's numbers as printf's %.10g, by mlpv__fmt_g (no printf per number), one write */
    size_t cols = 2 + 3 * (size_t)np + 2 * (size_t)m;
    char *line = malloc(cols * (MLPV_FMT_SIZE + 1) + 1);
    if (!line) {
        mlpv__afile_abort(&a);
        return MLPV_FAIL(err, MLPV_ENOMEM, "simulate.csv: a row's buffer");
    }
    for (int k = 0; k < res->nt; k++) {
        size_t kp = (size_t)k * np, km = (size_t)k * m, n = 0;
#define CSV_NUM(x) (n += (size_t)mlpv__fmt_g(line + n, (x), 10), line[n++] = ',')
        CSV_NUM(res->t[k]);
        for (int i = 0; i < np; i++) CSV_NUM(res->w[kp + i]);
        for (int j = 0; j < mr; j++) CSV_NUM(res->W[km + j]);
        for (int i = 0; i < np; i++) CSV_NUM(res->v[kp + i]);
        for (int i = 0; i < np; i++) CSV_NUM(res->a[kp + i]);
        for (int j = 0; j < mr; j++) CSV_NUM(res->zeta[km + j]);
        CSV_NUM(sum->w_static_mid[k]);
        for (int j = mr; j < m; j++) CSV_NUM(res->W[km + j]); /* the actuators' forces */
#undef CSV_NUM
        line[n - 1] = '\n';
        fwrite(line, 1, n, f);
    }
    free(line);
    return mlpv__afile_commit(&a, err);
}

/* cJSON writes non-finite numbers as null: keep them visible as strings ("inf"). Finite
 * ones in their shortest exact form: cJSON's own %.15g passes a number that reads back one
 * unit in the last place off. */
static cJSON *num(double x)
{
    char buf[40];
    if (isfinite(x)) return cJSON_CreateRaw(mlpv__fmt_double(buf, sizeof buf, x));
    return cJSON_CreateString(isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf"));
}

static int add_num(cJSON *obj, const char *key, double x)
{
    cJSON *n = num(x);
    return n && cJSON_AddItemToObject(obj, key, n);
}

static cJSON *per_point(const char *prefix, const double *pts, const double *v, int n)
{
    cJSON *o = cJSON_CreateObject();
    char lab[64];
    for (int i = 0; o && i < n; i++) {
        mlpv__report_point_label(lab, sizeof lab, prefix, pts[i]);
        if (!add_num(o, lab, v[i])) return cJSON_Delete(o), NULL;
    }
    return o;
}

static cJSON *per_contact(const char *prefix, const double *v, int n)
{
    cJSON *o = cJSON_CreateObject();
    char lab[32];
    for (int j = 0; o && j < n; j++) {
        snprintf(lab, sizeof lab, "%s%d", prefix, j + 1);
        if (!add_num(o, lab, v[j])) return cJSON_Delete(o), NULL;
    }
    return o;
}

static int add_obj(cJSON *root, const char *key, cJSON *o)
{
    return o && cJSON_AddItemToObject(root, key, o);
}

static cJSON *num_array(const double *v, int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; a && i < n; i++) {
        cJSON *x = num(v[i]);
        if (!x || !cJSON_AddItemToArray(a, x)) {
            cJSON_Delete(x);
            return cJSON_Delete(a), NULL;
        }
    }
    return a;
}

/* The railway outputs of simulate.json (report.h, docs/rail.md): the deck acceleration
 * per point and its largest, the envelope along the span, the modes against the
 * EN 1991-2 cut-off, the body accelerations. 1 on success. */
static int add_rail(cJSON *root, const mlpv_plant *p, const mlpv_sim_result *res,
                    const mlpv_sim_summary *sum)
{
    int np = res->npoints, N = p->cont->nmodes;
    int ok = add_obj(root, "max_abs_a", per_point("a", res->points, sum->max_abs_a, np));
    cJSON *deck = ok ? cJSON_CreateObject() : NULL;
    ok = ok && add_obj(root, "max_abs_a_deck", deck) && add_num(deck, "x", sum->x_max_a_deck) &&
         add_num(deck, "t", sum->t_max_a_deck) &&
         add_num(deck, "value", np ? sum->max_a_deck : NAN);
    cJSON *env = ok ? cJSON_CreateObject() : NULL;
    ok = ok && add_obj(root, "envelope", env) && add_obj(env, "x", num_array(res->points, np)) &&
         add_obj(env, "max_w", num_array(sum->max_w, np)) &&
         add_obj(env, "min_w", num_array(sum->min_w, np)) &&
         add_obj(env, "max_abs_a", num_array(sum->max_abs_a, np));
    const mlpv_en1991_modes *md = &sum->modes;
    cJSON *mo = ok ? cJSON_CreateObject() : NULL;
    ok = ok && add_obj(root, "modes", mo) && cJSON_AddNumberToObject(mo, "kept", md->kept) &&
         add_num(mo, "first_frequency", md->n0) && add_num(mo, "third_frequency", md->n3) &&
         add_num(mo, "highest_frequency", md->highest) && add_num(mo, "code_cutoff", md->cutoff) &&
         cJSON_AddBoolToObject(mo, "enough", md->enough);
    double *f = ok ? malloc(2 * sizeof(double) * (size_t)(N ? N : 1)) : NULL;
    ok = ok && f;
    if (ok) {
        for (int n = 0; n < N; n++) mlpv_continuum_mode(p->cont, n, &f[n], &f[N + n]);
        ok = add_obj(mo, "frequencies", num_array(f, N)) &&
             add_obj(mo, "damping_ratios", num_array(f + N, N));
    }
    free(f);
    cJSON *ba = ok ? cJSON_CreateObject() : NULL, *bd = NULL;
    ok = ok && add_obj(root, "max_body_acceleration", ba);
    bd = ok ? cJSON_CreateObject() : NULL;
    ok = ok && add_obj(root, "max_body_acceleration_detail", bd);
    for (int v = 0; ok && v < sum->nveh; v++) {
        if (sum->body_state[v] < 0) continue;
        char key[32];
        snprintf(key, sizeof key, "vehicle%d", v + 1);
        cJSON *d = cJSON_CreateObject();
        ok = add_num(ba, key, sum->max_body_acc[v]) && add_obj(bd, key, d) &&
             add_num(d, "t", sum->t_max_body_acc[v]) &&
             cJSON_AddStringToObject(d, "state", p->veh[v].state_name[sum->body_state[v]]);
    }
    return ok;
}

mlpv_status mlpv_report_simulate_json(const char *dir, const char *name, const mlpv_plant *p,
                                      const mlpv_sim_result *res, const mlpv_sim_summary *sum,
                                      mlpv_error *err)
{
    if (!dir || !p || !res || !sum) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    mlpv_status s = MLPV_OK;
    char *text = NULL;
    cJSON *root = cJSON_CreateObject(), *daf = cJSON_CreateObject(), *st = cJSON_CreateObject();
    int np = res->npoints, m = sum->ncontacts, ok = root && daf && st;
    const mlpv_sim_stats *ss = &res->stats;
    ok = ok && cJSON_AddStringToObject(root, "name", name ? name : "");
    cJSON *wa = ok ? cJSON_AddArrayToObject(root, "warnings") : NULL;
    ok = ok && wa;
    for (int k = 0; ok && k < sum->nwarnings; k++) {
        cJSON *w = cJSON_CreateString(sum->warnings[k]);
        ok = w && cJSON_AddItemToArray(wa, w);
    }
    ok = ok && add_num(root, "duration", res->t[res->nt - 1]) &&
         cJSON_AddNumberToObject(root, "rows", res->nt);
    ok = ok && add_obj(root, "max_w", per_point("w", res->points, sum->max_w, np));
    ok = ok && add_obj(root, "min_w", per_point("w", res->points, sum->min_w, np));
    ok = ok && add_obj(root, "max_W", per_contact("W", sum->max_W, m));
    ok = ok && add_obj(root, "min_W", per_contact("W", sum->min_W, m));
    ok = ok && add_obj(root, "max_dynamic_force", per_contact("W", sum->max_dynamic_force, m));
    ok = ok && add_obj(root, "static_force", per_contact("W", sum->static_force, m));
    if (sum->nactuators)
        ok = ok && add_obj(root, "max_actuator_force",
                           per_contact("actuator", sum->max_actuator_force, sum->nactuators));
    ok = ok && add_num(root, "DAF", sum->DAF);
    ok = ok && add_num(daf, "midspan", sum->mid) && add_num(daf, "max_w", sum->max_w_mid) &&
         add_num(daf, "t_max_w", sum->t_max_w_mid) &&
         add_num(daf, "max_w_static", sum->max_w_static_mid) &&
         add_num(daf, "t_max_w_static", sum->t_max_static);
    if (ok && (ok = cJSON_AddItemToObject(root, "DAF_detail", daf))) daf = NULL;
    ok = ok && add_rail(root, p, res, sum);
    static const char *const METHOD[] = {"auto", "adams", "bdf", "modal", "sdirk"};
    ok = ok && cJSON_AddStringToObject(st, "method",
                                       METHOD[ss->method >= 0 && ss->method <= 4 ? ss->method : 0]) &&
         cJSON_AddNumberToObject(st, "steps", (double)ss->steps) &&
         cJSON_AddNumberToObject(st, "rhs_evals", (double)ss->rhs_evals) &&
         cJSON_AddNumberToObject(st, "jac_evals", (double)ss->jac_evals) &&
         cJSON_AddNumberToObject(st, "lin_setups", (double)ss->lin_setups) &&
         cJSON_AddNumberToObject(st, "err_test_fails", (double)ss->err_test_fails) &&
         cJSON_AddNumberToObject(st, "conv_fails", (double)ss->conv_fails) &&
         cJSON_AddNumberToObject(st, "events", (double)ss->events) &&
         cJSON_AddNumberToObject(st, "liftoffs", (double)ss->liftoffs) &&
         cJSON_AddNumberToObject(st, "touchdowns", (double)ss->touchdowns) &&
         add_num(st, "cpu_seconds", ss->cpu_seconds);
    if (ok && (ok = cJSON_AddItemToObject(root, "solver", st))) st = NULL;
    text = ok ? cJSON_Print(root) : NULL;
    if (!text) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "simulate.json");
        goto done;
    }
    mlpv__afile a;
    if ((s = mlpv__afile_open(&a, dir, "simulate.json", err))) goto done;
    fputs(text, a.f);
    fputc('\n', a.f);
    s = mlpv__afile_commit(&a, err);
done:
    cJSON_Delete(root), cJSON_Delete(daf), cJSON_Delete(st);
    if (text) cJSON_free(text);
    return s;
}
