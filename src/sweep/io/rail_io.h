/* Private: the EN 1991-2 check of a rail section (docs/rail.md), read from its sweep's
 * rows (sweep_io.h): per case the train, the speed and the deck's largest acceleration,
 * deflection and dynamic factor over the output points; per train and over all, the
 * governing case; the limits. Written as rail.csv, rail.json (rail_report.c) and
 * rail.png, rail_envelope.png (rail_plot.c). */
#ifndef MLPV_RAIL_IO_H
#define MLPV_RAIL_IO_H

#include "sweep_io.h"

typedef struct {
    const mlpv__sweep_table *t;
    const mlpv_scenario *sc;
    const mlpv_scenario_rail *rail;
    long ncases;
    int *train;             /* ncases: index into rail->trains */
    double *speed_kmh;      /* ncases */
    unsigned char *refined; /* ncases: a speed added near a resonance (not on the grid) */
    double *max_a, *x_a;    /* ncases: the largest |deck acceleration| and its point (NAN:
                             * the case failed) */
    double *max_w, *x_w;    /* ncases: the largest deflection (downward) and its point */
    double *daf;            /* ncases */
    int npoints;
    int *col_a, *col_max_w, *col_min_w; /* npoints: metric columns of each point */
    long worst[MLPV_RAIL_MAX_TRAINS];   /* each train's case of the largest acceleration */
    long governing;                     /* the case of the largest acceleration, -1: none */
    long worst_w, worst_daf;            /* the cases of the largest deflection and DAF */
} mlpv__rail_summary;

mlpv_status mlpv__rail_summary_init(mlpv__rail_summary *r, const mlpv__sweep_table *t,
                                    mlpv_error *err);
void mlpv__rail_summary_clear(mlpv__rail_summary *r);

/* A limit of the check: the quantity over all cases against its limit. */
typedef struct {
    const char *quantity, *unit;
    double limit, value;
    long at; /* the case of value, -1: none computed */
} mlpv__rail_limit;
/* The limits checked (deck acceleration always, deflection and dynamic factor when given):
 * their number, at most 3. */
int mlpv__rail_limits(const mlpv__rail_summary *r, mlpv__rail_limit *out);

/* DIR/rail.csv and DIR/rail.json, atomically. */
mlpv_status mlpv__rail_write_csv(const char *dir, const mlpv__rail_summary *r, mlpv_error *err);
mlpv_status mlpv__rail_write_json(const char *dir, const mlpv__rail_summary *r,
                                  const mlpv__sweep_run_info *info, mlpv_error *err);
/* DIR/rail.png (the largest deck acceleration against speed, a curve per train, the limit
 * and the resonance speeds marked) and DIR/rail_envelope.png (along the span at the
 * governing case: the largest |acceleration| with the limit, the deflections), with their
 * .gp scripts and rail.dat, rail_envelope.dat; run = 0 writes those only. */
mlpv_status mlpv__rail_plot(const char *dir, const mlpv__rail_summary *r, int run, mlpv_error *err);

#endif
