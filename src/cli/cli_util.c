/* Flags, messages, progress and the output folder shared by the subcommands. */
#include "cli.h"
#include "input_file.h"

#include "mlpv/plot.h"

#include <errno.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* The ranks of an MPI job but rank 0 print nothing (cli_sweep.c). */
static int silent = 0;

void cli_set_silent(int on)
{
    silent = on;
}

void cli_error(const char *fmt, ...)
{
    if (silent) return;
    char buf[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    fputs("mlpv: ", stderr);
    /* messages quote keys and names from files: a control byte (an escape sequence, a
     * carriage return) is shown as \xNN, never sent to the terminal */
    for (const unsigned char *c = (const unsigned char *)buf; *c; c++)
        if (*c < 0x20 || *c == 0x7f) fprintf(stderr, "\\x%02x", *c);
        else if (c[0] == 0xc2 && c[1] >= 0x80 && c[1] <= 0x9f) /* C1: U+0080..U+009F */
            fprintf(stderr, "\\u%04x", c[1]), c++;
        else fputc(*c, stderr);
    fputc('\n', stderr);
}

void cli_report_error(const char *file, const mlpv_error *e)
{
    char buf[1024];
    mlpv_error_format(e, buf, sizeof buf);
    if (file && file[0] && !(e && !e->path[0] && strstr(e->message, file)))
        cli_error("%s: %s", file, buf); /* unless the message names the file already */
    else
        cli_error("%s", buf);
}

int cli_load_status(mlpv_status s)
{
    return (s == MLPV_ENOMEM || s == MLPV_ENUMERIC || s == MLPV_ESOLVER) ? CLI_FAILED : CLI_USAGE;
}

int cli_stage_open(mlpv__stage *st, const char *dir)
{
    mlpv_error err;
    mlpv_error_clear(&err);
    memset(st, 0, sizeof *st); /* abort-safe whatever happens */
    if (!mlpv_report_mkdir(dir, &err) && !mlpv__stage_open(st, dir, &err)) return CLI_OK;
    cli_report_error(NULL, &err);
    return CLI_FAILED;
}

int cli_stage_fail(mlpv__stage *st, mlpv_error *err)
{
    mlpv__stage_name_dir(st, err);
    mlpv__stage_abort(st);
    cli_report_error(NULL, err);
    return CLI_FAILED;
}

static void say_nothing_kept(const char *dir)
{
    cli_error("%s: nothing of this run was kept (the folder holds what it held before)", dir);
}

int cli_stage_commit(mlpv__stage *st, const char *const *files)
{
    mlpv_error err;
    mlpv_error_clear(&err);
    if (!mlpv__stage_commit(st, files, &err)) return CLI_OK;
    cli_report_error(NULL, &err);
    say_nothing_kept(st->dir);
    return CLI_FAILED;
}

void cli_stage_abandon(mlpv__stage *st)
{
    int was_open = st->open;
    mlpv__stage_abort(st); /* st->dir stays as it was */
    if (was_open) say_nothing_kept(st->dir);
}

int cli_gnuplot(void)
{
    static int known = 0, have = 0; /* the CLI is single-threaded here */
    if (!known) have = mlpv_plot_gnuplot_available(), known = 1;
    return have;
}

void cli_default_outdir(char *buf, size_t size, const char *name)
{
    char safe[128];
    size_t n = 0;
    for (const char *c = name ? name : ""; *c && n + 1 < sizeof safe; c++) {
        int ok = (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
                 *c == '-' || *c == '_' || *c == '.';
        if (n == 0 && *c == '.') ok = 0; /* no hidden folder */
        safe[n++] = ok ? *c : '_';
    }
    safe[n] = '\0';
    if (n == 0 || !strcmp(safe, ".") || !strcmp(safe, ".."))
        snprintf(safe, sizeof safe, "scenario");
    snprintf(buf, size, "out/%s", safe);
}

/* Match "--name" or "--name=value" (value flags only). Returns 1 and sets *inline_value. */
static int flag_is(const char *arg, const char *name, int has_value, const char **inline_value)
{
    size_t n = strlen(name);
    *inline_value = NULL;
    if (strncmp(arg, name, n) != 0) return 0;
    if (arg[n] == '\0') return 1;
    if (has_value && arg[n] == '=' && name[1] == '-') return *inline_value = arg + n + 1, 1;
    if (has_value && name[1] != '-' && name[2] == '\0')
        return *inline_value = arg + n, 1; /* -oDIR */
    return 0;
}

int cli_parse(const char *cmd, int argc, char **argv, const cli_extra_flag *extra, int nextra,
              cli_args *a)
{
    memset(a, 0, sizeof *a);
    int only_pos = 0;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i], *val = NULL;
        if (only_pos || arg[0] != '-' || arg[1] == '\0') {
            if (a->npos >= (int)(sizeof a->pos / sizeof a->pos[0])) {
                cli_error("%s: too many arguments (see mlpv %s --help)", cmd, cmd);
                return CLI_USAGE;
            }
            a->pos[a->npos++] = arg;
            continue;
        }
        if (!strcmp(arg, "--")) {
            only_pos = 1;
            continue;
        }
        if (!strcmp(arg, "-h") || !strcmp(arg, "--help")) {
            a->help = 1;
            return CLI_OK;
        }
        if (!strcmp(arg, "-q") || !strcmp(arg, "--quiet")) {
            a->quiet = 1;
            continue;
        }
        if (!strcmp(arg, "--large")) {
            a->large = 1;
            continue;
        }
        const char *name = NULL, **dest = NULL;
        const char *dummy = NULL;
        int is_set = 0;
        if (flag_is(arg, "-o", 1, &val) || flag_is(arg, "--output", 1, &val))
            name = "-o", dest = &a->outdir;
        else if (flag_is(arg, "--set", 1, &val))
            name = "--set", dest = &dummy, is_set = 1;
        else
            for (int k = 0; k < nextra && !name; k++)
                if (flag_is(arg, extra[k].name, extra[k].has_value, &val)) {
                    name = extra[k].name, dest = extra[k].value;
                    if (!extra[k].has_value) val = "1";
                }
        if (!name) {
            cli_error("%s: unknown flag '%s' (see mlpv %s --help)", cmd, arg, cmd);
            return CLI_USAGE;
        }
        if (!val) {
            if (i + 1 >= argc) {
                cli_error("%s: %s needs a value (see mlpv %s --help)", cmd, name, cmd);
                return CLI_USAGE;
            }
            val = argv[++i];
        }
        if (is_set) {
            const char *eq = strchr(val, '=');
            if (!eq || eq == val) {
                cli_error("%s: --set '%s': expected PATH=VALUE, e.g. --set vehicles[0].speed=25",
                          cmd, val);
                return CLI_USAGE;
            }
            if (a->nsets >= CLI_MAX_SETS) {
                cli_error("%s: more than %d --set flags", cmd, CLI_MAX_SETS);
                return CLI_USAGE;
            }
            a->sets[a->nsets++] = val;
        } else {
            if (!val[0]) {
                cli_error("%s: %s needs a non-empty value", cmd, name);
                return CLI_USAGE;
            }
            *dest = val;
        }
    }
    return CLI_OK;
}

/* ---- progress ---------------------------------------------------------------------- */

struct cli_progress {
    pthread_t thread;
    pthread_mutex_t mu;
    pthread_cond_t cv;
    int stop, shown;
    double frac;
    char label[96];
    struct timespec t0;
};

static double since(const struct timespec *t0)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)(t.tv_sec - t0->tv_sec) + 1e-9 * (double)(t.tv_nsec - t0->tv_nsec);
}

static void *progress_main(void *arg)
{
    cli_progress *p = arg;
    pthread_mutex_lock(&p->mu);
    while (!p->stop) {
        struct timespec until;
        clock_gettime(CLOCK_REALTIME, &until);
        until.tv_nsec += 250000000L;
        if (until.tv_nsec >= 1000000000L) until.tv_sec++, until.tv_nsec -= 1000000000L;
        pthread_cond_timedwait(&p->cv, &p->mu, &until);
        if (p->stop) break;
        double el = since(&p->t0);
        if (el < 1.0) continue;
        if (p->frac >= 0)
            fprintf(stderr, "\r%s: %3.0f%% (%.0f s elapsed)\033[K", p->label, 100 * p->frac, el);
        else
            fprintf(stderr, "\r%s... %.1f s elapsed\033[K", p->label, el);
        fflush(stderr);
        p->shown = 1;
    }
    pthread_mutex_unlock(&p->mu);
    return NULL;
}

cli_progress *cli_progress_start(const char *label, int quiet)
{
    if (quiet || !isatty(STDERR_FILENO)) return NULL;
    cli_progress *p = calloc(1, sizeof *p);
    if (!p) return NULL;
    snprintf(p->label, sizeof p->label, "%s", label ? label : "working");
    p->frac = -1;
    clock_gettime(CLOCK_MONOTONIC, &p->t0);
    pthread_mutex_init(&p->mu, NULL);
    pthread_cond_init(&p->cv, NULL);
    if (pthread_create(&p->thread, NULL, progress_main, p) != 0) {
        pthread_mutex_destroy(&p->mu), pthread_cond_destroy(&p->cv), free(p);
        return NULL; /* no progress line: not worth failing for */
    }
    return p;
}

void cli_progress_set(cli_progress *p, double frac, const char *label)
{
    if (!p) return;
    pthread_mutex_lock(&p->mu);
    p->frac = frac;
    if (label) snprintf(p->label, sizeof p->label, "%s", label);
    pthread_mutex_unlock(&p->mu);
}

void cli_progress_done(cli_progress *p)
{
    if (!p) return;
    pthread_mutex_lock(&p->mu);
    p->stop = 1;
    pthread_cond_signal(&p->cv);
    pthread_mutex_unlock(&p->mu);
    pthread_join(p->thread, NULL);
    if (p->shown) fputs("\r\033[K", stderr), fflush(stderr);
    pthread_mutex_destroy(&p->mu), pthread_cond_destroy(&p->cv);
    free(p);
}

int cli_open_scenario(const cli_args *a, mlpv_scenario **sc, char *dir, size_t size)
{
    mlpv_error err;
    mlpv_error_clear(&err);
    *sc = NULL;
    mlpv_status s;
    if (!strcmp(a->pos[0], "-")) { /* the scenario on standard input; tables relative to . */
        char *text = NULL;
        if ((s = mlpv__input_read_stream(stdin, "-", "scenario", &text, NULL, &err)) == MLPV_OK)
            s = mlpv_scenario_parse(text, "<stdin>", a->sets, a->nsets, sc, &err);
        free(text);
    } else {
        s = mlpv_scenario_load(a->pos[0], a->sets, a->nsets, sc, &err);
    }
    if (s) {
        cli_report_error(a->pos[0], &err);
        return cli_load_status(s);
    }
    if (a->outdir) snprintf(dir, size, "%s", a->outdir);
    else cli_default_outdir(dir, size, (*sc)->name);
    int rc = cli_prepare_outdir(a->outdir ? a->outdir : dir, size);
    if (rc) {
        mlpv_scenario_free(*sc);
        *sc = NULL;
    }
    return rc;
}

int cli_prepare_outdir(const char *dir, size_t size)
{
    /* room for the longest path written below DIR, 53 bytes:
     * "/tuned/.mlpv-run.XXXXXX/.rail_envelope.png.tmp.XXXXXX" (demo, staging folder) */
    size_t len = strlen(dir), room = 80, max = (size < 1024 ? size : 1024) - room;
    if (len == 0 || len > max) {
        cli_error("%s output folder name (%zu bytes; at most %zu)", len ? "too long an" : "an empty",
                  len, max);
        return CLI_USAGE;
    }
    mlpv_error err;
    mlpv_error_clear(&err);
    if (mlpv_report_mkdir(dir, &err)) {
        cli_report_error(NULL, &err);
        return CLI_USAGE;
    }
    char probe[1100];
    snprintf(probe, sizeof probe, "%s/.mlpv-write-test.XXXXXX", dir);
    int fd = mkstemp(probe);
    if (fd < 0) {
        cli_error("cannot write into the output folder %s: %s", dir, strerror(errno));
        return CLI_USAGE;
    }
    close(fd);
    unlink(probe);
    return CLI_OK;
}

int cli_threads_flag(const char *cmd, const char *value, int *threads)
{
    char *e;
    long t = strtol(value, &e, 10);
    if (*e || e == value || t < 1 || t > 256) {
        cli_error("%s: --threads: expected an integer in 1..256 (got '%s')", cmd, value);
        return CLI_USAGE;
    }
    *threads = (int)t;
    return CLI_OK;
}
