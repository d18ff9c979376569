/* synthesize.json (mlpv/lpvsyn_report.h): one state- or output-feedback synthesis. */
#include "mlpv/lpvsyn_report.h"

#include "synth_impl.h"

#include "json_out.h"

#include <math.h>
#include <string.h>

static const char *basis_name(mlpv_lpvnorm_basis b)
{
    return b == MLPV_LPVNORM_FILE_BASIS ? "file" : b == MLPV_LPVNORM_PWL ? "pwl" : "constant";
}

static cJSON *partition(const mlpv_lpvsys *s)
{
    cJSON *o = cJSON_CreateObject();
    const char *key[4] = {"disturbances", "controls", "performance", "measurements"};
    for (int i = 0; o && i < 4; i++)
        if (!mlpv__json_add(o, key[i], cJSON_CreateNumber(s->partition[i]))) {
            cJSON_Delete(o);
            return NULL;
        }
    return o;
}

/* "basis": what X(rho) (and for output feedback Y(rho)) was built on. */
static cJSON *basis(const mlpv_lpvsyn_report *r)
{
    const mlpv_lpvsyn_options *o = r->opts;
    const mlpv_lpvsys *s = r->plant;
    cJSON *b = cJSON_CreateObject();
    int nb = r->of ? r->of->nbasis_x : r->sf->nbasis, ok = b != NULL;
    ok = ok && mlpv__json_add(b, "x", cJSON_CreateString(basis_name(o->basis)));
    ok = ok && mlpv__json_add(b, "functions", cJSON_CreateNumber(nb));
    if (o->basis == MLPV_LPVNORM_PWL) ok = ok && mlpv__json_add(b, "knots", cJSON_CreateNumber(o->knots));
    if (r->sf && r->sf->bname)
        ok = ok && mlpv__json_add(b, "names", mlpv__json_strings(r->sf->bname, nb));
    else if (o->basis == MLPV_LPVNORM_FILE_BASIS && nb == s->nbasis)
        ok = ok && mlpv__json_add(b, "names", mlpv__json_strings(s->bname, nb));
    if (r->of) {
        ok = ok && mlpv__json_add(b, "y", cJSON_CreateString(basis_name(o->ybasis)));
        ok = ok && mlpv__json_add(b, "functions_y", cJSON_CreateNumber(r->of->nbasis_y));
    }
    if (!ok) cJSON_Delete(b);
    return ok ? b : NULL;
}

static cJSON *verification(const mlpv_lpvsyn_report *r)
{
    cJSON *v = cJSON_CreateObject();
    int ok = v != NULL;
    ok = ok && mlpv__json_add(v, "check", mlpv__json_num(r->of ? r->of->check : r->sf->check));
    ok = ok && mlpv__json_add(v, "min_margin", mlpv__json_num(r->opts->min_margin));
    ok = ok && mlpv__json_add(v, "max_abscissa", mlpv__json_num(r->of ? r->of->max_abscissa : r->sf->max_abscissa));
    if (r->of) {
        ok = ok && mlpv__json_add(v, "coupling_check", mlpv__json_num(r->of->coupling_check));
        ok = ok && mlpv__json_add(v, "check_bound", mlpv__json_num(r->of->check_bound));
        ok = ok && mlpv__json_add(v, "max_cond_i_minus_yx", mlpv__json_num(r->of->max_cond_m));
    } else {
        ok = ok && mlpv__json_add(v, "max_cond_x", mlpv__json_num(r->sf->max_cond_x));
    }
    if (!ok) cJSON_Delete(v);
    return ok ? v : NULL;
}

static cJSON *sdp(const mlpv_lpvsyn_report *r)
{
    const mlpv_lpvsyn_of_result *of = r->of;
    const mlpv_lpvsyn_sf_result *sf = r->sf;
    cJSON *o = of ? mlpv__json_sdp(of->sdp_vars, of->sdp_blocks, of->sdp_size, of->csdp_code, of->sdp_seconds)
                  : mlpv__json_sdp(sf->sdp_vars, sf->sdp_blocks, sf->sdp_size, sf->csdp_code, sf->sdp_seconds);
    if (o && of && !mlpv__json_add(o, "csdp_code_backoff", cJSON_CreateNumber(of->csdp_code2))) {
        cJSON_Delete(o);
        return NULL;
    }
    return o;
}

/* The controller's sizes: x_K (nx for output feedback, none for a static state feedback),
 * its inputs y (the state for state feedback) and outputs u. */
static cJSON *controller(const mlpv_lpvsyn_report *r)
{
    const mlpv_lpvsys *s = r->plant;
    cJSON *c = cJSON_CreateObject();
    int ok = c != NULL;
    ok = ok && mlpv__json_add(c, "states", cJSON_CreateNumber(r->of ? s->nx : 0));
    ok = ok && mlpv__json_add(c, "inputs", cJSON_CreateNumber(r->of ? s->partition[3] : s->nx));
    ok = ok && mlpv__json_add(c, "outputs", cJSON_CreateNumber(s->partition[1]));
    ok = ok && mlpv__json_add(c, "rate_dependent", cJSON_CreateBool(r->of && r->of->rate_dependent));
    if (!ok) cJSON_Delete(c);
    return ok ? c : NULL;
}

mlpv_status mlpv_lpvsyn_write_json(const char *dir, const mlpv_lpvsyn_report *r, mlpv_error *err)
{
    return mlpv_lpvsyn_write_json_compared(dir, r, NULL, err);
}

mlpv_status mlpv_lpvsyn_write_json_compared(const char *dir, const mlpv_lpvsyn_report *r,
                                            const mlpv_lpv_verification *verify, mlpv_error *err)
{
    if (!dir || !r || !r->plant || !r->opts || !r->sf == !r->of)
        return MLPV_FAIL(err, MLPV_EINVAL, "synthesize.json: bad arguments");
    const mlpv_lpvsys *s = r->plant;
    mlpv_cert_status st = r->of ? r->of->status : r->sf->status;
    double gamma = r->of ? r->of->gamma : r->sf->gamma;
    double gopt = r->of ? r->of->gamma_opt : r->sf->sdp_objective;
    cJSON *o = cJSON_CreateObject();
    int ok = o != NULL;
    ok = ok && mlpv__json_add(o, "source", cJSON_CreateString(r->source ? r->source : ""));
    ok = ok && mlpv__json_add(o, "method", cJSON_CreateString(r->of ? "output_feedback" : "state_feedback"));
    ok = ok && mlpv__json_add(o, "status", cJSON_CreateString(mlpv_cert_status_name(st)));
    ok = ok && mlpv__json_add(o, "message", cJSON_CreateString(r->of ? r->of->message : r->sf->message));
    ok = ok && mlpv__json_add(o, "gamma", mlpv__json_num(st == MLPV_CERT_CERTIFIED ? gamma : NAN));
    ok = ok && mlpv__json_add(o, "gamma_opt", mlpv__json_num(gopt));
    if (r->of) ok = ok && mlpv__json_add(o, "backoff", mlpv__json_num(r->opts->backoff));
    ok = ok && mlpv__json_add(o, "parameters", mlpv__json_lpvsys_parameters(s));
    ok = ok && mlpv__json_add(o, "npoints", cJSON_CreateNumber(s->npoints));
    ok = ok && mlpv__json_add(o, "partition", partition(s));
    ok = ok && mlpv__json_add(o, "states", mlpv__json_strings(s->xname, s->nx));
    ok = ok && mlpv__json_add(o, "basis", basis(r));
    ok = ok && mlpv__json_add(o, "eps", mlpv__json_num(r->opts->eps));
    ok = ok && mlpv__json_add(o, "sdp", sdp(r));
    ok = ok && mlpv__json_add(o, "verification", verification(r));
    ok = ok && mlpv__json_add(o, "controller", controller(r));
    ok = ok && mlpv__json_add(o, "seconds", mlpv__json_num(r->of ? r->of->seconds : r->sf->seconds));
    if (verify) ok = ok && mlpv__json_add(o, "comparison", mlpv__lpv_verification_json(verify));
    if (!ok) cJSON_Delete(o), o = NULL;
    return mlpv__json_write(dir, "synthesize.json", o, err);
}
