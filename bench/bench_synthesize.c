/* Full-order LPV output-feedback synthesis on the bridge (issue lpv-synthesis item 7): the
 * seed paper's single hard vehicle (examples/synthesize_paper_hard_grid.json), midspan actuator
 * and velocity sensor, 4 modes, 21 positions of vehicle 1, X and Y on the example's hats.
 * Prints, per run, the wall and CPU time, the SDP's sizes, CSDP's codes and iterations, against
 * a baseline measured in the same run: the same synthesis at one position (midspan, an LTI
 * problem, constant X and Y: hats need a range). Usage: bench_synthesize [SOURCE_DIR]
 * [POSITIONS]. */
#define _GNU_SOURCE /* getloadavg (bench_process.h) */
#include "bench_process.h"
#include "mlpv/synthesize.h"

static int run(const mlpv_scenario *sc, mlpv_synthesize_spec s, int count, double *wall, double *cpu)
{
    if (count == 1) {
        s.from = s.to = 0.5 * sc->plant->cont->length;
        s.basis = s.ybasis = MLPV_LPVNORM_CONSTANT, s.ctrl_knots = 0;
    }
    s.count = count;
    mlpv_synthesize_run r;
    mlpv_error err;
    double t0 = bench_now(), c0 = bench_clock(CLOCK_PROCESS_CPUTIME_ID), l0 = bench_load1();
    mlpv_status st = mlpv_synthesize_scenario(sc, &s, 0, &r, &err);
    *wall = bench_now() - t0, *cpu = bench_clock(CLOCK_PROCESS_CPUTIME_ID) - c0;
    if (st) {
        printf("%d positions: error %s\n", count, err.message);
        return 1;
    }
    printf("%2d positions: %.2f s wall, %.2f s CPU (SDPs %.2f s wall; load %.1f), %d states, SDP %d variables, "
           "%d blocks, size %d; CSDP codes %d/%d, iterations %d + %d + %d; %s, gamma_opt %.6g, gamma %.6g; "
           "full-order frozen loop %s (worst H-infinity %.6g)\n  %s\n",
           count, *wall, *cpu, r.of.sdp_seconds, l0, r.sys.nx, r.of.sdp_vars, r.of.sdp_blocks, r.of.sdp_size,
           r.of.csdp_code, r.of.csdp_code2, r.of.sdp_iterations[0], r.of.sdp_iterations[1], r.of.sdp_iterations[2],
           mlpv_cert_status_name(r.of.status), r.of.gamma_opt, r.of.gamma,
           r.verify.full_stable ? "stable" : "NOT stable", r.verify.full_hinf_max, r.of.message);
    int bad = r.of.status != MLPV_CERT_CERTIFIED;
    mlpv_synthesize_run_clear(&r);
    return bad;
}

int main(int argc, char **argv)
{
    const char *src = argc > 1 ? argv[1] : ".";
    int count = argc > 2 ? atoi(argv[2]) : 21;
    char path[1024];
    snprintf(path, sizeof path, "%s/examples/synthesize_paper_hard_grid.json", src);
    mlpv_scenario *sc = NULL;
    mlpv_error err;
    if (mlpv_scenario_load(path, NULL, 0, &sc, &err)) {
        fprintf(stderr, "%s: %s\n", path, err.message);
        return 2;
    }
    mlpv_synthesize_spec s;
    if (mlpv_scenario_synthesize_spec(sc, &s, &err)) return 2;
    s.compare = 0;
    double w1, c1, wn, cn;
    int bad = run(sc, s, 1, &w1, &c1) | run(sc, s, count, &wn, &cn);
    if (!bad) printf("ratio %d positions / 1 position: %.1fx wall, %.1fx CPU\n", count, wn / w1, cn / c1);
    mlpv_scenario_free(sc);
    return bad;
}
