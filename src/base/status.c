/* The status table and the error record. */
#include "mlpv/status.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static const struct {
    mlpv_status s;
    const char *name, *text;
} table[] = {
    {MLPV_OK, "MLPV_OK", "success"},
    {MLPV_EINVAL, "MLPV_EINVAL", "invalid argument"},
    {MLPV_ENOMEM, "MLPV_ENOMEM", "out of memory"},
    {MLPV_ENUMERIC, "MLPV_ENUMERIC", "numerical failure"},
    {MLPV_ESOLVER, "MLPV_ESOLVER", "solver failure"},
    {MLPV_EIO, "MLPV_EIO", "input/output error"},
    {MLPV_ESCENARIO, "MLPV_ESCENARIO", "bad scenario"},
};

const char *mlpv_status_name(mlpv_status s)
{
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (table[i].s == s) return table[i].name;
    return "MLPV_UNKNOWN";
}

const char *mlpv_status_string(mlpv_status s)
{
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (table[i].s == s) return table[i].text;
    return "unknown status";
}

void mlpv_error_clear(mlpv_error *err)
{
    if (err) memset(err, 0, sizeof *err);
}

mlpv_status mlpv_error_set(mlpv_error *err, mlpv_status s, const char *func, const char *fmt, ...)
{
    if (!err) return s;
    err->status = s;
    snprintf(err->func, sizeof err->func, "%s", func ? func : "");
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
    return s;
}

void mlpv_error_format(const mlpv_error *err, char *buf, int size)
{
    if (!buf || size <= 0) return;
    if (!err) {
        snprintf(buf, (size_t)size, "unknown error");
        return;
    }
    if (err->path[0] && err->line > 0)
        snprintf(buf, (size_t)size, "%s: %s, line %d", err->path, err->message, err->line);
    else if (err->path[0])
        snprintf(buf, (size_t)size, "%s: %s", err->path, err->message);
    else if (err->line > 0)
        snprintf(buf, (size_t)size, "%s, line %d", err->message, err->line);
    else
        snprintf(buf, (size_t)size, "%s", err->message[0] ? err->message : mlpv_status_string(err->status));
}
