/* Full-order LPV output-feedback synthesis on the bridge (issue lpv-synthesis item 7): the
 * seed paper's single hard vehicle (examples/synthesize_paper_hard.json), midspan actuator
 * and velocity sensor, 4 modes, 21 positions of vehicle 1. Prints the wall time, the SDP's
 * sizes and CSDP's outcome, against a baseline measured in the same run: the same synthesis
 * at one position (midspan, an LTI problem of the same size). Usage:
 * bench_synthesize [SOURCE_DIR] [POSITIONS]. */
#include "mlpv/synthesize.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int run(const mlpv_scenario *sc, mlpv_synthesize_spec s, int count, double *secs)
{
    if (count == 1) s.from = s.to = 0.5 * sc->plant->cont->length;
    s.count = count;
    mlpv_synthesize_run r;
    mlpv_error err;
    double t0 = now();
    mlpv_status st = mlpv_synthesize_scenario(sc, &s, 0, &r, &err);
    *secs = now() - t0;
    if (st) {
        printf("%d positions: error %s\n", count, err.message);
        return 1;
    }
    printf("%2d positions: %.3f s wall (SDP %.3f s), %d states, SDP %d variables, %d blocks, size %d, "
           "CSDP codes %d/%d, status %s, gamma_opt %.6g, gamma %.6g\n  %s\n",
           count, *secs, r.of.sdp_seconds, r.sys.nx, r.of.sdp_vars, r.of.sdp_blocks, r.of.sdp_size, r.of.csdp_code,
           r.of.csdp_code2, mlpv_cert_status_name(r.of.status), r.of.gamma_opt, r.of.gamma, r.of.message);
    mlpv_synthesize_run_clear(&r);
    return 0;
}

int main(int argc, char **argv)
{
    const char *src = argc > 1 ? argv[1] : ".";
    int count = argc > 2 ? atoi(argv[2]) : 21;
    char path[1024];
    snprintf(path, sizeof path, "%s/examples/synthesize_paper_hard.json", src);
    mlpv_scenario *sc = NULL;
    mlpv_error err;
    if (mlpv_scenario_load(path, NULL, 0, &sc, &err)) {
        fprintf(stderr, "%s: %s\n", path, err.message);
        return 2;
    }
    mlpv_synthesize_spec s;
    if (mlpv_scenario_synthesize_spec(sc, &s, &err)) return 2;
    s.compare = 0;
    double t1, tn;
    int bad = run(sc, s, 1, &t1) | run(sc, s, count, &tn);
    if (!bad) printf("ratio %d positions / 1 position: %.1fx\n", count, tn / t1);
    mlpv_scenario_free(sc);
    return bad;
}
