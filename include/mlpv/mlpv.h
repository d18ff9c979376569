/* mlpv: LPV analysis and control of structures interacting with moving loads.
 * One include for the whole public API; each module's header says what it promises.
 * Threads: loading mlpv sets OpenBLAS to one thread and ends its idle pool (unless
 * OPENBLAS_NUM_THREADS is set); mlpv's `threads` options are its parallelism. A program
 * that wants OpenBLAS threads for its own work calls openblas_set_num_threads(n) after
 * (docs/guide.md, "Threads"). */
#ifndef MLPV_MLPV_H
#define MLPV_MLPV_H

/* Everything: for programs, never for the library's own files. */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_CLI
#error "mlpv/mlpv.h is for programs: a file of the library includes the headers it uses"
#endif

#include "mlpv/status.h"   /* status codes, the error record */
#include "mlpv/matrix.h"   /* column-major dense matrices over LAPACK */
#include "mlpv/ss.h"       /* LTI state space with named channels */
#include "mlpv/continuum.h" /* the bridge behind one modal interface */
#include "mlpv/dampers.h"  /* non-self-adjoint continuum: beam + discrete dampers */
#include "mlpv/vehicle.h"  /* vehicles, structural controllers, gain schedules */
#include "mlpv/road.h"     /* road profiles and the tyre patch */
#include "mlpv/plant.h"    /* the LPV plant: frozen matrices, right-hand side */
#include "mlpv/sim.h"      /* time simulation */
#include "mlpv/scenario.h" /* scenario files */
#include "mlpv/sweep.h"    /* parametric studies on threads */
#include "mlpv/report.h"   /* result files */
#include "mlpv/plot.h"     /* gnuplot figures */
#include "mlpv/lyap.h"     /* Lyapunov equations */
#include "mlpv/norms.h"    /* H2 and H-infinity norms */
#include "mlpv/eigtrack.h" /* eigenvalue tracking along a grid */
#include "mlpv/lpv.h"      /* the LPV form: channels, Gamma blocks */
#include "mlpv/analyze.h"  /* frozen-parameter sweeps over position x speed */
#include "mlpv/report_analyze.h" /* analyze.csv, eig.csv, analyze.json, their plots */
#include "mlpv/stream.h"   /* periodic traffic streams: Floquet multipliers, steady state */
#include "mlpv/lpv_export.h" /* the gridded LPV plant as .json / .mat */
#include "mlpv/lmi.h"      /* LMIs solved with CSDP */
#include "mlpv/cert.h"     /* Lyapunov and induced-L2 certificates */
#include "mlpv/lpvsys.h"   /* generic gridded LPV systems, rate-bounded induced-L2 analysis */
#include "mlpv/lpv_file.h" /* mlpv-lpv files (.json, .mat) read back */
#include "mlpv/lpvsyn.h"   /* full-order LPV synthesis: gridded state feedback */
#include "mlpv/element.h"  /* nonlinear suspension and tyre elements */
#include "mlpv/synth.h"    /* controller laws, objectives, NLopt tuning, gain schedules */

#endif
