/* mlpv: the command line. Dispatches to one file per command (cli_*.c). */
#include "cli.h"
#include "cli_analyze.h"
#include "cli_sweep.h"
#include "cli_synthesize.h"
#include "cli_tune.h"
#include "mlpv/version.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *f)
{
    fputs("usage: mlpv COMMAND [ARGS] [-o DIR] [--set PATH=VALUE]... [-q]\n"
          "\n"
          "LPV analysis of structures crossed by moving loads (vehicles on bridges).\n"
          "\n"
          "commands:\n"
          "  demo [-o DIR]                 the seed paper's platoon example end to end (soft and\n"
          "                                hard suspension), checking the paper's three claims\n"
          "  simulate SCENARIO [-o DIR]    time simulation: simulate.csv, simulate.json, plots\n"
          "  analyze  SCENARIO [-o DIR]    frozen eigenvalues, H2/H-infinity norms and the frozen\n"
          "                                Lyapunov test over a position (x speed) grid\n"
          "  tune     SCENARIO [-o DIR]    controller synthesis (NLopt), verified by simulation\n"
          "  sweep    SCENARIO [-o DIR]    a parametric study over the sweep section's keys, on\n"
          "                                every core: sweep.csv, sweep.json, plots\n"
          "  synthesize SOURCE [-o DIR]    full-order LPV controller synthesis on an mlpv-lpv file\n"
          "                                with a partition: synthesize.json, controller files\n"
          "  export   TUNED --schedule FILE  a tuned gain schedule (.csv, .json or a C header .h)\n"
          "  export   SCENARIO --lpv FILE  the gridded LPV plant (.json or .mat)\n"
          "\n"
          "common flags:\n"
          "  -o, --output DIR      output folder (default out/<scenario name>)\n"
          "  --set PATH=VALUE      override any scenario key (repeatable), e.g.\n"
          "                        --set vehicles[0].speed=25\n"
          "  -q, --quiet           print nothing but errors\n"
          "  -h, --help            help (mlpv COMMAND --help: the command's flags)\n"
          "  --version             print the version\n"
          "\n"
          "exit status: 0 success, 1 the work failed (a message says why),\n"
          "             2 bad usage or a bad scenario\n"
          "Scenario files: JSON with comments; see examples/ and docs/guide.md.\n",
          f);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        cli_error("no command given");
        usage(stderr);
        return CLI_USAGE;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "-h") || !strcmp(cmd, "--help") || !strcmp(cmd, "help")) {
        if (argc > 2 && strcmp(cmd, "help") == 0) { /* mlpv help COMMAND */
            char *sub[] = {argv[2], "--help", NULL};
            if (!strcmp(argv[2], "simulate")) return cli_simulate(2, sub);
            if (!strcmp(argv[2], "demo")) return cli_demo(2, sub);
            if (!strcmp(argv[2], "analyze")) return cli_analyze(2, sub);
            if (!strcmp(argv[2], "tune")) return cli_tune(2, sub);
            if (!strcmp(argv[2], "export")) return cli_export(2, sub);
            if (!strcmp(argv[2], "sweep")) return cli_sweep(2, sub);
            if (!strcmp(argv[2], "synthesize")) return cli_synthesize(2, sub);
        }
        usage(stdout);
        return CLI_OK;
    }
    for (int i = 1; i < argc && strcmp(argv[i], "--"); i++) /* --version: a common flag */
        if (!strcmp(argv[i], "--version") || !strcmp(argv[i], "-V")) {
            printf("mlpv %s\n", mlpv_version());
            return CLI_OK;
        }
    /* mlpv owns the threads (docs/guide.md, "Threads"): OpenBLAS, loaded at its first call,
     * then starts no pool of its own (ending it costs ~1.5 ms). Still single-threaded here,
     * so setenv is safe; a value the user set is kept. */
    setenv("OPENBLAS_NUM_THREADS", "1", 0);
    cli_cleanup_on_signals();
    if (!strcmp(cmd, "simulate")) return cli_simulate(argc - 1, argv + 1);
    if (!strcmp(cmd, "demo")) return cli_demo(argc - 1, argv + 1);
    if (!strcmp(cmd, "analyze")) return cli_analyze(argc - 1, argv + 1);
    if (!strcmp(cmd, "tune")) return cli_tune(argc - 1, argv + 1);
    if (!strcmp(cmd, "export")) return cli_export(argc - 1, argv + 1);
    if (!strcmp(cmd, "sweep")) return cli_sweep(argc - 1, argv + 1);
    if (!strcmp(cmd, "synthesize")) return cli_synthesize(argc - 1, argv + 1);
    if (cmd[0] == '-')
        cli_error("unknown flag '%s' (see mlpv --help)", cmd);
    else
        cli_error("unknown command '%s' (see mlpv --help)", cmd);
    return CLI_USAGE;
}
