/* Reports: result files written atomically, and the simulation summary.
 *
 * Every file is written to DIR/.NAME.tmp.XXXXXX and renamed onto DIR/NAME only once it
 * is complete, so a failed or interrupted run never leaves a truncated file behind and
 * never clobbers the previous good result. The library never prints: the functions
 * here write files and fill an mlpv_error. */
#ifndef MLPV_REPORT_H
#define MLPV_REPORT_H

/* The io layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_IO
#error "mlpv/report.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/plant.h"
#include "mlpv/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Create a directory and its parents (mode 0777 & ~umask); an existing one is reused. */
MLPV_API mlpv_status mlpv_report_mkdir(const char *dir, mlpv_error *err);

/* Remove every temporary file mlpv is writing (DIR/.NAME.tmp.XXXXXX, the PNGs' too) and
 * the command's staging folder with the files in it, after stopping the gnuplot children
 * drawing there: async-signal-safe, for a SIGINT/SIGTERM handler, which then ends the
 * process (the command's does). The results already in place stay. */
MLPV_API void mlpv_report_remove_temporaries(void);

/* Write a whole string as DIR/NAME atomically. */
MLPV_API mlpv_status mlpv_report_write_text(const char *dir, const char *name, const char *text,
                                   mlpv_error *err);

#define MLPV_SIM_MAX_WARNINGS 8

/* What a simulation amounts to (SPEC simulate.json). Arrays are malloc'd. Warnings, for
 * moving vehicles: one never on the span during the run (its DAF share is nothing), one
 * still on the span at the end (the peaks and the DAF are of a truncated run), a speed
 * above 150 m/s (km/h given as m/s?), two vehicles overlapping at t = 0; with a train,
 * bridge modes short of the EN 1991-2 cut-off. The DAF is EN 1991-2's 1 + phi'_dyn
 * (deflection based) for a train too: every axle is a contact with its load as d_j. */
typedef struct {
    int npoints, ncontacts; /* ncontacts: the road contacts (mlpv_plant_road_contacts) */
    double *max_w, *min_w;         /* npoints: extreme deflection at each output point (m) */
    double *max_W, *min_W;         /* ncontacts: extreme total contact force (N) */
    double *max_dynamic_force;     /* ncontacts: max |W_j - d_j| (N) */
    double *static_force;          /* ncontacts: d_j (N) */
    double mid;                    /* the DAF point: the middle of the longest span (L/2) */
    double max_w_mid, t_max_w_mid; /* peak midspan deflection and when */
    double max_w_static_mid, t_max_static; /* peak of the same loads applied statically */
    double DAF;                   /* max_w_mid / max_w_static_mid (NAN if no static load) */
    double *w_mid, *w_static_mid; /* nt: midspan deflection, dynamic and static */
    int nt;
    double t_end; /* time of the last output row (s) */
    int nwarnings; /* implausible input that still gave a result (simulate.json "warnings") */
    char warnings[MLPV_SIM_MAX_WARNINGS][200];
    /* Railway outputs (docs/rail.md, "Railway outputs"). The deck acceleration at the
     * output points: its largest magnitude at each (the envelope along the span with
     * max_w and min_w) and the largest of all, at point i_max_a (-1 without points). */
    double *max_abs_a;                       /* npoints, m/s^2 */
    int i_max_a;
    double max_a_deck, x_max_a_deck, t_max_a_deck; /* m/s^2, m, s */
    /* The bridge modes against the EN 1991-2 cut-off. A warning when a train crosses
     * (some vehicle's model is "train") and modes.enough is 0. */
    mlpv_en1991_modes modes;
    int rail;
    /* The vertical acceleration of each vehicle's sprung mass (passenger comfort): the
     * derivative of its body velocity states (sprung_mass vz, quarter_car and half_car
     * v_b (the centre of gravity's bounce), a train's sprung axles v_b1 .. v_bn), from the
     * right-hand side at each output row; the largest magnitude over the rows and over
     * the vehicle's body states. Vehicles without such a state (forces, state_space,
     * controllers): NAN and body_state -1. */
    int nveh, nbody;               /* vehicles; those with a body state */
    double *max_body_acc;          /* nveh, m/s^2 */
    double *t_max_body_acc;        /* nveh, s */
    int *body_state;               /* nveh: the state (within the vehicle) of the max */
    /* Structural actuators (contacts ncontacts.. of the plant): not contacts, their own
     * peak force on the bridge (N). */
    int nactuators;
    double *max_actuator_force;    /* nactuators: max |F_a| */
} mlpv_sim_summary;

/* Summarise res (from mlpv_simulate on p). The static midspan deflection at each output
 * time loads every contact (in flight too) with its static share d_j at its position. */
MLPV_API mlpv_status mlpv_sim_summarize(const mlpv_plant *p, const mlpv_sim_result *res,
                               mlpv_sim_summary *sum, mlpv_error *err);
MLPV_API void mlpv_sim_summary_clear(mlpv_sim_summary *sum);


/* DIR/simulate.csv. Columns: t, w@X (each point), W1..Wm (the road contacts), then v@X,
 * a@X (each point), pos1..posm (contact positions, m), w_static@MID (midspan deflection
 * under the static loads), then actuator1.. (the force of each structural actuator on
 * the bridge, N, downward positive). One row per output time, numbers as %.10g. */
MLPV_API mlpv_status mlpv_report_simulate_csv(const char *dir, const mlpv_plant *p,
                                     const mlpv_sim_result *res, const mlpv_sim_summary *sum,
                                     mlpv_error *err);
/* DIR/simulate.json: name, max_w, min_w, max_W, min_W, max_dynamic_force, static_force,
 * DAF (with the peaks it is the ratio of), max_actuator_force (with actuators), solver
 * statistics. */
MLPV_API mlpv_status mlpv_report_simulate_json(const char *dir, const char *name, const mlpv_plant *p,
                                      const mlpv_sim_result *res, const mlpv_sim_summary *sum,
                                      mlpv_error *err);

/* DIR/road.csv: x (m), h (m, the elevation a contact sees there: patch-filtered, as in
 * mlpv_road_eval) every MLPV_ROAD_CSV_STEP over the stretch the road contacts covered
 * during res (coarser if that passes MLPV_ROAD_CSV_MAX_ROWS rows), so the profile used
 * can be checked, e.g. an ISO 8608 class from its PSD. Nothing without a contact. */
#define MLPV_ROAD_CSV_STEP 0.01
#define MLPV_ROAD_CSV_MAX_ROWS 2000000
MLPV_API mlpv_status mlpv_report_road_csv(const char *dir, const mlpv_plant *p, const mlpv_sim_result *res,
                                 mlpv_error *err);
/* 1 if p has a road with features (not smooth): simulate writes road.csv for it. */
MLPV_API int mlpv_report_has_road(const mlpv_plant *p);

#ifdef __cplusplus
}
#endif
#endif
