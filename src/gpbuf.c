/* A growing string for gnuplot scripts (gpbuf.h). */
#include "gpbuf.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

void mlpv_gp(mlpv_gpbuf *b, const char *fmt, ...)
{
    if (b->bad) return;
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (k < 0) {
        b->bad = 1;
        return;
    }
    if (b->n + (size_t)k + 1 > b->cap) {
        size_t cap = 2 * (b->n + (size_t)k + 1024);
        char *t = realloc(b->s, cap);
        if (!t) {
            b->bad = 1;
            return;
        }
        b->s = t, b->cap = cap;
    }
    va_start(ap, fmt);
    vsnprintf(b->s + b->n, (size_t)k + 1, fmt, ap);
    va_end(ap);
    b->n += (size_t)k;
}

void mlpv_gp_quoted(mlpv_gpbuf *b, const char *t)
{
    mlpv_gp(b, "\"");
    for (const char *c = t ? t : ""; *c; c++)
        if (*c == '"' || *c == '\\')
            mlpv_gp(b, "\\%c", *c);
        else
            mlpv_gp(b, "%c", *c == '\n' ? ' ' : *c);
    mlpv_gp(b, "\"");
}
