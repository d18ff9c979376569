/* mlpv analyze on an mlpv-lpv file instead of a scenario. */
#ifndef MLPV_CLI_ANALYZE_LPV_H
#define MLPV_CLI_ANALYZE_LPV_H

/* Analyze the LPV file path into outdir (NULL: out/<file name>); compute is --compute's
 * list (NULL: everything). Returns an exit status. */
int cli_analyze_lpv(const char *path, const char *outdir, int quiet, const char *compute);

#endif
