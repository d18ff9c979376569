/* Private: opening the files a scenario names (the scenario itself, mode tables, road
 * tables, tune results). Input files are shared between people, so each is checked before
 * a byte is read: a regular file (no device, FIFO or directory: `/dev/zero` or a pipe
 * would never end) of at most MLPV_MAX_INPUT_BYTES. */
#ifndef MLPV_INPUT_FILE_H
#define MLPV_INPUT_FILE_H

#include "mlpv/status.h"

#include <stddef.h>
#include <stdio.h>

/* 256 MiB: far above any scenario or table (the largest example is 86 kB), far below
 * what a reader should ever hold in memory. Documented in docs/guide.md. */
#define MLPV_MAX_INPUT_BYTES ((size_t)256 << 20)

/* Open path for reading as above; `what` names it in errors ("scenario", "road table").
 * MLPV_EIO with a message naming the file on failure. */
mlpv_status mlpv__input_open(const char *path, const char *what, FILE **out, mlpv_error *err);

/* The rest of stream f (already open: standard input) as a NUL-terminated malloc'd text
 * (*len bytes, len may be NULL), at most MLPV_MAX_INPUT_BYTES; a NUL byte inside is an
 * error (not a text file). path and what name it in errors. f stays open. */
mlpv_status mlpv__input_read_stream(FILE *f, const char *path, const char *what, char **text,
                                    size_t *len, mlpv_error *err);
/* The whole file, opened as above, as by mlpv__input_read_stream. */
mlpv_status mlpv__input_read(const char *path, const char *what, char **text, size_t *len,
                             mlpv_error *err);

/* One line of f (with its '\n') into *line (grown as needed, free it when done): its
 * length, -1 at the end, or -2 with err set when the file passes MLPV_MAX_INPUT_BYTES
 * (*total counts the bytes so far: start it at 0), holds a NUL byte, cannot be read, or
 * memory runs out. */
long mlpv__input_getline(char **line, size_t *cap, FILE *f, size_t *total, const char *path,
                         mlpv_error *err);

#endif
