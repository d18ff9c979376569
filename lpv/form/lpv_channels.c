/* Channel names of the LPV form (SPEC "Channels for analyze") expanded to columns and rows. */
#include "mlpv/lpv.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_CHANNELS 4096

void mlpv_lpv_channels_clear(mlpv_lpv_channels *ch)
{
    if (!ch) return;
    free(ch->in_kind), free(ch->in_contact), free(ch->out_kind), free(ch->out_index);
    free(ch->out_x), free(ch->uname), free(ch->yname);
    memset(ch, 0, sizeof *ch);
}

/* The suspension-stroke state of vehicle v within x, or -1 (a force, or no such spring). */
/* Suspension deflection states of vehicle v (plant indices): e (sprung_mass), e_s
 * (quarter_car), e_sf and e_sr (half_car); returns how many (0..2). */
static int susp_states(const mlpv_plant *p, int v, int st[2])
{
    const mlpv_vehicle *veh = &p->veh[v];
    int sm = !strcmp(veh->model, "sprung_mass"), n = 0;
    for (int i = 0; i < veh->ns && n < 2; i++) {
        const char *s = veh->state_name[i];
        if (sm ? !strcmp(s, "e") : !strcmp(s, "e_s") || !strcmp(s, "e_sf") || !strcmp(s, "e_sr"))
            st[n++] = p->veh_offset[v] + i;
    }
    return n;
}

/* Contact number K of "dK" (1-based), 0 if s is not of that form. */
static long contact_number(const char *s)
{
    if (s[0] != 'd' || !s[1]) return 0;
    long k = 0;
    for (const char *q = s + 1; *q; q++) {
        if (*q < '0' || *q > '9' || k > 1000000) return 0;
        k = 10 * k + (*q - '0');
    }
    return k;
}

static mlpv_status count_inputs(const mlpv_plant *p, const char *const *in, int n, int *nu,
                                mlpv_error *err)
{
    int m = mlpv_plant_road_contacts(p); /* an actuator is not a contact */
    *nu = 0;
    for (int i = 0; i < n; i++) {
        const char *s = in[i];
        if (!s) return MLPV_FAIL(err, MLPV_EINVAL, "input %d is NULL", i + 1);
        if (!strcmp(s, "d") || !strcmp(s, "road")) {
            *nu += m;
        } else {
            long k = contact_number(s);
            if (k == 0 && strcmp(s, "d0") != 0)
                return MLPV_FAIL(err, MLPV_EINVAL,
                                 "unknown input \"%.40s\" (allowed: d, dK with K in 1..%d, road)",
                                 s, m);
            if (k < 1 || k > m)
                return MLPV_FAIL(err, MLPV_EINVAL, "input \"%.40s\": contact %ld is not in 1..%d",
                                 s, k, m);
            *nu += 1;
        }
        if (*nu > MAX_CHANNELS)
            return MLPV_FAIL(err, MLPV_EINVAL, "more than %d input columns", MAX_CHANNELS);
    }
    if (*nu == 0)
        return MLPV_FAIL(err, MLPV_EINVAL, m ? "no input channel" : "no input: no contacts");
    return MLPV_OK;
}

/* Kind of an output name; for w@X, v@X, a@X also the point. -1 unknown, -2 outside. */
static int output_kind(const char *s, double L, double *x)
{
    if (!strcmp(s, "W")) return MLPV_OUT_FORCE;
    if (!strcmp(s, "susp")) return MLPV_OUT_SUSP;
    if ((s[0] != 'w' && s[0] != 'v' && s[0] != 'a') || s[1] != '@' || !strchr("0123456789+-.", s[2]) ||
        !s[2])
        return -1; /* a number right after '@': strtod would skip a newline or a tab */
    char *e;
    *x = strtod(s + 2, &e);
    if (*e || !isfinite(*x)) return -1;
    if (!(*x >= 0 && *x <= L)) return -2;
    return s[0] == 'w' ? MLPV_OUT_W : s[0] == 'v' ? MLPV_OUT_V : MLPV_OUT_A;
}

static mlpv_status count_outputs(const mlpv_plant *p, const char *const *out, int n, int *ny,
                                 mlpv_error *err)
{
    double L = p->cont->length;
    int nsusp = 0, m = mlpv_plant_road_contacts(p);
    for (int v = 0; v < p->nveh; v++) {
        int st[2];
        nsusp += susp_states(p, v, st);
    }
    *ny = 0;
    for (int i = 0; i < n; i++) {
        const char *s = out[i];
        double x = 0;
        if (!s) return MLPV_FAIL(err, MLPV_EINVAL, "output %d is NULL", i + 1);
        int k = output_kind(s, L, &x);
        if (k == -1)
            return MLPV_FAIL(err, MLPV_EINVAL,
                             "unknown output \"%.40s\" (allowed: w@X, v@X, a@X with X in [0, %g], "
                             "W, susp)",
                             s, L);
        if (k == -2)
            return MLPV_FAIL(err, MLPV_EINVAL,
                             "output \"%.40s\": point %g is outside the span [0, %g]", s, x, L);
        if (k == MLPV_OUT_SUSP && nsusp == 0)
            return MLPV_FAIL(err, MLPV_EINVAL, "output \"susp\": no vehicle has a suspension");
        if (k == MLPV_OUT_FORCE && m == 0)
            return MLPV_FAIL(err, MLPV_EINVAL, "output \"W\": there are no contacts");
        *ny += k == MLPV_OUT_FORCE ? m : k == MLPV_OUT_SUSP ? nsusp : 1;
        if (*ny > MAX_CHANNELS)
            return MLPV_FAIL(err, MLPV_EINVAL, "more than %d output rows", MAX_CHANNELS);
    }
    if (*ny == 0) return MLPV_FAIL(err, MLPV_EINVAL, "no output channel");
    return MLPV_OK;
}

mlpv_status mlpv_lpv_channel_check(const mlpv_plant *p, const char *name, int input, mlpv_error *err)
{
    if (!p || !name) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    const char *one[1] = {name};
    int n;
    return input ? count_inputs(p, one, 1, &n, err) : count_outputs(p, one, 1, &n, err);
}

static void fill_inputs(const mlpv_plant *p, const char *const *in, int n, mlpv_lpv_channels *ch)
{
    int c = 0, m = mlpv_plant_road_contacts(p);
    for (int i = 0; i < n; i++) {
        const char *s = in[i];
        int all = !strcmp(s, "d") || !strcmp(s, "road");
        int kind = !strcmp(s, "road") ? MLPV_IN_ROAD : MLPV_IN_FORCE;
        int j0 = all ? 0 : (int)contact_number(s) - 1, j1 = all ? m : j0 + 1;
        for (int j = j0; j < j1; j++, c++) {
            ch->in_kind[c] = kind;
            ch->in_contact[c] = j;
            snprintf(ch->uname[c], MLPV_NAME_LEN, "%s%d", kind == MLPV_IN_ROAD ? "road" : "d",
                     j + 1);
        }
    }
}

static void fill_outputs(const mlpv_plant *p, const char *const *out, int n, mlpv_lpv_channels *ch)
{
    int r = 0;
    for (int i = 0; i < n; i++) {
        double x = NAN;
        int k = output_kind(out[i], p->cont->length, &x);
        if (k == MLPV_OUT_FORCE) {
            for (int j = 0; j < mlpv_plant_road_contacts(p); j++, r++) {
                ch->out_kind[r] = k, ch->out_index[r] = j, ch->out_x[r] = NAN;
                snprintf(ch->yname[r], MLPV_NAME_LEN, "W%d", j + 1);
            }
        } else if (k == MLPV_OUT_SUSP) {
            for (int v = 0; v < p->nveh; v++) {
                int st[2], ns = susp_states(p, v, st);
                for (int q = 0; q < ns; q++, r++) { /* a half car: susp<v>f, susp<v>r */
                    ch->out_kind[r] = k, ch->out_index[r] = st[q], ch->out_x[r] = NAN;
                    snprintf(ch->yname[r], MLPV_NAME_LEN, "susp%d%s", v + 1, ns == 2 ? (q ? "r" : "f") : "");
                }
            }
        } else {
            ch->out_kind[r] = k, ch->out_index[r] = -1, ch->out_x[r] = x;
            snprintf(ch->yname[r], MLPV_NAME_LEN, "%s", out[i]);
            r++;
        }
    }
}

mlpv_status mlpv_lpv_channels_parse(const mlpv_plant *p, const char *const *inputs, int ninputs,
                                    const char *const *outputs, int noutputs, mlpv_lpv_channels *ch,
                                    mlpv_error *err)
{
    if (!ch) return MLPV_FAIL(err, MLPV_EINVAL, "channels are NULL");
    memset(ch, 0, sizeof *ch);
    if (!p || (ninputs > 0 && !inputs) || (noutputs > 0 && !outputs) || ninputs < 0 || noutputs < 0)
        return MLPV_FAIL(err, MLPV_EINVAL, "plant or channel list missing");
    int nu, ny;
    mlpv_status s;
    if ((s = count_inputs(p, inputs, ninputs, &nu, err)) ||
        (s = count_outputs(p, outputs, noutputs, &ny, err)))
        return s;
    ch->in_kind = calloc((size_t)nu, sizeof(int));
    ch->in_contact = calloc((size_t)nu, sizeof(int));
    ch->uname = calloc((size_t)nu, MLPV_NAME_LEN);
    ch->out_kind = calloc((size_t)ny, sizeof(int));
    ch->out_index = calloc((size_t)ny, sizeof(int));
    ch->out_x = calloc((size_t)ny, sizeof(double));
    ch->yname = calloc((size_t)ny, MLPV_NAME_LEN);
    if (!ch->in_kind || !ch->in_contact || !ch->uname || !ch->out_kind || !ch->out_index ||
        !ch->out_x || !ch->yname) {
        mlpv_lpv_channels_clear(ch);
        return MLPV_FAIL(err, MLPV_ENOMEM, "channel tables");
    }
    ch->nu = nu, ch->ny = ny;
    fill_inputs(p, inputs, ninputs, ch);
    fill_outputs(p, outputs, noutputs, ch);
    return MLPV_OK;
}
