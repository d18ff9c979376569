/* A run's result files written into a staging folder and moved into DIR together
 * (stage.h). */
#include "stage.h"

#include "afile.h"
#include "gnuplot_run.h"

#include <dirent.h>
#include <errno.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAX_FILES 256 /* a run writes about 20 */

/* Hold back the signals that remove the staging folder (tmpfiles.c) for a moment. */
static void block_signals(sigset_t *old)
{
    sigset_t block;
    sigemptyset(&block);
    sigaddset(&block, SIGINT), sigaddset(&block, SIGTERM), sigaddset(&block, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &block, old);
}

mlpv_status mlpv__stage_open(mlpv__stage *st, const char *dir, mlpv_error *err)
{
    memset(st, 0, sizeof *st);
    if (!dir || !dir[0]) return MLPV_FAIL(err, MLPV_EINVAL, "no output folder");
    int n1 = snprintf(st->dir, sizeof st->dir, "%s", dir);
    int n2 = snprintf(st->path, sizeof st->path, "%s/.mlpv-run.XXXXXX", dir);
    if (n1 < 0 || n2 < 0 || (size_t)n1 >= sizeof st->dir || (size_t)n2 >= sizeof st->path)
        return MLPV_FAIL(err, MLPV_EINVAL, "output path is too long");
    sigset_t old; /* no signal between creating the folder and registering it */
    block_signals(&old);
    mlpv_status s = MLPV_OK;
    if (!mkdtemp(st->path)) {
        s = MLPV_FAIL(err, MLPV_EIO, "cannot write into the output folder %s: %s", dir,
                      strerror(errno));
    } else if (mlpv__tmp_stage_begin(st->path) != 0) {
        rmdir(st->path);
        s = MLPV_FAIL(err, MLPV_EINVAL, "another run's files are being written");
    } else {
        (void)chmod(st->path, 0755); /* mkdtemp makes 0700; the files inside are shared */
        st->open = 1;
    }
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    return s;
}

/* The plain files of the stage (no dot names: temporary files, kept copies), sorted. */
static int cmp_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static int list_files(const char *path, char **names, int max, int dots)
{
    DIR *d = opendir(path);
    if (!d) return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) && n < max) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        if (e->d_name[0] == '.' && !dots) continue;
        if (!(names[n] = strdup(e->d_name))) break;
        n++;
    }
    closedir(d);
    qsort(names, (size_t)n, sizeof *names, cmp_name);
    return n;
}

static void free_names(char **names, int n)
{
    for (int i = 0; i < n; i++) free(names[i]);
}

static void remove_all(const char *path)
{
    char *names[MAX_FILES];
    int n = list_files(path, names, MAX_FILES, 1);
    for (int i = 0; i < n; i++) {
        char p[1400];
        if (snprintf(p, sizeof p, "%s/%s", path, names[i]) < (int)sizeof p) unlink(p);
    }
    if (n > 0) free_names(names, n);
    rmdir(path);
}

void mlpv__stage_abort(mlpv__stage *st)
{
    if (!st || !st->open) return;
    mlpv__gnuplot_cancel(); /* the plots still drawing into it */
    remove_all(st->path);
    mlpv__tmp_stage_end();
    st->open = 0;
}

void mlpv__stage_name_dir(const mlpv__stage *st, mlpv_error *err)
{
    if (!st || !err || !st->path[0]) return;
    char out[sizeof err->message];
    size_t n = 0, lp = strlen(st->path), ld = strlen(st->dir);
    for (const char *m = err->message; *m && n + 1 < sizeof out;) {
        if (!strncmp(m, st->path, lp)) {
            size_t k = ld < sizeof out - 1 - n ? ld : sizeof out - 1 - n;
            memcpy(out + n, st->dir, k), n += k, m += lp;
        } else {
            out[n++] = *m++;
        }
    }
    out[n] = '\0';
    memcpy(err->message, out, n + 1);
}

/* A kept copy of DIR/name while the new one replaces it: a hard link in the stage (DIR/name
 * never goes missing), else the file itself moved aside. */
typedef enum { NONE, LINKED, MOVED } kept;

static int join(char *buf, size_t size, const char *a, const char *pre, const char *b)
{
    int k = snprintf(buf, size, "%s/%s%s", a, pre, b);
    return k >= 0 && (size_t)k < size;
}

/* Put back the first n files moved (and file n, moved aside but not replaced). */
static void put_back(const mlpv__stage *st, char **names, const kept *how, int n, int failed_moved)
{
    for (int i = n; i >= 0; i--) {
        char to[1200], old[1400];
        if (!join(to, sizeof to, st->dir, "", names[i]) ||
            !join(old, sizeof old, st->path, ".old.", names[i]))
            continue;
        if (i == n) { /* its rename failed: only a file moved aside must come back */
            if (how[i] == MOVED && failed_moved) rename(old, to);
            continue;
        }
        if (how[i] == NONE) unlink(to);
        else rename(old, to); /* the old inode back onto the name, atomically */
    }
}

static int test_failure_at(void)
{
    const char *e = getenv("MLPV_TEST_STAGE_FAIL"); /* tests only (stage.h) */
    return e ? atoi(e) : 0;
}

/* Move the listed files into DIR; on failure put back what moved. */
static mlpv_status move_in(const mlpv__stage *st, char **names, int n, mlpv_error *err)
{
    kept how[MAX_FILES];
    int fail_at = test_failure_at();
    for (int i = 0; i < n; i++) {
        char from[1400], to[1200], old[1400];
        if (!join(from, sizeof from, st->path, "", names[i]) ||
            !join(to, sizeof to, st->dir, "", names[i]) ||
            !join(old, sizeof old, st->path, ".old.", names[i])) {
            put_back(st, names, how, i, 0);
            return MLPV_FAIL(err, MLPV_EINVAL, "output path is too long");
        }
        how[i] = NONE;
        if (link(to, old) == 0) how[i] = LINKED;
        else if (errno != ENOENT && rename(to, old) == 0) how[i] = MOVED;
        else if (errno != ENOENT) {
            int e = errno;
            put_back(st, names, how, i, 0);
            return MLPV_FAIL(err, MLPV_EIO, "cannot keep %s while replacing it: %s", to, strerror(e));
        }
        int bad = fail_at == i + 1 ? (errno = EIO, 1) : rename(from, to) != 0;
        if (bad) {
            int e = errno;
            put_back(st, names, how, i, 1);
            return MLPV_FAIL(err, MLPV_EIO, "cannot move %s into %s: %s%s", names[i], st->dir,
                             strerror(e), fail_at ? " (MLPV_TEST_STAGE_FAIL)" : "");
        }
    }
    return MLPV_OK;
}

/* Before anything moves: a name of the run that is a folder in DIR cannot be replaced. */
static mlpv_status check_targets(const mlpv__stage *st, char **names, int n, mlpv_error *err)
{
    for (int i = 0; i < n; i++) {
        char to[1200];
        struct stat s;
        if (!join(to, sizeof to, st->dir, "", names[i]))
            return MLPV_FAIL(err, MLPV_EINVAL, "output path is too long");
        if (lstat(to, &s) == 0 && S_ISDIR(s.st_mode))
            return MLPV_FAIL(err, MLPV_EIO, "%s is a folder: not replaced by the result file", to);
    }
    return MLPV_OK;
}

/* The names of files that this run did not write: an earlier run's, removed. */
static void remove_stale(const mlpv__stage *st, char **names, int n, const char *const *files)
{
    for (const char *const *f = files; f && *f; f++) {
        int written = 0;
        for (int i = 0; i < n && !written; i++) written = !strcmp(names[i], *f);
        char p[1200];
        struct stat s;
        if (!written && join(p, sizeof p, st->dir, "", *f) && lstat(p, &s) == 0 && !S_ISDIR(s.st_mode))
            unlink(p);
    }
}

mlpv_status mlpv__stage_commit(mlpv__stage *st, const char *const *files, mlpv_error *err)
{
    if (!st || !st->open) return MLPV_FAIL(err, MLPV_EINVAL, "no staging folder");
    mlpv_status s = mlpv__gnuplot_wait(-1, err); /* every plot drawn, or the first failure */
    if (s) {
        mlpv__stage_name_dir(st, err);
        mlpv__stage_abort(st);
        return s;
    }
    char *names[MAX_FILES];
    int n = list_files(st->path, names, MAX_FILES, 0);
    if (n < 0) s = MLPV_FAIL(err, MLPV_EIO, "cannot read %s: %s", st->path, strerror(errno));
    else if (n == MAX_FILES) s = MLPV_FAIL(err, MLPV_EINVAL, "more than %d result files", MAX_FILES - 1);
    if (!s) s = check_targets(st, names, n, err);
    if (!s) {
        sigset_t old; /* no signal between the first move and the last: a mixed set */
        block_signals(&old);
        s = move_in(st, names, n, err);
        if (!s) remove_stale(st, names, n, files);
        mlpv__stage_abort(st); /* the kept copies, and the folder */
        pthread_sigmask(SIG_SETMASK, &old, NULL);
    }
    if (n > 0) free_names(names, n);
    if (s) {
        mlpv__stage_name_dir(st, err);
        mlpv__stage_abort(st);
    }
    return s;
}
