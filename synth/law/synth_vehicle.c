/* Suspended vehicles (sprung_mass, quarter_car, half_car) as their parameters and element
 * laws: the keys the passive law tunes (numbers, or the parameters of a nonlinear law),
 * the vehicle rebuilt with some of them changed, and the actuators of the active laws.
 * The parameters are read back from the vehicle's matrices and elements, so any vehicle
 * the scenario builds can be tuned without keeping its input around. */
#include "synth_impl.h"

#include "mlpv/element.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define AT(M, ld, i, j) (M)[(i) + (j) * (ld)]

enum { TF, TR, SF, SR, VB, OM, VF, VR }; /* half_car states (vehicle_half_car.c) */
enum { KS, CS, KT, CT };                 /* law slots per axle */

typedef struct {
    int kind;              /* MLPV_SYNTH_SPRUNG, _QUARTER, _HALF */
    int naxle;             /* 1, or 2 for a half car */
    double m, I, L, a;     /* body mass (sprung_mass: its mass); half car: pitch, geometry */
    double ma[2];          /* axle masses (not sprung_mass) */
    mlpv_law law[2][4];    /* per axle: suspension spring, damper, tyre spring, damper */
    const mlpv_element *elem[2][2]; /* the nonlinear element of suspension / tyre, or NULL */
    double gravity;        /* of the elements' preload (0 if all linear) */
} parts;

int mlpv__synth_vehicle_kind(const mlpv_vehicle *v)
{
    if (!strcmp(v->model, "sprung_mass")) return MLPV_SYNTH_SPRUNG;
    if (!strcmp(v->model, "quarter_car")) return MLPV_SYNTH_QUARTER;
    if (!strcmp(v->model, "half_car")) return MLPV_SYNTH_HALF;
    return 0;
}

static const mlpv_element *element(const mlpv_vehicle *v, const char *name)
{
    for (int e = 0; e < v->nelem; e++)
        if (!strcmp(v->elem[e].name, name)) return &v->elem[e];
    return NULL;
}

/* The laws are shallow copies (piecewise tables stay the vehicle's). */
static void parts_of(const mlpv_vehicle *v, parts *p)
{
    memset(p, 0, sizeof *p);
    p->kind = mlpv__synth_vehicle_kind(v);
    p->naxle = p->kind == MLPV_SYNTH_HALF ? 2 : 1;
    double rate[2][4] = {{0}};
    if (p->kind == MLPV_SYNTH_SPRUNG) {
        p->m = v->mass, rate[0][KS] = v->C[0], rate[0][CS] = v->C[1];
    } else if (p->kind == MLPV_SYNTH_QUARTER) {
        p->ma[0] = -1 / v->F[3], p->m = v->mass - p->ma[0];
        rate[0][KS] = -AT(v->A, 4, 2, 1) * p->m, rate[0][CS] = -AT(v->A, 4, 2, 2) * p->m;
        rate[0][KT] = v->C[0], rate[0][CT] = v->C[3];
    } else if (p->kind == MLPV_SYNTH_HALF) {
        const double *A = v->A;
        double arm_over_I[2];
        for (int i = 0; i < 2; i++) {
            p->ma[i] = -1 / AT(v->F, 8, VF + i, i);
            rate[i][KS] = AT(A, 8, VF + i, SF + i) * p->ma[i];
            arm_over_I[i] = -AT(A, 8, OM, SF + i) / rate[i][KS]; /* a / I, -b / I */
            rate[i][KT] = AT(v->C, 2, i, TF + i), rate[i][CT] = AT(v->C, 2, i, VF + i);
        }
        p->m = -rate[0][KS] / AT(A, 8, VB, SF);
        for (int i = 0; i < 2; i++) rate[i][CS] = AT(A, 8, VB, VF + i) * p->m;
        p->L = v->offset[1];
        p->I = p->L / (arm_over_I[0] - arm_over_I[1]);
        p->a = arm_over_I[0] * p->I;
    }
    for (int i = 0; i < p->naxle; i++)
        for (int j = 0; j < 4; j++) mlpv_law_linear(&p->law[i][j], rate[i][j]);
    static const char *const NAMES[3][2][2] = {{{"spring", ""}, {"", ""}},
                                               {{"suspension", "tyre"}, {"", ""}},
                                               {{"front.suspension", "front.tyre"},
                                                {"rear.suspension", "rear.tyre"}}};
    if (!p->kind) return;
    for (int i = 0; i < p->naxle; i++)
        for (int t = 0; t < 2; t++) {
            const char *nm = NAMES[p->kind - 1][i][t];
            const mlpv_element *e = *nm ? element(v, nm) : NULL;
            if (!e) continue;
            p->elem[i][t] = e;
            p->law[i][2 * t] = e->spring, p->law[i][2 * t + 1] = e->damper;
            p->gravity = e->gravity;
        }
}

/* ---- the passive keys --------------------------------------------------------------- */

static const char *const LAW_PARAMS[][4] = {
    [MLPV_LAW_LINEAR] = {NULL},
    [MLPV_LAW_BILINEAR] = {"bump", "rebound", NULL},
    [MLPV_LAW_PIECEWISE] = {NULL},
    [MLPV_LAW_BUMP_STOP] = {"base", "gap", "stiffness", NULL},
    [MLPV_LAW_COULOMB] = {"force", "smoothing", NULL},
};

static double *law_field(mlpv_law *l, const char *param)
{
    if (l->kind == MLPV_LAW_BILINEAR) return !strcmp(param, "bump") ? &l->bump : !strcmp(param, "rebound") ? &l->rebound : NULL;
    if (l->kind == MLPV_LAW_BUMP_STOP)
        return !strcmp(param, "base") ? &l->rate : !strcmp(param, "gap") ? &l->gap : !strcmp(param, "stiffness") ? &l->stiffness : NULL;
    if (l->kind == MLPV_LAW_COULOMB)
        return !strcmp(param, "force") ? &l->force : !strcmp(param, "smoothing") ? &l->smoothing : NULL;
    return NULL;
}

/* A passive key names a suspension slot on one axle or on all of them, and a law
 * parameter ("" for the number itself); sprung_mass also has frequency and damping_ratio. */
typedef struct {
    int axle;   /* 0, 1, or -1: every axle */
    int slot;   /* KS or CS */
    char param[16];
    int fz;     /* sprung_mass: 1 frequency, 2 damping_ratio */
} key;

static int parse_key(const parts *p, const char *name, key *k)
{
    memset(k, 0, sizeof *k);
    k->axle = -1;
    if (p->kind == MLPV_SYNTH_SPRUNG) {
        if (!strcmp(name, "frequency")) return k->fz = 1, k->axle = 0, 1;
        if (!strcmp(name, "damping_ratio")) return k->fz = 2, k->axle = 0, 1;
    }
    if (p->kind == MLPV_SYNTH_HALF) {
        if (!strncmp(name, "front.", 6)) k->axle = 0, name += 6;
        else if (!strncmp(name, "rear.", 5)) k->axle = 1, name += 5;
    }
    const char *ks = p->kind == MLPV_SYNTH_SPRUNG ? "stiffness" : "suspension_stiffness";
    const char *cs = p->kind == MLPV_SYNTH_SPRUNG ? "damping" : "suspension_damping";
    size_t n = strcspn(name, ".");
    if (n == strlen(ks) && !strncmp(name, ks, n)) k->slot = KS;
    else if (n == strlen(cs) && !strncmp(name, cs, n)) k->slot = CS;
    else return 0;
    if (name[n] == '.') snprintf(k->param, sizeof k->param, "%.15s", name + n + 1);
    if (p->kind != MLPV_SYNTH_HALF) k->axle = 0;
    return 1;
}

/* The law of the key on axle i: linear and no param, or the law's param. */
static int key_applies(const parts *p, const key *k, int i)
{
    const mlpv_law *l = &p->law[i][k->slot];
    if (k->fz) /* linear, and underdamped: frequency alone keeps the damping ratio */
        return p->law[0][KS].kind == MLPV_LAW_LINEAR && p->law[0][CS].kind == MLPV_LAW_LINEAR &&
               p->law[0][CS].rate < 2 * sqrt(p->law[0][KS].rate * p->m);
    if (!k->param[0]) return l->kind == MLPV_LAW_LINEAR;
    mlpv_law copy = *l;
    return law_field(&copy, k->param) != NULL;
}

static double key_value(const parts *p, const key *k, int i);

/* A key on every axle needs the same law and value on each (so that the vehicle's own
 * value is one number, and the rebuild at it gives the vehicle back). */
static int key_valid(const parts *p, const key *k)
{
    if (k->axle >= 0) return key_applies(p, k, k->axle);
    mlpv_law_kind kind0 = p->law[0][k->slot].kind;
    for (int i = 0; i < p->naxle; i++)
        if (p->law[i][k->slot].kind != kind0 || !key_applies(p, k, i) ||
            key_value(p, k, i) != key_value(p, k, 0))
            return 0;
    return 1;
}

static int add(char (*names)[MLPV_SYNTH_NAME], int n, int max, const char *s)
{
    if (n < max) snprintf(names[n], MLPV_SYNTH_NAME, "%s", s);
    return n + 1;
}

int mlpv__synth_passive_keys(const mlpv_vehicle *v, char (*names)[MLPV_SYNTH_NAME], int max)
{
    parts p;
    parts_of(v, &p);
    if (!p.kind) return 0;
    int n = 0;
    key fz;
    if (parse_key(&p, "frequency", &fz) && key_valid(&p, &fz)) {
        n = add(names, n, max, "frequency");
        n = add(names, n, max, "damping_ratio");
    }
    const char *slot[2] = {p.kind == MLPV_SYNTH_SPRUNG ? "stiffness" : "suspension_stiffness",
                           p.kind == MLPV_SYNTH_SPRUNG ? "damping" : "suspension_damping"};
    const char *side[3] = {"", "front.", "rear."};
    for (int s = 0; s < (p.kind == MLPV_SYNTH_HALF ? 3 : 1); s++)
        for (int j = 0; j < 2; j++) {
            const mlpv_law *l = &p.law[s ? s - 1 : 0][j];
            char nm[MLPV_SYNTH_NAME];
            key k;
            snprintf(nm, sizeof nm, "%s%s", side[s], slot[j]);
            if (parse_key(&p, nm, &k) && key_valid(&p, &k)) n = add(names, n, max, nm);
            for (int q = 0; LAW_PARAMS[l->kind][q]; q++) {
                snprintf(nm, sizeof nm, "%s%s.%s", side[s], slot[j], LAW_PARAMS[l->kind][q]);
                if (parse_key(&p, nm, &k) && key_valid(&p, &k)) n = add(names, n, max, nm);
            }
        }
    return n < max ? n : max;
}

/* The key's value on axle i. */
static double key_value(const parts *p, const key *k, int i)
{
    mlpv_law l = p->law[i][k->slot];
    if (k->fz) {
        double kk = p->law[0][KS].rate, c = p->law[0][CS].rate;
        return k->fz == 1 ? sqrt(kk / p->m) / (2 * M_PI) : c / (2 * sqrt(kk * p->m));
    }
    if (!k->param[0]) return l.kind == MLPV_LAW_LINEAR ? l.rate : NAN;
    double *f = law_field(&l, k->param);
    return f ? *f : NAN;
}

/* Value of a key on the vehicle (on every axle: they are equal, see key_valid). */
double mlpv__synth_passive_value(const mlpv_vehicle *v, const char *name)
{
    parts p;
    key k;
    parts_of(v, &p);
    if (!p.kind || !parse_key(&p, name, &k)) return NAN;
    return key_value(&p, &k, k.axle < 0 ? 0 : k.axle);
}

/* Re-make a law after one of its fields changed, through its checked constructor. */
static mlpv_status remake(mlpv_law *l, mlpv_error *err)
{
    mlpv_law t = *l;
    switch (l->kind) {
    case MLPV_LAW_LINEAR:
        if (!(isfinite(l->rate) && l->rate >= 0))
            return MLPV_FAIL(err, MLPV_EINVAL, "must be finite and >= 0 (got %g)", l->rate);
        return MLPV_OK;
    case MLPV_LAW_BILINEAR: return mlpv_law_bilinear(l, t.bump, t.rebound, err);
    case MLPV_LAW_BUMP_STOP: return mlpv_law_bump_stop(l, t.rate, t.gap, t.stiffness, err);
    case MLPV_LAW_COULOMB: return mlpv_law_coulomb(l, t.force, t.smoothing, err);
    default: return MLPV_OK;
    }
}

mlpv_status mlpv__synth_passive_vehicle(const mlpv_vehicle *base, const mlpv_controller *ctl,
                                       const double *g, mlpv_vehicle *out, mlpv_error *err)
{
    int n = ctl->ngain;
    const char(*names)[MLPV_SYNTH_NAME] = ctl->gain;
    parts p;
    parts_of(base, &p);
    if (!p.kind) return MLPV_FAIL(err, MLPV_EINVAL, "a %s has no suspension", base->model);
    double f = NAN, z = NAN;
    for (int i = 0; i < n; i++) {
        key k;
        if (!parse_key(&p, names[i], &k) || !key_valid(&p, &k))
            return MLPV_FAIL(err, MLPV_EINVAL, "a %s has no passive key \"%s\"", base->model, names[i]);
        if (k.fz == 1) f = g[i];
        else if (k.fz == 2) z = g[i];
        for (int a = 0; a < p.naxle && !k.fz; a++) {
            if (k.axle >= 0 && a != k.axle) continue;
            mlpv_law *l = &p.law[a][k.slot];
            *(k.param[0] ? law_field(l, k.param) : &l->rate) = g[i];
            mlpv_error why;
            if (remake(l, &why)) return MLPV_FAIL(err, MLPV_EINVAL, "%s = %g: %s", names[i], g[i], why.message);
        }
    }
    if (!isnan(f) || !isnan(z)) { /* as mlpv_vehicle_sprung_mass_freq */
        double kk = p.law[0][KS].rate, c = p.law[0][CS].rate;
        if (isnan(f)) f = sqrt(kk / p.m) / (2 * M_PI);
        if (isnan(z)) z = c / (2 * sqrt(kk * p.m));
        if (!(isfinite(f) && f > 0))
            return MLPV_FAIL(err, MLPV_EINVAL, "frequency must be > 0 (got %g)", f);
        if (!(z >= 0 && z < 1))
            return MLPV_FAIL(err, MLPV_EINVAL, "damping_ratio must be in [0, 1) (got %g)", z);
        double w = 2 * M_PI * f;
        kk = p.m * w * w;
        p.law[0][KS].rate = kk, p.law[0][CS].rate = 2 * z * sqrt(kk * p.m);
    }
    mlpv_status s;
    if (p.kind == MLPV_SYNTH_SPRUNG)
        s = mlpv_vehicle_sprung_mass_laws(out, p.m, &p.law[0][KS], &p.law[0][CS], p.gravity, err);
    else if (p.kind == MLPV_SYNTH_QUARTER)
        s = mlpv_vehicle_quarter_car_laws(out, p.m, p.ma[0], p.law[0], p.gravity, err);
    else
        s = mlpv_vehicle_half_car_laws(out, p.m, p.I, p.L, p.a, p.ma[0], p.ma[1], p.law[0], p.law[1],
                                       p.gravity, err);
    if (s) return s;
    out->position = base->position, out->speed = base->speed, out->acceleration = base->acceleration;
    memcpy(out->sense_offset, base->sense_offset, sizeof out->sense_offset);
    for (int e = 0; e < out->nelem; e++) { /* keep analyze.linearize_at */
        const mlpv_element *b = element(base, out->elem[e].name);
        if (b) out->elem[e].lin_set = b->lin_set, out->elem[e].lin_delta = b->lin_delta, out->elem[e].lin_rate = b->lin_rate;
    }
    return MLPV_OK;
}

/* ---- actuators of the active laws ---------------------------------------------------- */

int mlpv__synth_actuators(const mlpv_vehicle *v, double G[2][8], double h[2][MLPV_MAX_CONTACTS],
                         double arm[2])
{
    parts p;
    parts_of(v, &p);
    memset(G, 0, 2 * sizeof G[0]);
    memset(h, 0, 2 * sizeof h[0]);
    arm[0] = arm[1] = 0;
    if (p.kind == MLPV_SYNTH_SPRUNG) {
        G[0][1] = 1 / p.m, h[0][0] = -1; /* the reaction acts on the contact: W -= f */
        return 1;
    }
    if (p.kind == MLPV_SYNTH_QUARTER) {
        G[0][2] = 1 / p.m, G[0][3] = -1 / p.ma[0];
        return 1;
    }
    if (p.kind != MLPV_SYNTH_HALF) return 0;
    arm[0] = p.a, arm[1] = p.a - p.L; /* the body point above axle i: z + arm_i theta */
    for (int i = 0; i < 2; i++) G[i][VB] = 1 / p.m, G[i][OM] = arm[i] / p.I, G[i][VF + i] = -1 / p.ma[i];
    return 2;
}
