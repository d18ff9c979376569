/* Private: a growing string for gnuplot scripts, shared by the plot writers. */
#ifndef MLPV_GPBUF_H
#define MLPV_GPBUF_H

#include <stddef.h>

/* On allocation failure `bad` is set and further appends are ignored; free(s) when done. */
typedef struct {
    char *s;
    size_t n, cap;
    int bad;
} mlpv_gpbuf;

/* Append printf-style text. */
void mlpv_gp(mlpv_gpbuf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Append t as a gnuplot double-quoted string (quotes and backslashes escaped). */
void mlpv_gp_quoted(mlpv_gpbuf *b, const char *t);

#endif
