/* mlpv demo, the tuned platoon: the paper's five vehicles (paper_hard) with one passive
 * suspension shared by all, its frequency and damping ratio tuned to cut the worst-case
 * frozen midspan response (mlpv tune), verified by simulation. */
#include "cli_tune.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* An embedded copy of examples/tune_platoon.json (tests/cli/cli_tune.sh checks they agree). */
const char cli_demo_tune_text[] =
    "// Tuning the seed paper's platoon (examples/paper_hard.json): one passive suspension shared\n"
    "// by the five vehicles, its frequency and damping ratio tuned within bounds so the\n"
    "// worst-case frozen H-infinity norm from the contact forces d to the midspan deflection\n"
    "// over 33 positions of the platoon is smallest. Run: mlpv tune examples/tune_platoon.json\n"
    "// (`mlpv demo` runs it too), then `mlpv simulate out/tune-platoon/tuned.json`.\n"
    "{\n"
    "  \"name\": \"tune-platoon\",\n"
    "  \"bridge\": { \"model\": \"simply_supported\", \"length\": 20.0, \"mass_per_length\": 1.0e4,\n"
    "              \"first_frequency\": 2.0, \"damping_ratio\": 0.05, \"modes\": 10 },\n"
    "  \"vehicles\": [\n"
    "    { \"model\": \"sprung_mass\", \"mass\": 3.0e4, \"frequency\": 15.0, \"damping_ratio\": 0.10,\n"
    "      \"position\": 0.0, \"speed\": 30.0 }\n"
    "  ],\n"
    "  \"platoon\": { \"count\": 5, \"spacing\": 15.0 },\n"
    "  \"road\": { \"profile\": \"smooth\" },\n"
    "  \"simulate\": { \"points\": [5.0, 10.0, 15.0] },\n"
    "  \"tune\": {\n"
    "    \"suspension\": { \"law\": \"passive\", \"shared\": true,\n"
    "                    \"bounds\": { \"frequency\": [1.0, 20.0], \"damping_ratio\": [0.05, 0.6] } },\n"
    "    \"objective\": { \"type\": \"hinf_max\", \"inputs\": [\"d\"], \"outputs\": [\"w@10\"] },\n"
    "    \"grid\": { \"from\": 0.0, \"to\": 80.0, \"count\": 33 },\n"
    "    \"max_evals\": 150, \"seed\": 1\n"
    "  }\n"
    "}\n";

int cli_demo_tune(const char *base, const char *const *sets, int nsets, int quiet)
{
    const char *origin = "<demo: examples/tune_platoon.json>";
    mlpv_error err;
    mlpv_error_clear(&err);
    mlpv_scenario *sc = NULL;
    mlpv_status s = mlpv_scenario_parse(cli_demo_tune_text, origin, sets, nsets, &sc, &err);
    if (s) {
        cli_report_error(origin, &err);
        return cli_load_status(s);
    }
    char dir[1100];
    snprintf(dir, sizeof dir, "%s/tuned", base);
    mlpv_tune_result *r = malloc(sizeof *r);
    int rc = r ? cli_run_tune(sc, dir, 1, 0, r) : CLI_FAILED;
    if (rc == CLI_OK) rc = mlpv_report_write_text(dir, "scenario.json", cli_demo_tune_text, &err) ? CLI_FAILED : CLI_OK;
    if (rc == CLI_OK && !quiet) {
        double p = r->passive.objective, t = r->tuned.objective;
        printf("\ntuned platoon (mlpv tune): one shared passive suspension, frequency and damping ratio\n"
               "  tuned to %.3g Hz, %.3g (from 15 Hz, 0.10) in %d evaluations, %.1f s:\n"
               "  worst-case frozen Hinf d -> w@10 over %d positions %.4g -> %.4g m/N (%.0f%% lower);\n"
               "  see %s/verify.json for the crossing's peaks and %s/verify.png\n",
               r->k.value[0], r->k.value[1], r->evals, r->seconds, 33, p, t, 100 * (1 - t / p), dir, dir);
    }
    free(r);
    mlpv_scenario_free(sc);
    return rc;
}
