/* libFuzzer harness: --set overrides. Each line of the input is one PATH=VALUE, applied
 * to a small valid scenario (at most 8 lines). See tests/fuzz/README.md. */
#include "mlpv/scenario.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char *SCENARIO =
    "{ \"name\": \"f\", \"bridge\": { \"model\": \"simply_supported\", \"length\": 20,"
    "  \"mass_per_length\": 1e4, \"first_frequency\": 2, \"damping_ratio\": 0.02, \"modes\": 3 },"
    "  \"vehicles\": [ { \"model\": \"quarter_car\", \"body_mass\": 4000, \"axle_mass\": 500,"
    "    \"suspension_stiffness\": 3e5, \"suspension_damping\": 1e4, \"tyre_stiffness\": 2e6,"
    "    \"position\": -5, \"speed\": 20 } ],"
    "  \"road\": { \"profile\": \"bump\", \"at\": 4, \"length\": 1, \"height\": 0.02 },"
    "  \"simulate\": { \"points\": [10] }, \"analyze\": { \"grid\": { \"count\": 5 } } }";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    const char *sets[8];
    int n = 0;
    for (char *p = text; n < 8;) {
        sets[n++] = p;
        char *nl = memchr(p, '\n', (size_t)(text + size - p));
        if (!nl) break;
        *nl = '\0';
        p = nl + 1;
    }
    mlpv_error err;
    mlpv_scenario *sc = NULL;
    mlpv_status s = mlpv_scenario_parse(SCENARIO, "<fuzz>", sets, n, &sc, &err);
    if (s && !err.message[0]) abort();
    mlpv_scenario_free(sc);
    free(text);
    return 0;
}
