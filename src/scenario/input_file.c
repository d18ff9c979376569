/* Bounded, checked opening of input files (input_file.h). */
#include "input_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *kind(mode_t m)
{
    return S_ISDIR(m) ? "a directory" : S_ISFIFO(m) ? "a pipe" : S_ISCHR(m) || S_ISBLK(m) ? "a device"
           : S_ISSOCK(m)                             ? "a socket"
                                                     : "not a regular file";
}

mlpv_status mlpv__input_open(const char *path, const char *what, FILE **out, mlpv_error *err)
{
    *out = NULL;
    if (!path || !path[0]) return MLPV_FAIL(err, MLPV_EIO, "%s: no file name", what);
    /* stat first: opening some devices has effects of its own; then fstat of what was
     * opened (the name may have changed in between). O_NONBLOCK: a FIFO must not wait. */
    struct stat pre;
    if (stat(path, &pre) != 0)
        return MLPV_FAIL(err, MLPV_EIO, "cannot open %s '%s': %s", what, path, strerror(errno));
    if (!S_ISREG(pre.st_mode))
        return MLPV_FAIL(err, MLPV_EIO, "%s '%s' is %s, not a file", what, path, kind(pre.st_mode));
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY);
    if (fd < 0) return MLPV_FAIL(err, MLPV_EIO, "cannot open %s '%s': %s", what, path, strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0) {
        int e = errno;
        close(fd);
        return MLPV_FAIL(err, MLPV_EIO, "cannot stat %s '%s': %s", what, path, strerror(e));
    }
    if (!S_ISREG(st.st_mode)) {
        close(fd);
        return MLPV_FAIL(err, MLPV_EIO, "%s '%s' is %s, not a file", what, path, kind(st.st_mode));
    }
    if ((unsigned long long)st.st_size > MLPV_MAX_INPUT_BYTES) {
        close(fd);
        return MLPV_FAIL(err, MLPV_EIO, "%s '%s' is %.0f MiB, more than the %zu MiB an input may have",
                         what, path, (double)st.st_size / 1048576.0, MLPV_MAX_INPUT_BYTES >> 20);
    }
    int fl = fcntl(fd, F_GETFL);
    if (fl != -1) (void)fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
    FILE *f = fdopen(fd, "rb");
    if (!f) {
        int e = errno;
        close(fd);
        return MLPV_FAIL(err, e == ENOMEM ? MLPV_ENOMEM : MLPV_EIO, "cannot open %s '%s'", what, path);
    }
    *out = f;
    return MLPV_OK;
}

mlpv_status mlpv__input_read_stream(FILE *f, const char *path, const char *what, char **text,
                                    size_t *len, mlpv_error *err)
{
    *text = NULL;
    if (len) *len = 0;
    mlpv_status st = MLPV_OK;
    char *buf = NULL;
    size_t n = 0, cap = 0;
    struct stat sb; /* a regular file: its size, so one allocation does */
    size_t first =
        fstat(fileno(f), &sb) == 0 && S_ISREG(sb.st_mode) ? (size_t)sb.st_size + 4097 : 16384;
    for (;;) {
        if (cap - n < 4096) {
            size_t nc = cap ? 2 * cap : first;
            if (nc > MLPV_MAX_INPUT_BYTES + 4097) nc = MLPV_MAX_INPUT_BYTES + 4097;
            char *nb = realloc(buf, nc);
            if (!nb) {
                st = MLPV_FAIL(err, MLPV_ENOMEM, "reading %s '%s'", what, path);
                goto done;
            }
            buf = nb, cap = nc;
        }
        size_t r = fread(buf + n, 1, cap - n - 1, f);
        n += r;
        if (n > MLPV_MAX_INPUT_BYTES) { /* a stream, or a file that grew while being read */
            st = MLPV_FAIL(err, MLPV_EIO, "%s '%s' is more than the %zu MiB an input may have", what,
                           path, MLPV_MAX_INPUT_BYTES >> 20);
            goto done;
        }
        if (r == 0) break;
    }
    if (ferror(f)) {
        st = MLPV_FAIL(err, MLPV_EIO, "cannot read %s '%s'", what, path);
        goto done;
    }
    buf[n] = '\0';
    if (strlen(buf) != n) {
        st = MLPV_FAIL(err, MLPV_EIO, "%s '%s' contains a NUL byte (not a text file)", what, path);
        goto done;
    }
    *text = buf, buf = NULL;
    if (len) *len = n;
done:
    free(buf);
    return st;
}

mlpv_status mlpv__input_read(const char *path, const char *what, char **text, size_t *len,
                             mlpv_error *err)
{
    *text = NULL;
    if (len) *len = 0;
    FILE *f;
    mlpv_status st = mlpv__input_open(path, what, &f, err);
    if (st) return st;
    st = mlpv__input_read_stream(f, path, what, text, len, err);
    fclose(f);
    return st;
}

long mlpv__input_getline(char **line, size_t *cap, FILE *f, size_t *total, const char *path,
                         mlpv_error *err)
{
    size_t n = 0;
    int ch;
    while ((ch = getc(f)) != EOF) {
        if (*total >= MLPV_MAX_INPUT_BYTES) {
            MLPV_FAIL(err, MLPV_EIO, "'%s' is more than the %zu MiB an input may have", path,
                      MLPV_MAX_INPUT_BYTES >> 20);
            return -2;
        }
        (*total)++;
        if (ch == '\0') {
            MLPV_FAIL(err, MLPV_EIO, "'%s' contains a NUL byte (not a text file)", path);
            return -2;
        }
        if (n + 2 > *cap) {
            size_t nc = *cap ? 2 * *cap : 256;
            char *t = realloc(*line, nc);
            if (!t) {
                MLPV_FAIL(err, MLPV_ENOMEM, "reading '%s'", path);
                return -2;
            }
            *line = t, *cap = nc;
        }
        (*line)[n++] = (char)ch;
        if (ch == '\n') break;
    }
    if (ch == EOF && ferror(f)) {
        MLPV_FAIL(err, MLPV_EIO, "cannot read '%s': %s", path, strerror(errno));
        return -2;
    }
    if (n == 0) return -1;
    (*line)[n] = '\0';
    return (long)n;
}
