/* libFuzzer harness: any bytes as a scenario (mlpv_scenario_parse). It must return a status
 * with a message or a scenario, never crash, leak or hang. See tests/fuzz/README.md. */
#include "mlpv/scenario.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    mlpv_error err;
    mlpv_scenario *sc = NULL;
    mlpv_status s = mlpv_scenario_parse(text, "<fuzz>", NULL, 0, &sc, &err);
    if (s && !err.message[0]) abort(); /* every error says what is wrong */
    mlpv_scenario_free(sc);
    free(text);
    return 0;
}
