/* The demo's embedded scenarios (demo_scenarios.c). */
#ifndef MLPV_CLI_DEMO_H
#define MLPV_CLI_DEMO_H

extern const char cli_demo_soft[];
extern const char cli_demo_hard[];

#endif
