/* gnuplot children, started now and waited for later (gnuplot_run.h). */
#include "gnuplot_run.h"

#include "afile.h"
#include "gpbuf.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define JOBS 16

enum { FREE = 0, RUNNING, CLAIMED, DONE };

/* One PNG a job draws: its temporary file, its final name, the script that draws it. */
typedef struct {
    int tmp_slot;
    char tmp[1200], final[1200], script[256], png[256];
} plot;

/* One gnuplot process: started for one script (its argument), or started early reading
 * its commands from `in` and fed scripts as they are written (a session, prestart). */
typedef struct {
    int state;
    long seq; /* start order */
    pid_t pid;
    int fd;   /* gnuplot's messages */
    int in;   /* a session's command socket; -1: none, or closed */
    int child_slot;
    int nplots;
    plot plots[MLPV__GNUPLOT_SESSION_PLOTS];
    char dir[1200]; /* a session's folder */
    mlpv_status s;  /* once DONE */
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

/* The first of j's plots whose PNG is not complete (the one a failure stopped), else 0. */
static int first_incomplete(const job *j)
{
    for (int i = 0; i < j->nplots; i++)
        if (!png_complete(j->plots[i].tmp)) return i;
    return 0;
}

/* Reap j (end a session's input, read its messages to the end first), check its PNGs and
 * rename them into place: all of them, or none when gnuplot failed or one is incomplete. */
static void collect(job *j)
{
    char out[400] = "", buf[256];
    size_t used = 0;
    ssize_t k;
    if (j->in >= 0) close(j->in), j->in = -1; /* end of input: gnuplot exits after the last */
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
    int bad = j->nplots ? first_incomplete(j) : 0;
    if (rc != 0) {
        while (used > 0 && (out[used - 1] == '\n' || out[used - 1] == ' ')) out[--used] = '\0';
        for (char *c = out; *c; c++)
            if ((unsigned char)*c < 0x20 || *c == 0x7f) *c = ' ';
        j->s = MLPV_FAIL(&j->err, MLPV_EIO, "gnuplot %s failed (status %d)%s%s",
                         j->nplots ? j->plots[bad].script : "(started before its scripts)",
                         WIFEXITED(rc) ? WEXITSTATUS(rc) : rc, out[0] ? ": " : "", out);
    } else if (j->nplots && !png_complete(j->plots[bad].tmp)) {
        j->s = MLPV_FAIL(&j->err, MLPV_EIO, "gnuplot %s wrote an incomplete %s (disk full?)",
                         j->plots[bad].script, j->plots[bad].png);
    }
    for (int i = 0; i < j->nplots; i++) {
        plot *q = &j->plots[i];
        if (!j->s) {
            mlpv__tmp_stage_note(q->final); /* before the rename: a signal in between finds it */
            if (rename(q->tmp, q->final) != 0)
                j->s = MLPV_FAIL(&j->err, MLPV_EIO, "cannot rename onto %s: %s", q->final,
                                 strerror(errno));
            else
                q->tmp[0] = '\0';
        }
        if (q->tmp[0]) unlink(q->tmp);
        mlpv__tmp_release(q->tmp_slot);
    }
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

/* Fork and exec gnuplot for j with argv (child: async-signal-safe calls only until exec);
 * its standard input from in (-1: /dev/null). */
static pthread_mutex_t spawn_mu = PTHREAD_MUTEX_INITIALIZER;

static int spawn_locked(job *j, const char *exe, const char *dir, char *const *argv, int in)
{
    int fds[2];
    if (pipe(fds) != 0) return -1;
    /* no other child may hold either end: one holding the write end keeps this job's read
     * from ending (a session, waiting for its input to end, would never let it end) */
    fcntl(fds[0], F_SETFD, FD_CLOEXEC), fcntl(fds[1], F_SETFD, FD_CLOEXEC);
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
        int nul = in >= 0 ? in : open("/dev/null", O_RDONLY);
        if (nul >= 0) dup2(nul, 0);
        dup2(fds[1], 1), dup2(fds[1], 2);
        /* dup2 onto itself keeps FD_CLOEXEC (the pipe or socket got 0..2 when the caller had
         * closed them): clear it, gnuplot needs all three */
        fcntl(0, F_SETFD, 0), fcntl(1, F_SETFD, 0), fcntl(2, F_SETFD, 0);
        if (chdir(dir) != 0) _exit(126);
        execv(exe, argv);
        _exit(127);
    }
    close(fds[1]);
    j->pid = pid, j->fd = fds[0];
    j->child_slot = mlpv__tmp_child_register((int)pid);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    return 0;
}

/* One spawn at a time: another thread's fork between our pipe() and close(fds[1]) would
 * hand its gnuplot our pipe's write end (this library's only fork). */
static int spawn(job *j, const char *exe, const char *dir, char *const *argv, int in)
{
    pthread_mutex_lock(&spawn_mu);
    int r = spawn_locked(j, exe, dir, argv, in);
    int e = errno;
    pthread_mutex_unlock(&spawn_mu);
    errno = e;
    return r;
}

/* A FREE job claimed (CLAIMED, a new seq), after waiting for the oldest while
 * MLPV__GNUPLOT_RUNNING run. NULL with err set when all JOBS are taken. */
static job *claim_free(mlpv_error *err)
{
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
        return NULL;
    }
    memset(j, 0, sizeof *j);
    j->state = CLAIMED, j->seq = next_seq++, j->child_slot = -1, j->in = -1, j->fd = -1;
    pthread_mutex_unlock(&mu);
    return j;
}

static void set_state(job *j, int state)
{
    pthread_mutex_lock(&mu);
    j->state = state;
    pthread_mutex_unlock(&mu);
}

/* The temporary PNG of q (dir/.PNG.tmp.XXXXXX, registered for the signal handler). */
static int make_tmp(plot *q, const char *dir, const char *script, const char *png, mlpv_error *err)
{
    q->tmp_slot = -1;
    int n1 = snprintf(q->tmp, sizeof q->tmp, "%s/.%s.tmp.XXXXXX", dir, png);
    int n2 = snprintf(q->final, sizeof q->final, "%s/%s", dir, png);
    int n3 = snprintf(q->script, sizeof q->script, "%s", script);
    int n4 = snprintf(q->png, sizeof q->png, "%s", png);
    if (n1 < 0 || n2 < 0 || (size_t)n1 >= sizeof q->tmp || (size_t)n2 >= sizeof q->final ||
        n3 < 0 || n4 < 0 || (size_t)n3 >= sizeof q->script || (size_t)n4 >= sizeof q->png) {
        MLPV_FAIL(err, MLPV_EINVAL, "output path is too long");
        return -1;
    }
    int fd = mkstemp(q->tmp);
    if (fd < 0) {
        MLPV_FAIL(err, MLPV_EIO, "cannot create %s: %s", q->final, strerror(errno));
        return -1;
    }
    q->tmp_slot = mlpv__tmp_register(q->tmp);
    (void)fchmod(fd, 0644);
    close(fd);
    return 0;
}

static void drop_tmp(plot *q)
{
    unlink(q->tmp);
    mlpv__tmp_release(q->tmp_slot);
}

int mlpv__gnuplot_prestart(const char *dir, mlpv_error *err)
{
    char exe[1024];
    if (!mlpv__gnuplot_find(exe, sizeof exe)) {
        MLPV_FAIL(err, MLPV_EIO, "cannot run gnuplot: %s", strerror(ENOENT));
        return -1;
    }
    job *j = claim_free(err);
    if (!j) return -1;
    int sv[2] = {-1, -1};
    if ((size_t)snprintf(j->dir, sizeof j->dir, "%s", dir) >= sizeof j->dir) {
        MLPV_FAIL(err, MLPV_EINVAL, "output path is too long");
    } else if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
        MLPV_FAIL(err, MLPV_EIO, "cannot run gnuplot: %s", strerror(errno));
    } else {
        char *argv[] = {"gnuplot", NULL}; /* commands from the socket: a stream, no terminal */
        int e = spawn(j, exe, dir, argv, sv[1]) == 0 ? 0 : errno;
        close(sv[1]);
        if (!e) {
            j->in = sv[0];
            set_state(j, RUNNING);
            return (int)(j - jobs);
        }
        close(sv[0]);
        MLPV_FAIL(err, MLPV_EIO, "cannot run gnuplot: %s", strerror(e));
    }
    set_state(j, FREE);
    return -1;
}

/* The open session of dir with the fewest plots, claimed; NULL if none. */
static job *claim_session(const char *dir)
{
    job *best = NULL;
    pthread_mutex_lock(&mu);
    for (int i = 0; i < JOBS; i++) {
        job *j = &jobs[i];
        if (j->state == RUNNING && j->in >= 0 && j->nplots < MLPV__GNUPLOT_SESSION_PLOTS &&
            !strcmp(j->dir, dir) && (!best || j->nplots < best->nplots))
            best = j;
    }
    if (best) best->state = CLAIMED;
    pthread_mutex_unlock(&mu);
    return best;
}

/* Hand script to session j: a fresh state (reset), outfile, the script, the PNG closed. 0 if
 * gnuplot took it; -1 if it is gone (the session is closed, the PNG not made). */
static int feed(job *j, const char *script, const char *png, mlpv_error *err)
{
    plot *q = &j->plots[j->nplots];
    if (make_tmp(q, j->dir, script, png, err)) return 1;
    mlpv_gpbuf b = {0};
    mlpv__gp(&b, "reset\noutfile = ");
    mlpv__gp_string(&b, strrchr(q->tmp, '/') + 1);
    mlpv__gp(&b, "\nload ");
    mlpv__gp_string(&b, script);
    mlpv__gp(&b, "\nunset output\n");
    size_t done = 0;
    while (!b.bad && done < b.n) { /* MSG_NOSIGNAL: a gnuplot that died is no SIGPIPE */
        ssize_t k = send(j->in, b.s + done, b.n - done, MSG_NOSIGNAL);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) break;
        done += (size_t)k;
    }
    int ok = !b.bad && done == b.n;
    free(b.s);
    if (ok) {
        j->nplots++;
        return 0;
    }
    drop_tmp(q);
    close(j->in), j->in = -1; /* no more scripts for it; its messages tell at the wait */
    return -1;
}

int mlpv__gnuplot_start(const char *dir, const char *script, const char *png, mlpv_error *err)
{
    job *j;
    while ((j = claim_session(dir))) { /* a gnuplot already waiting in dir */
        int r = feed(j, script, png, err);
        set_state(j, RUNNING);
        if (r == 0) return (int)(j - jobs);
        if (r > 0) return -1; /* err set */
    }
    char exe[1024];
    if (!mlpv__gnuplot_find(exe, sizeof exe)) {
        MLPV_FAIL(err, MLPV_EIO, "cannot run gnuplot: %s", strerror(ENOENT));
        return -1;
    }
    if (!(j = claim_free(err))) return -1;
    plot *q = &j->plots[0];
    if (make_tmp(q, dir, script, png, err) == 0) {
        char arg[300]; /* ".NAME.png.tmp.XXXXXX": png is a plain name from the writers */
        snprintf(arg, sizeof arg, "outfile='%s'", strrchr(q->tmp, '/') + 1);
        char *argv[] = {"gnuplot", "-e", arg, q->script, NULL};
        j->nplots = 1;
        if (spawn(j, exe, dir, argv, -1) == 0) {
            set_state(j, RUNNING);
            return (int)(j - jobs);
        }
        MLPV_FAIL(err, MLPV_EIO, "cannot run gnuplot: %s", strerror(errno));
        drop_tmp(q);
    }
    set_state(j, FREE);
    return -1;
}

mlpv_status mlpv__gnuplot_wait(int id, mlpv_error *err)
{
    if (id >= JOBS) return MLPV_FAIL(err, MLPV_EINVAL, "no such plot");
    pthread_mutex_lock(&mu);
    int never = next_seq == 1; /* no job yet: the table (16 pages) stays untouched */
    pthread_mutex_unlock(&mu);
    if (never) return MLPV_OK;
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
