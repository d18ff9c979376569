/* The run-time version (mlpv/version.h). */
#include "mlpv/version.h"

const char *mlpv_version(void)
{
    return MLPV_VERSION_STRING;
}

int mlpv_version_number(void)
{
    return MLPV_VERSION_NUMBER;
}
