/* mlpv export CONTROLLER --header [FILE]: controller.h again from a controller file. */
#ifndef MLPV_CLI_EXPORT_HEADER_H
#define MLPV_CLI_EXPORT_HEADER_H

#include <stdio.h>

/* Read the controller file (controller.json), write its C header as file (NULL: controller.h
 * beside the controller file) with the names of prefix (NULL: lpvctrl), atomically, exactly
 * as mlpv synthesize wrote it. Nothing is written unless the whole file is good. Returns
 * 0 done, 1 writing failed, 2 bad usage or a bad controller file. */
int cli_export_header(const char *controller, const char *file, const char *prefix, int quiet);

/* The --header part of `mlpv export --help` (a few lines, ends in a newline). */
void cli_export_header_usage(FILE *f);

#endif
