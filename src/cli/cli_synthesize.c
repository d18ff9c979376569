/* mlpv synthesize SOURCE [-o DIR] [--method sf|of] [--basis ..] [--backoff B] [-q]
 * (SPEC "Full-order LPV synthesis"). SOURCE is an mlpv-lpv file with a partition (this file:
 * synthesize_file) or a scenario with a synthesize section (the dispatch point below). The
 * synthesis is mlpv/lpvsyn.h; the result files are written in one place (write_results). */
#include "cli.h"
#include "cli_synthesize.h"

#include "mlpv/lpv_file.h"
#include "mlpv/lpvctrl.h"
#include "mlpv/lpvsyn_report.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void usage(FILE *f)
{
    fputs("usage: mlpv synthesize LPVFILE [-o DIR] [--method sf|of] [--basis constant|file|pwl]\n"
          "                        [--ybasis constant|file] [--knots N] [--backoff B]\n"
          "                        [--prefix NAME] [-q]\n"
          "       mlpv synthesize SCENARIO [-o DIR] [--set PATH=VALUE] [--prefix NAME] [-q]\n"
          "                        (the scenario's synthesize section says the rest)\n"
          "\n"
          "Full-order LPV controller synthesis on a gridded, rate-bounded system: the controller\n"
          "x_K' = A_K x_K + B_K y, u = C_K x_K + D_K y (output feedback) or u = K x (state\n"
          "feedback) minimising the induced L2 gain gamma from the disturbances w to the\n"
          "performance outputs z over the grid and the rate bounds, then re-verified\n"
          "independently at every grid point (docs/synthesis.md). LPVFILE is an mlpv-lpv file\n"
          "(.json, .mat) with a \"partition\" (inputs [w; u], outputs [z; y]).\n"
          "Writes into DIR:\n"
          "  synthesize.json   gamma (certified bound, null if not certified), gamma_opt,\n"
          "                    status, the grid and rate bounds, basis, solver statistics and\n"
          "                    the re-verification\n"
          "  controller.json   the certified controller from y to u in the mlpv-lpv format\n"
          "                    (keys A, B, C, D per grid point, A_rate when it depends on rho')\n"
          "  controller.mat    the same as MAT 5 variables\n"
          "  controller.h      a C header: lpvctrl_eval(rho, rate, A, B, C, D) evaluates the\n"
          "                    interpolated controller matrices (multilinear, clamped);\n"
          "                    with --prefix NAME: NAME_eval, NAME_A .., macros upper-cased\n"
          "                    (mlpv export controller.json --header writes it again)\n"
          "\n"
          "flags:\n"
          "  -o, --output DIR      output folder (default out/<file name>)\n"
          "  --method sf|of        state or output feedback (default: of when the partition\n"
          "                        has measurements, else sf)\n"
          "  --basis B             X(rho): constant, file (the file's basis) or pwl (hats on\n"
          "                        --knots knots per parameter); default file when the file\n"
          "                        has a basis, else constant\n"
          "  --ybasis B            output feedback: Y(rho) constant or on the file's basis (then\n"
          "                        A_K depends on rho'); default file when --basis is file\n"
          "  --knots N             pwl: knots per parameter (2..1000, default 5)\n"
          "  --backoff B           output feedback: gamma fixed at (1 + B) gamma_opt for a\n"
          "                        well-conditioned controller (0..10, default 0.02)\n"
          "  --prefix NAME         the names of controller.h (default lpvctrl): lower-case\n"
          "                        letters, digits and '_', so that two controllers link\n"
          "                        into one program (docs/guide.md has the whole rule)\n"
          "  -q, --quiet           print nothing but errors\n"
          "  -h, --help            this help\n"
          "\n"
          "exit status: 0 certified, 1 the synthesis ran but nothing was certified (or writing\n"
          "failed; synthesize.json still says why), 2 bad usage or a bad file\n",
          f);
}

int cli_check_prefix(const char *cmd, const char *prefix)
{
    if (!prefix || mlpv_lpvctrl_prefix_valid(prefix)) return CLI_OK;
    cli_error("%s: --prefix '%.80s': not a prefix for the C header's names (%s)", cmd, prefix,
              MLPV_LPVCTRL_PREFIX_RULE);
    return CLI_USAGE;
}

/* The flags of a file source, as given (NULL: not given). */
typedef struct {
    const char *method, *basis, *ybasis, *knots, *backoff;
} syn_flags;

static int parse_basis(const char *flag, const char *v, int allow_pwl, mlpv_lpvnorm_basis *b)
{
    if (!strcmp(v, "constant")) *b = MLPV_LPVNORM_CONSTANT;
    else if (!strcmp(v, "file")) *b = MLPV_LPVNORM_FILE_BASIS;
    else if (allow_pwl && !strcmp(v, "pwl")) *b = MLPV_LPVNORM_PWL;
    else {
        cli_error("synthesize: %s '%s': expected constant%s or file", flag, v, allow_pwl ? ", pwl" : "");
        return CLI_USAGE;
    }
    return CLI_OK;
}

static int parse_number(const char *flag, const char *v, double lo, double hi, double *out)
{
    char *e;
    errno = 0;
    double x = strtod(v, &e);
    if (*e || e == v || errno || !(x >= lo && x <= hi)) {
        cli_error("synthesize: %s: expected a number from %g to %g (got '%s')", flag, lo, hi, v);
        return CLI_USAGE;
    }
    *out = x;
    return CLI_OK;
}

/* The options of a file source: the flags over the defaults that depend on the file. */
static int file_options(const syn_flags *fl, const mlpv_lpvsys *s, int *of, mlpv_lpvsyn_options *o)
{
    int rc;
    mlpv_lpvsyn_options_default(o);
    *of = s->partition[3] > 0;
    if (fl->method) {
        if (strcmp(fl->method, "sf") && strcmp(fl->method, "of")) {
            cli_error("synthesize: --method '%s': expected sf (state feedback) or of (output feedback)",
                      fl->method);
            return CLI_USAGE;
        }
        *of = !strcmp(fl->method, "of");
    }
    o->basis = s->nbasis ? MLPV_LPVNORM_FILE_BASIS : MLPV_LPVNORM_CONSTANT;
    if (fl->basis && (rc = parse_basis("--basis", fl->basis, 1, &o->basis))) return rc;
    o->ybasis = o->basis == MLPV_LPVNORM_FILE_BASIS ? MLPV_LPVNORM_FILE_BASIS : MLPV_LPVNORM_CONSTANT;
    if (fl->ybasis && (rc = parse_basis("--ybasis", fl->ybasis, 0, &o->ybasis))) return rc;
    double x;
    if (fl->knots) {
        if ((rc = parse_number("--knots", fl->knots, 2, 1000, &x))) return rc;
        if (x != floor(x)) {
            cli_error("synthesize: --knots: expected an integer (got '%s')", fl->knots);
            return CLI_USAGE;
        }
        o->knots = (int)x;
    }
    if (fl->backoff) {
        if ((rc = parse_number("--backoff", fl->backoff, 0, 10, &x))) return rc;
        o->backoff = x;
    }
    if (!*of && (fl->ybasis || fl->backoff)) {
        cli_error("synthesize: %s is for output feedback (--method of)", fl->ybasis ? "--ybasis" : "--backoff");
        return CLI_USAGE;
    }
    if (o->basis == MLPV_LPVNORM_FILE_BASIS && !s->nbasis) {
        cli_error("synthesize: --basis file: the file has no \"basis\"");
        return CLI_USAGE;
    }
    if (o->basis != MLPV_LPVNORM_PWL && fl->knots) {
        cli_error("synthesize: --knots is for --basis pwl");
        return CLI_USAGE;
    }
    return CLI_OK;
}

/* "out/<name>" from the file name without folder and extension. */
static void file_stem(const char *path, char *buf, size_t size)
{
    const char *b = strrchr(path, '/');
    snprintf(buf, size, "%s", b ? b + 1 : path);
    char *dot = strrchr(buf, '.');
    if (dot && dot != buf) *dot = 0;
}

/* The command's whole set of result files: a run removes those of an earlier run in DIR that
 * it did not write (an uncertified run leaves no controller). */
static const char *const synthesize_files[] = {"synthesize.json", "controller.json", "controller.mat",
                                               "controller.h", NULL};

/* Every result file of a synthesis, into dir (the one place that writes): staged and moved
 * into dir together (src/io/stage.h); synthesize.json always, the controller files only for
 * a certified controller. Returns an exit status. */
static int write_results(const char *dir, const mlpv_lpvsyn_report *rep, const char *prefix)
{
    mlpv_error err;
    mlpv_error_clear(&err);
    mlpv__stage stage;
    if (cli_stage_open(&stage, dir)) return CLI_FAILED;
    mlpv_lpvctrl c;
    memset(&c, 0, sizeof c);
    const char *p = stage.path;
    mlpv_status st = mlpv_lpvsyn_write_json(p, rep, &err);
    if (!st && (rep->of ? rep->of->status : rep->sf->status) == MLPV_CERT_CERTIFIED) {
        st = rep->of ? mlpv_lpvctrl_from_of(rep->plant, rep->of, &c, &err)
                     : mlpv_lpvctrl_from_sf(rep->plant, rep->sf, &c, &err);
        if (!st) st = mlpv_lpvctrl_write_json(p, rep->source, &c, &err);
        if (!st) st = mlpv_lpvctrl_write_mat(p, rep->source, &c, &err);
        if (!st) st = mlpv_lpvctrl_write_header_as(p, "controller.h", rep->source, &c, prefix, &err);
        mlpv_lpvctrl_clear(&c);
    }
    if (st) return cli_stage_fail(&stage, &err);
    return cli_stage_commit(&stage, synthesize_files);
}

static void print_result(const char *path, const mlpv_lpvsys *s, const mlpv_lpvsyn_report *rep,
                         const char *dir)
{
    const mlpv_lpvsyn_of_result *of = rep->of;
    const mlpv_lpvsyn_sf_result *sf = rep->sf;
    mlpv_cert_status st = of ? of->status : sf->status;
    printf("%s: %s synthesis, %d states, %d grid point%s, %d parameter%s\n", path,
           of ? "output-feedback" : "state-feedback", s->nx, s->npoints, s->npoints == 1 ? "" : "s",
           s->nparams, s->nparams == 1 ? "" : "s");
    printf("  gamma_opt %.8g (SDP: %d variables, %d blocks, size %d, %.2f s)\n",
           of ? of->gamma_opt : sf->sdp_objective, of ? of->sdp_vars : sf->sdp_vars,
           of ? of->sdp_blocks : sf->sdp_blocks, of ? of->sdp_size : sf->sdp_size,
           of ? of->sdp_seconds : sf->sdp_seconds);
    if (st == MLPV_CERT_CERTIFIED && of)
        printf("  certified: induced L2 gain <= %.8g (check %.3g, its rounding bound %.3g)\n", of->gamma, of->check,
               of->check_bound);
    else if (st == MLPV_CERT_CERTIFIED)
        printf("  certified: induced L2 gain <= %.8g (check %.3g)\n", sf->gamma, sf->check);
    else
        printf("  NOT certified (%s): no controller is written\n", mlpv_cert_status_name(st));
    printf("  %s\n", of ? of->message : sf->message);
    if (st == MLPV_CERT_CERTIFIED)
        printf("  wrote %s/synthesize.json, controller.json, controller.mat, controller.h\n", dir);
    else
        printf("  wrote %s/synthesize.json\n", dir);
}

/* SOURCE is an mlpv-lpv file. */
static int synthesize_file(const char *path, const cli_args *a, const syn_flags *fl, const char *prefix)
{
    mlpv_error err;
    mlpv_error_clear(&err);
    mlpv_lpvsys s;
    mlpv_lpvsyn_sf_result sf;
    mlpv_lpvsyn_of_result of;
    memset(&sf, 0, sizeof sf), memset(&of, 0, sizeof of);
    mlpv_status st = mlpv_lpv_file_read(path, &s, &err);
    if (st) {
        cli_report_error(NULL, &err);
        mlpv_lpvsys_clear(&s);
        return cli_load_status(st);
    }
    int rc, use_of = 0;
    mlpv_lpvsyn_options o;
    if ((rc = file_options(fl, &s, &use_of, &o))) goto done;
    rc = CLI_USAGE;
    if (s.partition[0] < 0) {
        cli_error("%s: no \"partition\": synthesis needs the inputs [w; u] and outputs [z; y] "
                  "(SPEC \"Generic LPV systems\")", path);
        goto done;
    }
    if (use_of && s.partition[3] < 1) {
        cli_error("%s: output feedback needs measurements (partition.measurements is 0); "
                  "--method sf for state feedback", path);
        goto done;
    }
    /* the work first, then the folder: a bad file creates nothing */
    cli_progress *prog = cli_progress_start("synthesizing", a->quiet);
    st = use_of ? mlpv_lpvsyn_output_feedback(&s, &o, &of, &err)
                : mlpv_lpvsyn_state_feedback(&s, &o, &sf, &err);
    cli_progress_done(prog);
    if (st) {
        cli_error("%s: %s", path, err.message);
        rc = st == MLPV_EINVAL ? CLI_USAGE : CLI_FAILED;
        goto done;
    }
    char dir[1024], name[256];
    file_stem(path, name, sizeof name);
    if (a->outdir) snprintf(dir, sizeof dir, "%s", a->outdir);
    else cli_default_outdir(dir, sizeof dir, name);
    if ((rc = cli_prepare_outdir(dir, sizeof dir))) goto done;
    mlpv_lpvsyn_report rep = {path, &s, &o, use_of ? NULL : &sf, use_of ? &of : NULL};
    if ((rc = write_results(dir, &rep, prefix))) goto done;
    if (!a->quiet) print_result(path, &s, &rep, dir);
    if ((use_of ? of.status : sf.status) != MLPV_CERT_CERTIFIED) {
        cli_error("%s: the synthesis found no certified controller (%s); see %s/synthesize.json",
                  path, use_of ? of.message : sf.message, dir);
        rc = CLI_FAILED;
    }
done:
    mlpv_lpvsyn_of_result_clear(&of);
    mlpv_lpvsyn_sf_result_clear(&sf);
    mlpv_lpvsys_clear(&s);
    return rc;
}

int cli_synthesize(int argc, char **argv)
{
    syn_flags fl = {NULL, NULL, NULL, NULL, NULL};
    const char *prefix = NULL;
    cli_extra_flag extra[] = {{"--method", 1, &fl.method},
                              {"--basis", 1, &fl.basis},
                              {"--ybasis", 1, &fl.ybasis},
                              {"--knots", 1, &fl.knots},
                              {"--backoff", 1, &fl.backoff},
                              {"--prefix", 1, &prefix}};
    cli_args a;
    int rc = cli_parse("synthesize", argc, argv, extra, 6, &a);
    if (rc) return rc;
    if (a.help) {
        usage(stdout);
        return CLI_OK;
    }
    if ((rc = cli_check_prefix("synthesize", prefix))) return rc;
    if (!prefix) prefix = MLPV_LPVCTRL_PREFIX;
    if (a.npos != 1) {
        cli_error("synthesize: %s (see mlpv synthesize --help)",
                  a.npos ? "expected one SOURCE (an mlpv-lpv file or a scenario)" : "missing SOURCE");
        return CLI_USAGE;
    }
    if (mlpv_lpv_file_detect(a.pos[0])) {
        if (a.nsets) {
            cli_error("synthesize: --set applies to scenarios, not to the LPV file %s", a.pos[0]);
            return CLI_USAGE;
        }
        return synthesize_file(a.pos[0], &a, &fl, prefix);
    }
    /* ---- SOURCE is a scenario: its synthesize section names the generalized plant ---- */
    if (strcmp(a.pos[0], "-") && access(a.pos[0], R_OK) != 0) {
        cli_error("synthesize: cannot read %s: %s", a.pos[0], strerror(errno));
        return CLI_USAGE;
    }
    const char *given[5] = {fl.method, fl.basis, fl.ybasis, fl.knots, fl.backoff};
    const char *names[5] = {"--method", "--basis", "--ybasis", "--knots", "--backoff"};
    for (int i = 0; i < 5; i++)
        if (given[i]) {
            cli_error("synthesize: %s applies to LPV files; a scenario's synthesize section says it "
                      "(e.g. --set synthesize.%s=...)", names[i], names[i] + 2);
            return CLI_USAGE;
        }
    return cli_synthesize_scenario(&a, prefix); /* cli_synthesize_scenario.c */
}
