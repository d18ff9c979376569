/* Vehicle models in the SPEC realization, and their trajectories. */
#include "mlpv/vehicle.h"

#include "mlpv/element.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define AT(M, ld, i, j) (M)[(i) + (j) * (ld)]

void mlpv_vehicle_clear(mlpv_vehicle *v)
{
    if (!v) return;
    free(v->A);
    free(v->B);
    free(v->C);
    free(v->D);
    free(v->F);
    free(v->state_name);
    free(v->knots);
    free(v->sched);
    for (int e = 0; e < v->nelem; e++) {
        mlpv_law_clear(&v->elem[e].spring);
        mlpv_law_clear(&v->elem[e].damper);
    }
    free(v->elem);
    memset(v, 0, sizeof *v);
}

int mlpv_vehicle_mats_size(const mlpv_vehicle *v)
{
    return v->ns * v->ns + 2 * v->ns * v->nc + v->nc * v->nc;
}

void mlpv_vehicle_mats(const mlpv_vehicle *v, double front, double *buf, const double **A,
                       const double **B, const double **C, const double **D)
{
    int ns = v->ns, nc = v->nc, sz = mlpv_vehicle_mats_size(v);
    if (v->nknots == 0) {
        *A = v->A, *B = v->B, *C = v->C, *D = v->D;
        return;
    }
    const double *m0, *m1;
    double f = 0;
    int n = v->nknots;
    if (!(front > v->knots[0])) m0 = m1 = v->sched; /* clamped; NaN lands here too */
    else if (front >= v->knots[n - 1]) m0 = m1 = v->sched + (size_t)(n - 1) * sz;
    else {
        int k = 0;
        while (front >= v->knots[k + 1]) k++;
        f = (front - v->knots[k]) / (v->knots[k + 1] - v->knots[k]);
        m0 = v->sched + (size_t)k * sz, m1 = m0 + sz;
    }
    for (int i = 0; i < sz; i++) buf[i] = m0[i] + f * (m1[i] - m0[i]);
    *A = buf, *B = buf + ns * ns, *C = *B + ns * nc, *D = *C + nc * ns;
}

mlpv_status mlpv_vehicle_set_schedule(mlpv_vehicle *v, int nknots, const double *knots,
                                      const double *mats, mlpv_error *err)
{
    if (!v || (nknots > 0 && (!knots || !mats)))
        return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (nknots < 0) return MLPV_FAIL(err, MLPV_EINVAL, "nknots must be >= 0 (got %d)", nknots);
    int sz = mlpv_vehicle_mats_size(v);
    for (int k = 0; k < nknots; k++)
        if (!isfinite(knots[k]) || (k > 0 && !(knots[k] > knots[k - 1])))
            return MLPV_FAIL(err, MLPV_EINVAL, "schedule knots must be finite and ascending (knot %d)",
                             k + 1);
    for (size_t i = 0; i < (size_t)nknots * sz; i++)
        if (!isfinite(mats[i]))
            return MLPV_FAIL(err, MLPV_EINVAL, "schedule matrices must be finite");
    double *kn = NULL, *sc = NULL;
    if (nknots > 0) {
        kn = malloc((size_t)nknots * sizeof *kn);
        sc = malloc((size_t)nknots * sz * sizeof *sc);
        if (!kn || !sc) {
            free(kn), free(sc);
            return MLPV_FAIL(err, MLPV_ENOMEM, "schedule");
        }
        memcpy(kn, knots, (size_t)nknots * sizeof *kn);
        memcpy(sc, mats, (size_t)nknots * sz * sizeof *sc);
    }
    free(v->knots), free(v->sched);
    v->knots = kn, v->sched = sc, v->nknots = nknots;
    return MLPV_OK;
}

static mlpv_status alloc_model(mlpv_vehicle *v, const char *model, int ns, int nc, mlpv_error *err)
{
    memset(v, 0, sizeof *v);
    snprintf(v->model, sizeof v->model, "%s", model);
    v->ns = ns;
    v->nc = nc;
    size_t a = (size_t)(ns * ns), b = (size_t)(ns * nc), d = (size_t)(nc * nc);
    v->A = calloc(a ? a : 1, sizeof(double));
    v->B = calloc(b ? b : 1, sizeof(double));
    v->C = calloc(b ? b : 1, sizeof(double));
    v->D = calloc(d ? d : 1, sizeof(double));
    v->F = calloc(b ? b : 1, sizeof(double));
    v->state_name = calloc((size_t)(ns ? ns : 1), sizeof *v->state_name);
    for (int k = 0; k < MLPV_MAX_CONTACTS; k++) v->contact_state[k] = -1;
    if (!v->A || !v->B || !v->C || !v->D || !v->F || !v->state_name) {
        mlpv_vehicle_clear(v);
        return MLPV_FAIL(err, MLPV_ENOMEM, "cannot allocate a %s vehicle", model);
    }
    return MLPV_OK;
}

static int positive(double x)
{
    return isfinite(x) && x > 0;
}

static int nonneg(double x)
{
    return isfinite(x) && x >= 0;
}

mlpv_status mlpv_vehicle_force(mlpv_vehicle *v, double mass, mlpv_error *err)
{
    if (!v) return MLPV_FAIL(err, MLPV_EINVAL, "vehicle is NULL");
    if (!positive(mass)) return MLPV_FAIL(err, MLPV_EINVAL, "mass must be > 0 (got %g)", mass);
    mlpv_status s = alloc_model(v, "force", 0, 1, err);
    if (s) return s;
    v->mass = mass;
    v->static_share[0] = 1;
    return MLPV_OK;
}

/* States (e, vz): e = z - u the spring compression, vz the body velocity (down). */
mlpv_status mlpv_vehicle_sprung_mass(mlpv_vehicle *v, double mass, double k, double c,
                                     mlpv_error *err)
{
    if (!v) return MLPV_FAIL(err, MLPV_EINVAL, "vehicle is NULL");
    if (!positive(mass)) return MLPV_FAIL(err, MLPV_EINVAL, "mass must be > 0 (got %g)", mass);
    if (!positive(k)) return MLPV_FAIL(err, MLPV_EINVAL, "stiffness must be > 0 (got %g)", k);
    if (!nonneg(c)) return MLPV_FAIL(err, MLPV_EINVAL, "damping must be >= 0 (got %g)", c);
    mlpv_status s = alloc_model(v, "sprung_mass", 2, 1, err);
    if (s) return s;
    double *A = v->A, *B = v->B;
    AT(A, 2, 0, 1) = 1;       /* e' = vz - u' */
    B[0] = -1;
    AT(A, 2, 1, 0) = -k / mass; /* m vz' = -(k e + c (vz - u')) */
    AT(A, 2, 1, 1) = -c / mass;
    B[1] = c / mass;
    v->C[0] = k; /* y = k e + c (vz - u') */
    v->C[1] = c;
    v->D[0] = -c;
    v->F[1] = -1 / mass;
    strcpy(v->state_name[0], "e");
    strcpy(v->state_name[1], "vz");
    v->mass = mass;
    v->static_share[0] = 1;
    v->contact_state[0] = 0;
    v->contact_k[0] = k;
    v->contact_c[0] = c;
    return MLPV_OK;
}

mlpv_status mlpv_vehicle_sprung_mass_freq(mlpv_vehicle *v, double mass, double frequency,
                                          double damping_ratio, mlpv_error *err)
{
    if (!positive(mass)) return MLPV_FAIL(err, MLPV_EINVAL, "mass must be > 0 (got %g)", mass);
    if (!positive(frequency))
        return MLPV_FAIL(err, MLPV_EINVAL, "frequency must be > 0 (got %g)", frequency);
    if (!(damping_ratio >= 0 && damping_ratio < 1))
        return MLPV_FAIL(err, MLPV_EINVAL, "damping_ratio must be in [0, 1) (got %g)", damping_ratio);
    double w = 2 * M_PI * frequency, k = mass * w * w;
    return mlpv_vehicle_sprung_mass(v, mass, k, 2 * damping_ratio * sqrt(k * mass), err);
}

/* States (e_t, e_s, v_b, v_a): tyre and suspension compressions, body and axle velocities. */
mlpv_status mlpv_vehicle_quarter_car(mlpv_vehicle *v, double mb, double ma, double ks, double cs,
                                     double kt, double ct, mlpv_error *err)
{
    if (!v) return MLPV_FAIL(err, MLPV_EINVAL, "vehicle is NULL");
    if (!positive(mb)) return MLPV_FAIL(err, MLPV_EINVAL, "body_mass must be > 0 (got %g)", mb);
    if (!positive(ma)) return MLPV_FAIL(err, MLPV_EINVAL, "axle_mass must be > 0 (got %g)", ma);
    if (!positive(ks))
        return MLPV_FAIL(err, MLPV_EINVAL, "suspension_stiffness must be > 0 (got %g)", ks);
    if (!nonneg(cs))
        return MLPV_FAIL(err, MLPV_EINVAL, "suspension_damping must be >= 0 (got %g)", cs);
    if (!positive(kt)) return MLPV_FAIL(err, MLPV_EINVAL, "tyre_stiffness must be > 0 (got %g)", kt);
    if (!nonneg(ct)) return MLPV_FAIL(err, MLPV_EINVAL, "tyre_damping must be >= 0 (got %g)", ct);
    mlpv_status s = alloc_model(v, "quarter_car", 4, 1, err);
    if (s) return s;
    double *A = v->A, *B = v->B;
    AT(A, 4, 0, 3) = 1; /* e_t' = v_a - u' */
    B[0] = -1;
    AT(A, 4, 1, 2) = 1; /* e_s' = v_b - v_a */
    AT(A, 4, 1, 3) = -1;
    AT(A, 4, 2, 1) = -ks / mb; /* m_b v_b' = -(ks e_s + cs (v_b - v_a)) */
    AT(A, 4, 2, 2) = -cs / mb;
    AT(A, 4, 2, 3) = cs / mb;
    AT(A, 4, 3, 0) = -kt / ma; /* m_a v_a' = (ks e_s + cs (v_b - v_a)) - y */
    AT(A, 4, 3, 1) = ks / ma;
    AT(A, 4, 3, 2) = cs / ma;
    AT(A, 4, 3, 3) = -(cs + ct) / ma;
    B[3] = ct / ma;
    v->C[0] = kt; /* y = kt e_t + ct (v_a - u') */
    v->C[3] = ct;
    v->D[0] = -ct;
    v->F[3] = -1 / ma;
    strcpy(v->state_name[0], "e_t");
    strcpy(v->state_name[1], "e_s");
    strcpy(v->state_name[2], "v_b");
    strcpy(v->state_name[3], "v_a");
    v->mass = mb + ma;
    v->static_share[0] = 1;
    v->contact_state[0] = 0;
    v->contact_k[0] = kt;
    v->contact_c[0] = ct;
    return MLPV_OK;
}

mlpv_status mlpv_vehicle_controller(mlpv_vehicle *v, int ns, const double *A, const double *B,
                                    const double *C, double D, double actuator_x,
                                    double sensor_x, mlpv_error *err)
{
    if (!v) return MLPV_FAIL(err, MLPV_EINVAL, "vehicle is NULL");
    if (ns < 0 || ns > 64) return MLPV_FAIL(err, MLPV_EINVAL, "controller order must be 0..64 (got %d)", ns);
    if (ns > 0 && (!A || !B || !C)) return MLPV_FAIL(err, MLPV_EINVAL, "controller matrices are NULL");
    if (!isfinite(D) || !isfinite(actuator_x) || !isfinite(sensor_x))
        return MLPV_FAIL(err, MLPV_EINVAL, "controller gain and positions must be finite");
    for (int i = 0; i < ns * ns; i++)
        if (!isfinite(A[i])) return MLPV_FAIL(err, MLPV_EINVAL, "controller A must be finite");
    for (int i = 0; i < ns; i++)
        if (!isfinite(B[i]) || !isfinite(C[i]))
            return MLPV_FAIL(err, MLPV_EINVAL, "controller B and C must be finite");
    mlpv_status s = alloc_model(v, "controller", ns, 1, err);
    if (s) return s;
    if (ns > 0) {
        memcpy(v->A, A, (size_t)(ns * ns) * sizeof(double));
        memcpy(v->B, B, (size_t)ns * sizeof(double));
        memcpy(v->C, C, (size_t)ns * sizeof(double));
    }
    v->D[0] = D;
    for (int i = 0; i < ns; i++) snprintf(v->state_name[i], sizeof v->state_name[i], "k%d", i + 1);
    v->position = actuator_x;
    v->sense_offset[0] = sensor_x - actuator_x;
    return MLPV_OK;
}

mlpv_status mlpv_vehicle_set_motion(mlpv_vehicle *v, double position, double speed,
                                    double acceleration, mlpv_error *err)
{
    if (!v) return MLPV_FAIL(err, MLPV_EINVAL, "vehicle is NULL");
    if (!isfinite(position)) return MLPV_FAIL(err, MLPV_EINVAL, "position must be finite");
    if (!isfinite(speed)) return MLPV_FAIL(err, MLPV_EINVAL, "speed must be finite");
    if (!isfinite(acceleration)) return MLPV_FAIL(err, MLPV_EINVAL, "acceleration must be finite");
    v->position = position;
    v->speed = speed;
    v->acceleration = acceleration;
    return MLPV_OK;
}

mlpv_status mlpv_vehicle_copy(mlpv_vehicle *dst, const mlpv_vehicle *src, mlpv_error *err)
{
    if (!dst || !src) return MLPV_FAIL(err, MLPV_EINVAL, "vehicle is NULL");
    mlpv_status s = alloc_model(dst, src->model, src->ns, src->nc, err);
    if (s) return s;
    double *A = dst->A, *B = dst->B, *C = dst->C, *D = dst->D, *F = dst->F;
    char(*names)[32] = dst->state_name;
    *dst = *src;
    dst->A = A, dst->B = B, dst->C = C, dst->D = D, dst->F = F, dst->state_name = names;
    dst->nknots = 0, dst->knots = NULL, dst->sched = NULL;
    dst->nelem = 0, dst->elem = NULL;
    int ns = src->ns, nc = src->nc;
    memcpy(A, src->A, (size_t)(ns * ns) * sizeof(double));
    memcpy(B, src->B, (size_t)(ns * nc) * sizeof(double));
    memcpy(C, src->C, (size_t)(ns * nc) * sizeof(double));
    memcpy(D, src->D, (size_t)(nc * nc) * sizeof(double));
    memcpy(F, src->F, (size_t)(ns * nc) * sizeof(double));
    memcpy(names, src->state_name, (size_t)ns * sizeof *names);
    if (src->nknots > 0 &&
        (s = mlpv_vehicle_set_schedule(dst, src->nknots, src->knots, src->sched, err))) {
        mlpv_vehicle_clear(dst);
        return s;
    }
    for (int e = 0; e < src->nelem; e++)
        if ((s = mlpv_vehicle_add_element(dst, &src->elem[e], err))) {
            mlpv_vehicle_clear(dst);
            return s;
        }
    return MLPV_OK;
}

/* Time at which a decelerating vehicle comes to rest, or INFINITY. */
static double stop_time(const mlpv_vehicle *v)
{
    if (v->speed != 0 && v->acceleration != 0 && (v->speed > 0) != (v->acceleration > 0))
        return -v->speed / v->acceleration;
    return INFINITY;
}

int mlpv_vehicle_parked(const mlpv_vehicle *v)
{
    return v->speed == 0 && v->acceleration == 0;
}

void mlpv_vehicle_motion(const mlpv_vehicle *v, double t, double *pos, double *vel)
{
    double ts = stop_time(v), tt = t < ts ? t : ts;
    if (pos) *pos = v->position + v->speed * tt + 0.5 * v->acceleration * tt * tt;
    if (vel) *vel = t < ts ? v->speed + v->acceleration * t : 0;
}

double mlpv_vehicle_contact_position(const mlpv_vehicle *v, int k, double front)
{
    double dir = v->speed != 0 ? (v->speed > 0 ? 1 : -1) : (v->acceleration < 0 ? -1 : 1);
    return front - dir * v->offset[k];
}

int mlpv_vehicle_times_at(const mlpv_vehicle *v, double x, double *t, int max)
{
    double ts = stop_time(v), a = 0.5 * v->acceleration, b = v->speed, c = v->position - x;
    double r[2];
    int n = 0;
    if (a == 0) {
        if (b != 0) r[n++] = -c / b;
    } else {
        double disc = b * b - 4 * a * c;
        if (disc >= 0) {
            double q = -0.5 * (b + (b >= 0 ? 1 : -1) * sqrt(disc)); /* stable roots */
            double r1 = q / a, r2 = q != 0 ? c / q : r1;
            r[n++] = r1 < r2 ? r1 : r2;
            if (r2 != r1) r[n++] = r1 < r2 ? r2 : r1;
        }
    }
    int m = 0;
    for (int i = 0; i < n; i++)
        if (r[i] >= 0 && r[i] <= ts && m < max) t[m++] = r[i];
    return m;
}
