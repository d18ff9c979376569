/* libFuzzer harness: any bytes as an mlpv-lpv JSON file (formats 1 and 2). A file that reads
 * must pass mlpv_lpvsys_check (the reader promises it) and, when small, survive the frozen
 * analysis; one that does not must say why. See tests/fuzz/README.md. */
#include "mlpv/lpv_file.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = 0;
    mlpv_lpvsys s;
    mlpv_error err;
    err.message[0] = 0;
    if (mlpv_lpv_file_parse_json(text, size, "<fuzz>", &s, &err) == MLPV_OK) {
        if (mlpv_lpvsys_check(&s, &err) != MLPV_OK) abort();
        mlpv_lpvsys_frozen_result r;
        if (s.nx <= 4 && s.npoints <= 50 &&
            mlpv_lpvsys_frozen_analysis(&s, 0, s.nu, 0, s.ny, &r, &err) == MLPV_OK)
            mlpv_lpvsys_frozen_result_clear(&r);
    } else if (!err.message[0]) {
        abort();
    }
    mlpv_lpvsys_clear(&s);
    free(text);
    return 0;
}
