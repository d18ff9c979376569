/* libFuzzer harness: any bytes as each of the three CSV tables (modes table, complex modes,
 * road table, the last through a scenario that names it). The bytes go to a temporary file,
 * since the readers read files. See tests/fuzz/README.md. */
#include "complex_modes.h"
#include "modes_table.h"
#include "mlpv/scenario.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char path[64];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!path[0]) snprintf(path, sizeof path, "/tmp/mlpv-fuzz-csv-%ld.csv", (long)getpid());
    FILE *f = fopen(path, "wb");
    if (!f) return 0;
    fwrite(data, 1, size, f);
    fclose(f);
    mlpv_error err;
    mlpv_modes_csv t;
    if (mlpv__modes_table_read_csv(path, &t, &err) == MLPV_OK) mlpv__modes_csv_clear(&t);
    else if (!err.message[0]) abort();
    mlpv_complex_modes_csv c;
    if (mlpv__complex_modes_read_csv(path, &c, &err) == MLPV_OK) mlpv__complex_modes_csv_clear(&c);
    else if (!err.message[0]) abort();
    char text[512];
    snprintf(text, sizeof text,
             "{ \"bridge\": { \"length\": 20, \"mass_per_length\": 1e4, \"first_frequency\": 2,"
             " \"modes\": 2 }, \"vehicles\": [ { \"model\": \"force\", \"mass\": 1000,"
             " \"position\": 0, \"speed\": 20 } ], \"road\": { \"profile\": \"table\","
             " \"file\": \"%s\" } }",
             path);
    mlpv_scenario *sc = NULL;
    if (mlpv_scenario_parse(text, "<fuzz>", NULL, 0, &sc, &err) && !err.message[0]) abort();
    mlpv_scenario_free(sc);
    unlink(path);
    return 0;
}
