/* gnuplot children, started now and waited for later (gnuplot_run.h). */
#include "gnuplot_run.h"

#include "afile.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define JOBS 16

enum { FREE = 0, RUNNING, CLAIMED, DONE };

typedef struct {
    int state;
    long seq; /* start order */
    pid_t pid;
    int fd;   /* gnuplot's messages */
    int child_slot, tmp_slot;
    char tmp[1200], final[1200], script[256], png[256];
    mlpv_status s; /* once DONE */
    mlpv_error err;
} job;

static job jobs[JOBS];
static long next_seq = 1;
static pthread_mutex_t mu = PTHREAD_MUTEX_INITIALIZER;

int mlpv__gnuplot_find(char *buf, size_t size)
{
    /* absolute entries only: gnuplot runs inside the output folder, where a relative entry
     * (".") could pick a `gnuplot` shipped with the files */
    const char *path = getenv("PATH");
    if (!path) path = "/usr/local/bin:/usr/bin:/bin";
    for (const char *p = path; *p;) {
        size_t n = strcspn(p, ":");
        if (n > 0 && p[0] == '/') {
            int k = snprintf(buf, size, "%.*s/gnuplot", (int)n, p);
            struct stat st;
            if (k > 0 && (size_t)k < size && stat(buf, &st) == 0 && S_ISREG(st.st_mode) &&
                access(buf, X_OK) == 0)
                return 1;
        }
        p += n;
        if (*p == ':') p++;
    }
    return 0;
}

/* A PNG that gnuplot finished: the signature and, last, an IEND chunk. */
static int png_complete(const char *path)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
    unsigned char head[8], tail[12];
    int ok = 0;
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    if (fread(head, 1, 8, f) == 8 && !memcmp(head, sig, 8) && fseek(f, -12, SEEK_END) == 0 &&
        fread(tail, 1, 12, f) == 12 && !memcmp(tail, iend, 12))
        ok = 1;
    fclose(f);
    return ok;
}

/* Reap j (read its messages to the end first), check the PNG and rename it into place. */
static void collect(job *j)
{
    char out[400] = "", buf[256];
    size_t used = 0;
    ssize_t k;
    while ((k = read(j->fd, buf, sizeof buf)) != 0) { /* keep the first messages */
        if (k < 0) {
            if (errno == EINTR) continue;
            break;
        }
        size_t take = used + (size_t)k < sizeof out ? (size_t)k : sizeof out - 1 - used;
        memcpy(out + used, buf, take), used += take;
    }
    out[used] = '\0';
    close(j->fd);
    int rc = -1;
    while (waitpid(j->pid, &rc, 0) < 0 && errno == EINTR) {}
    mlpv__tmp_child_release(j->child_slot);
    mlpv_error_clear(&j->err);
    j->s = MLPV_OK;
    if (rc != 0) {
        while (used > 0 && (out[used - 1] == '\n' || out[used - 1] == ' ')) out[--used] = '\0';
        for (char *c = out; *c; c++)
            if ((unsigned char)*c < 0x20 || *c == 0x7f) *c = ' ';
        j->s = MLPV_FAIL(&j->err, MLPV_EIO, "gnuplot %s failed (status %d)%s%s", j->script,
                         WIFEXITED(rc) ? WEXITSTATUS(rc) : rc, out[0] ? ": " : "", out);
    } else if (!png_complete(j->tmp)) {
        j->s = MLPV_FAIL(&j->err, MLPV_EIO, "gnuplot %s wrote an incomplete %s (disk full?)",
                         j->script, j->png);
    } else {
        mlpv__tmp_stage_note(j->final); /* before the rename: a signal in between finds it */
        if (rename(j->tmp, j->final) != 0)
            j->s = MLPV_FAIL(&j->err, MLPV_EIO, "cannot rename onto %s: %s", j->final, strerror(errno));
        else
            j->tmp[0] = '\0';
    }
    if (j->tmp[0]) unlink(j->tmp);
    mlpv__tmp_release(j->tmp_slot);
}

/* The oldest running job, claimed for collecting (NULL: none). Under mu. */
static job *claim_oldest(void)
{
    job *o = NULL;
    for (int i = 0; i < JOBS; i++)
        if (jobs[i].state == RUNNING && (!o || jobs[i].seq < o->seq)) o = &jobs[i];
    if (o) o->state = CLAIMED;
    return o;
}

static int running(void)
{
    int n = 0;
    for (int i = 0; i < JOBS; i++) n += jobs[i].state == RUNNING || jobs[i].state == CLAIMED;
    return n;
}

/* Fork and exec gnuplot for j (child: async-signal-safe calls only until exec). */
static int spawn(job *j, const char *exe, const char *dir, const char *arg)
{
    int fds[2];
    if (pipe(fds) != 0) return -1;
    fcntl(fds[0], F_SETFD, FD_CLOEXEC); /* later children must not hold it open */
    fflush(NULL);
    sigset_t block, old; /* no signal between the fork and the child's registration */
    sigemptyset(&block);
    sigaddset(&block, SIGINT), sigaddset(&block, SIGTERM), sigaddset(&block, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &block, &old);
    pid_t pid = fork();
    if (pid < 0) {
        int e = errno;
        pthread_sigmask(SIG_SETMASK, &old, NULL);
        close(fds[0]), close(fds[1]);
        errno = e;
        return -1;
    }
    if (pid == 0) {
        sigprocmask(SIG_SETMASK, &old, NULL);
        int nul = open("/dev/null", O_RDONLY);
        if (nul >= 0) dup2(nul, 0);
        dup2(fds[1], 1), dup2(fds[1], 2);
        if (chdir(dir) != 0) _exit(126);
        char *argv[] = {"gnuplot", "-e", (char *)arg, j->script, NULL};
        execv(exe, argv);
        _exit(127);
    }
    close(fds[1]);
    j->pid = pid, j->fd = fds[0];
    j->child_slot = mlpv__tmp_child_register((int)pid);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    return 0;
}

int mlpv__gnuplot_start(const char *dir, const char *script, const char *png, mlpv_error *err)
{
    char exe[1024], arg[300];
    if (!mlpv__gnuplot_find(exe, sizeof exe)) {
        MLPV_FAIL(err, MLPV_EIO, "cannot run gnuplot: %s", strerror(ENOENT));
        return -1;
    }
    pthread_mutex_lock(&mu);
    while (running() >= MLPV__GNUPLOT_RUNNING) { /* the cores are few: wait for the oldest */
        job *o = claim_oldest();
        if (!o) break; /* only others' claimed jobs: go on */
        pthread_mutex_unlock(&mu);
        collect(o);
        pthread_mutex_lock(&mu);
        o->state = DONE;
    }
    job *j = NULL;
    for (int i = 0; i < JOBS && !j; i++)
        if (jobs[i].state == FREE) j = &jobs[i];
    if (!j) {
        pthread_mutex_unlock(&mu);
        MLPV_FAIL(err, MLPV_EIO, "more than %d plots waiting", JOBS);
        return -1;
    }
    memset(j, 0, sizeof *j);
    j->state = CLAIMED, j->seq = next_seq++, j->tmp_slot = -1, j->child_slot = -1;
    pthread_mutex_unlock(&mu);
    int n1 = snprintf(j->tmp, sizeof j->tmp, "%s/.%s.tmp.XXXXXX", dir, png);
    int n2 = snprintf(j->final, sizeof j->final, "%s/%s", dir, png);
    int n3 = snprintf(j->script, sizeof j->script, "%s", script);
    int n4 = snprintf(j->png, sizeof j->png, "%s", png);
    int fd = -1;
    if (n1 < 0 || n2 < 0 || (size_t)n1 >= sizeof j->tmp || (size_t)n2 >= sizeof j->final ||
        n3 < 0 || n4 < 0 || (size_t)n3 >= sizeof j->script || (size_t)n4 >= sizeof j->png) {
        MLPV_FAIL(err, MLPV_EINVAL, "output path is too long");
    } else if ((fd = mkstemp(j->tmp)) < 0) {
        MLPV_FAIL(err, MLPV_EIO, "cannot create %s: %s", j->final, strerror(errno));
    } else {
        j->tmp_slot = mlpv__tmp_register(j->tmp);
        (void)fchmod(fd, 0644);
        close(fd);
        /* ".NAME.png.tmp.XXXXXX": png is a plain name from the writers, no quote inside */
        snprintf(arg, sizeof arg, "outfile='%s'", strrchr(j->tmp, '/') + 1);
        if (spawn(j, exe, dir, arg) == 0) {
            pthread_mutex_lock(&mu);
            j->state = RUNNING;
            int id = (int)(j - jobs);
            pthread_mutex_unlock(&mu);
            return id;
        }
        MLPV_FAIL(err, MLPV_EIO, "cannot run gnuplot: %s", strerror(errno));
        unlink(j->tmp);
        mlpv__tmp_release(j->tmp_slot);
    }
    pthread_mutex_lock(&mu);
    j->state = FREE;
    pthread_mutex_unlock(&mu);
    return -1;
}

mlpv_status mlpv__gnuplot_wait(int id, mlpv_error *err)
{
    if (id >= JOBS) return MLPV_FAIL(err, MLPV_EINVAL, "no such plot");
    for (;;) { /* collect the matching running jobs, oldest first */
        pthread_mutex_lock(&mu);
        job *o = NULL;
        for (int i = 0; i < JOBS; i++)
            if (jobs[i].state == RUNNING && (id < 0 || i == id) && (!o || jobs[i].seq < o->seq))
                o = &jobs[i];
        if (o) o->state = CLAIMED;
        pthread_mutex_unlock(&mu);
        if (!o) break;
        collect(o);
        pthread_mutex_lock(&mu);
        o->state = DONE;
        pthread_mutex_unlock(&mu);
    }
    mlpv_status s = MLPV_OK;
    long first = 0;
    pthread_mutex_lock(&mu);
    for (int i = 0; i < JOBS; i++) { /* report the first failure in start order, free all */
        job *j = &jobs[i];
        if (j->state != DONE || (id >= 0 && i != id)) continue;
        if (j->s && (!first || j->seq < first)) {
            first = j->seq, s = j->s;
            if (err) *err = j->err;
        }
        j->state = FREE;
    }
    pthread_mutex_unlock(&mu);
    return s;
}

void mlpv__gnuplot_cancel(void)
{
    pthread_mutex_lock(&mu);
    for (int i = 0; i < JOBS; i++)
        if (jobs[i].state == RUNNING) kill(jobs[i].pid, SIGKILL);
    pthread_mutex_unlock(&mu);
    mlpv__gnuplot_wait(-1, NULL); /* reaps them: killed, so no PNG is renamed */
}
