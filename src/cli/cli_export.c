/* mlpv export TUNED --schedule FILE, SCENARIO --lpv FILE (cli_export_lpv.c) and CONTROLLER
 * --header [FILE] (cli_export_header.c). */
#include "cli.h"
#include "cli_export_header.h"
#include "cli_export_lpv.h"
#include "cli_tune.h"
#include "input_file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *f)
{
    fputs("usage: mlpv export TUNED --schedule FILE [--symbol NAME] [-q]\n"
          "       mlpv export SCENARIO --lpv FILE [--set PATH=VALUE]... [-q]\n"
          "\n"
          "Writes the gain schedule of a tuning: TUNED is its tune.json or tuned.json. FILE's\n"
          "extension picks the format:\n"
          "  .csv    position, then one column per gain, one row per knot\n"
          "  .json   {\"knots\": [..], \"names\": [..], \"values\": [[..] per knot]}\n"
          "  .h      a C11 header defining void NAME_schedule_eval(double position, double *gains)\n"
          "          (linear between the knots, constant outside; gains in tune.json's order;\n"
          "          NAME: the scenario's name as a C identifier, or --symbol NAME)\n"
          "A controller without a schedule exports one row (constant gains).\n"
          "\n"
          "flags:\n"
          "  --schedule FILE   the schedule file to write (atomically)\n"
          "  --symbol NAME     the prefix of the header's names (a C identifier, not mlpv...)\n"
          "  -q, --quiet       print nothing but errors\n"
          "  -h, --help        this help\n"
          "\n"
          "exit status: 0 success, 1 writing failed, 2 bad usage or a bad TUNED or CONTROLLER file\n\n",
          f);
    cli_export_lpv_usage(f);
    fputc('\n', f);
    cli_export_header_usage(f);
}

/* ".csv", ".json" or ".h" (what mlpv_schedule_write accepts); 0 otherwise. */
static int schedule_extension(const char *file)
{
    const char *dot = strrchr(file, '.'), *sl = strrchr(file, '/');
    if (!dot || (sl && dot < sl)) return 0;
    return !strcmp(dot, ".csv") || !strcmp(dot, ".json") || !strcmp(dot, ".h");
}
/* A tuned scenario is loaded before its schedule is written: its controller section names
 * the gains the laws really have, and every parameter must be one of them. */
static int check_tuned_scenario(const char *text, const char *file)
{
    mlpv_error err;
    mlpv_error_clear(&err);
    mlpv_scenario *sc = NULL;
    mlpv_status ls = mlpv_scenario_parse(text, file, NULL, 0, &sc, &err);
    mlpv_scenario_free(sc);
    if (!ls) return CLI_OK;
    cli_report_error(file, &err);
    return cli_load_status(ls);
}

int cli_export(int argc, char **argv)
{
    const char *sched = NULL, *lpv = NULL, *symbol = NULL, *header = NULL, *prefix = NULL;
    cli_extra_flag extra[] = {{"--schedule", 1, &sched}, {"--lpv", 1, &lpv}, {"--symbol", 1, &symbol},
                              {"--header", 0, &header},  {"--prefix", 1, &prefix}};
    cli_args a;
    int rc = cli_parse("export", argc, argv, extra, 5, &a);
    if (rc) return rc;
    if (a.help) {
        usage(stdout);
        return CLI_OK;
    }
    if (header) { /* CONTROLLER [FILE]: the header's file is the optional second argument */
        if (lpv || sched || symbol || a.nsets) {
            cli_error("export: --header takes a controller file; not with %s",
                      lpv ? "--lpv" : sched ? "--schedule" : symbol ? "--symbol" : "--set");
            return CLI_USAGE;
        }
        if (a.npos < 1 || a.npos > 2) {
            cli_error("export: --header: expected CONTROLLER [FILE.h] (see mlpv export --help)");
            return CLI_USAGE;
        }
        return cli_export_header(a.pos[0], a.npos == 2 ? a.pos[1] : NULL, prefix, a.quiet);
    }
    if (prefix) {
        cli_error("export: --prefix is for --header (the C header of a controller)");
        return CLI_USAGE;
    }
    if (lpv && sched) {
        cli_error("export: give --lpv or --schedule, not both");
        return CLI_USAGE;
    }
    if (lpv && symbol) {
        cli_error("export: --symbol is for --schedule");
        return CLI_USAGE;
    }
    if (lpv) {
        if (a.npos != 1) {
            cli_error("export: expected one SCENARIO file (see mlpv export --help)");
            return CLI_USAGE;
        }
        return cli_export_lpv(a.pos[0], lpv, a.sets, a.nsets, a.quiet);
    }
    if (!sched || a.npos != 1) {
        cli_error("export: %s (see mlpv export --help)",
                  a.npos != 1 ? "expected one TUNED file" : "missing --schedule FILE");
        return CLI_USAGE;
    }
    const char *file = a.pos[0];
    if (symbol && !mlpv_schedule_symbol_valid(symbol)) {
        cli_error("export: --symbol '%s': expected a C identifier (letters, digits, '_'; not "
                  "starting with a digit, '_' or 'mlpv'; at most %d characters)",
                  symbol, MLPV_SYNTH_NAME - 17);
        return CLI_USAGE;
    }
    if (!schedule_extension(sched)) {
        cli_error("export: --schedule %s: the file must end in .csv, .json or .h", sched);
        return CLI_USAGE;
    }
    char *text = NULL;
    mlpv_error err;
    mlpv_error_clear(&err);
    if (mlpv__input_read(file, "tuned file", &text, NULL, &err)) {
        cli_report_error(NULL, &err);
        return CLI_USAGE;
    }
    mlpv_schedule *s = malloc(sizeof *s);
    rc = CLI_OK;
    if (!s) {
        cli_error("export: out of memory");
        rc = CLI_FAILED;
    } else if (mlpv_schedule_parse(text, file, s, &err)) {
        cli_report_error(file, &err);
        rc = CLI_USAGE;
    } else if (s->from_scenario && (rc = check_tuned_scenario(text, file)) != CLI_OK) {
        /* reported */
    } else if (symbol && snprintf(s->symbol, sizeof s->symbol, "%s", symbol) < 0) {
        rc = CLI_FAILED; /* cannot happen: the flag was checked to fit */
    } else if (mlpv_schedule_write(s, sched, &err)) {
        cli_report_error(NULL, &err);
        rc = CLI_FAILED;
    } else if (!a.quiet) {
        printf("%s: wrote %s (%d knot%s, %d gain%s)\n", file, sched, s->nknots, s->nknots == 1 ? "" : "s",
               s->ngain, s->ngain == 1 ? "" : "s");
    }
    free(s);
    free(text);
    return rc;
}
