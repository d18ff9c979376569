/* Certificates on the paper's bridge (20 m, 2 Hz, 5 %, 1e4 kg/m) with one hard vehicle
 * (30 t sprung mass, 15 Hz, 10 %, 30 m/s), 41 grid points over the span, 3 and 4 modes:
 * problem sizes, solve times and the outcome of cqlf, pdlf (5 knots) and l2gain (d -> w@10).
 * The baseline, timed in the same run, is the frozen Lyapunov test at every grid point.
 * Usage: bench_certify [modes...]   (default 3 4) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "mlpv/cert.h"
#include "mlpv/lyap.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static mlpv_plant *paper_plant(int nmodes, mlpv_error *e)
{
    mlpv_continuum *c = NULL;
    double z = 0.05;
    mlpv_vehicle *v = calloc(1, sizeof *v);
    mlpv_plant *p = NULL;
    if (!v || mlpv_continuum_simply_supported(20, 1e4, 0, 2, &z, 1, nmodes, &c, e) ||
        mlpv_vehicle_sprung_mass_freq(v, 3e4, 15, 0.10, e) ||
        mlpv_vehicle_set_motion(v, 0, 30, 0, e) ||
        mlpv_plant_create(c, v, 1, NULL, 9.81, MLPV_CONTACT_BILATERAL, &p, e)) {
        mlpv_continuum_free(c);
        if (v) mlpv_vehicle_clear(v);
        free(v);
        return NULL;
    }
    return p;
}

static void report(const char *what, const mlpv_cert_result *r)
{
    printf("  %-7s %-13s vars %4d blocks %4d size %5d  CSDP %6.3f s (code %d)  total %6.3f s"
           "  margin %.4g 1/s%s",
           what, mlpv_cert_status_name(r->status), r->sdp_vars, r->sdp_blocks, r->sdp_size,
           r->sdp_seconds, r->csdp_code, r->seconds, r->margin,
           r->kind == MLPV_CERT_L2GAIN ? "" : "\n");
    if (r->kind == MLPV_CERT_L2GAIN) printf("  gamma %.6g m/N\n", r->gamma);
    printf("          %s\n", r->message);
}

static int run(int modes)
{
    mlpv_error e;
    mlpv_plant *p = paper_plant(10, &e);
    if (!p) {
        fprintf(stderr, "plant: %s\n", e.message);
        return 1;
    }
    enum { NG = 41 };
    double theta[NG];
    for (int k = 0; k < NG; k++) theta[k] = 20.0 * k / (NG - 1);
    mlpv_lpv_channels ch = {0};
    const char *in[] = {"d"}, *out[] = {"w@10"};
    mlpv_cert_grid g = {0}, g0 = {0};
    mlpv_cert_result r[3] = {{0}};
    int rc = 1;
    double t0 = now();
    if (mlpv_lpv_channels_parse(p, in, 1, out, 1, &ch, &e) ||
        mlpv_cert_grid_from_plant(p, &ch, NG, theta, NULL, NULL, NAN, NAN, modes, &g, &e) ||
        mlpv_cert_grid_from_plant(p, &ch, NG, theta, NULL, NULL, 0.0, 30.0, modes, &g0, &e)) {
        fprintf(stderr, "grid: %s\n", e.message);
        goto done;
    }
    double tgrid = now() - t0;
    /* baseline: the frozen Lyapunov test at every grid point */
    t0 = now();
    int frozen_ok = 0;
    for (int k = 0; k < NG; k++) {
        int pd;
        if (mlpv_lyap_check(&g.A[k], &pd, NULL, &e) == MLPV_OK) frozen_ok += pd;
    }
    double tbase = now() - t0;
    printf("modes %d: %d states, %d grid points, rate %g m/s; grid built in %.3f s; frozen "
           "Lyapunov test %d/%d stable in %.4f s\n",
           modes, g.nx, NG, g.rate[0], tgrid, frozen_ok, NG, tbase);
    if (mlpv_cert_cqlf(&g, NULL, &r[0], &e) || mlpv_cert_pdlf(&g, NULL, &r[1], &e) ||
        mlpv_cert_l2gain(&g, NULL, &r[2], &e)) {
        fprintf(stderr, "certificate: %s\n", e.message);
        goto done;
    }
    report("cqlf", &r[0]);
    report("pdlf", &r[1]);
    report("l2gain", &r[2]);
    double tot = r[0].seconds + r[1].seconds + r[2].seconds;
    printf("  all three %.3f s = %.0f x the frozen Lyapunov sweep\n", tot, tot / fmax(tbase, 1e-9));
    for (int i = 0; i < 3; i++) mlpv_cert_result_clear(&r[i]);
    if (mlpv_cert_pdlf(&g0, NULL, &r[1], &e) || mlpv_cert_l2gain(&g0, NULL, &r[2], &e)) {
        fprintf(stderr, "certificate: %s\n", e.message);
        goto done;
    }
    printf(" rate interval [0, 30] m/s (both vertices):\n");
    report("pdlf", &r[1]);
    report("l2gain", &r[2]);
    rc = 0;
done:
    for (int i = 0; i < 3; i++) mlpv_cert_result_clear(&r[i]);
    mlpv_cert_grid_clear(&g), mlpv_cert_grid_clear(&g0);
    mlpv_lpv_channels_clear(&ch);
    mlpv_plant_free(p);
    return rc;
}

int main(int argc, char **argv)
{
    int rc = 0;
    if (argc < 2) return run(3) | run(4);
    for (int i = 1; i < argc; i++) rc |= run(atoi(argv[i]));
    return rc;
}
