/* SIGINT, SIGTERM and SIGHUP remove the temporary files of the run before the process
 * ends with the signal, so an interrupted run leaves no .NAME.tmp.XXXXXX (a 686 MB one
 * was left by a killed simulate) and the results already in DIR as they were. */
#include "cli.h"

#include "mlpv/report.h"

#include <signal.h>
#include <string.h>

static void on_signal(int sig)
{
    mlpv_report_remove_temporaries(); /* async-signal-safe: unlink only */
    raise(sig);                       /* SA_RESETHAND: now the default action, ending us */
}

void cli_cleanup_on_signals(void)
{
    const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
    for (size_t i = 0; i < sizeof sigs / sizeof *sigs; i++) {
        struct sigaction sa, old;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sa.sa_flags = SA_RESETHAND;
        sigemptyset(&sa.sa_mask);
        /* a signal ignored by the parent (nohup) stays ignored */
        if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler != SIG_IGN) sigaction(sigs[i], &sa, NULL);
    }
}
