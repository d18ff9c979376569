/* Scenario files (SPEC "Scenario file"): JSON with comments, checked key by key.
 *
 * Every key is case-sensitive; unknown and duplicate keys, wrong types, non-finite numbers
 * and out-of-range values are errors (MLPV_ESCENARIO, err->path the JSON path such as
 * "vehicles[2].mass", err->line the 1-based line of the value, 0 for a value from --set,
 * whose message then ends in "(from --set)").
 * Choices the SPEC leaves open:
 * - bridge.model defaults to simply_supported, bridge.damping_ratio to 0 (undamped);
 *   length, mass_per_length, modes and one of EI / first_frequency are required.
 *   Models: simply_supported, continuous (spans), each optionally with dampers (the
 *   complex-mode continuum); modes_table (file: real modes); complex_modes (file:
 *   eigenvalues, right and left eigenfunctions, format in docs/guide.md; keys file, modes).
 * - vehicles[i].model, position and speed are required; a vehicle must move (speed != 0
 *   or acceleration != 0). Models: force, sprung_mass, quarter_car, half_car, state_space.
 * - platoon needs exactly one entry in vehicles; copy k starts k * spacing behind it.
 * - road absent: smooth with patch 0.24. An iso8608 profile covers from the rearmost
 *   starting contact (or 0) to the foremost one (or L), widened by 10 m plus one second
 *   of travel at the highest vehicle speed on each side. table files are relative to the
 *   scenario file's directory.
 * - road.features entries are profile objects with a required "profile"; the road's own
 *   profile (default smooth) and its features are summed.
 * - table CSV: rows "x,h" with x increasing, '#' comments and blank lines skipped, one
 *   header line allowed; a bad row is reported as "FILE:LINE: ..." at road.file.
 * - name: non-empty, < 128 characters, no '/' (it names the default out/<name>).
 * - simulate.duration <= 0 means the library's default (duration_given stays 0).
 * - simulate.points: an array, or a grid {"from", "to", "count"} (count 1..MLPV_MAX_POINTS
 *   equally spaced points, ends included, from and to in [0, L], distinct when count > 1).
 * - bridge.additional_damping: "none" (default) or "en1991-2" (simply_supported,
 *   continuous, modes_table): mlpv_en1991_additional_damping of the span added to every
 *   damping ratio; the span is the length, the longest span, the table's length.
 * - analyze.speeds are speed magnitudes (> 0): each vehicle keeps its direction.
 * Not thread-safe only in one respect: cJSON records its last parse error in a global. */
#ifndef MLPV_SCENARIO_H
#define MLPV_SCENARIO_H

/* The scenario layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_SCENARIO
#error "mlpv/scenario.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/plant.h"
#include "mlpv/sim.h"
#include "mlpv/synth.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MLPV_MAX_POINTS 64
#define MLPV_MAX_CHANNELS 32
#define MLPV_MAX_SPEEDS 64

typedef struct {
    int present;            /* the section was given */
    /* grid of vehicle 1's front-contact position (m); default (also when analyze is absent):
     * from the span entry (0, or L when vehicle 1 travels towards -x) to vehicle 1's
     * position when the last contact of the last vehicle leaves the span */
    double from, to;
    int count;              /* default 201 */
    int grid_given;
    int nspeeds;
    double speeds[MLPV_MAX_SPEEDS];
    int ninputs, noutputs;  /* default: inputs ["d"], outputs ["w@<L/2>"] */
    char inputs[MLPV_MAX_CHANNELS][32], outputs[MLPV_MAX_CHANNELS][32];
    int eig, h2, hinf, lyap, cqlf, pdlf, l2gain; /* compute flags (default eig, h2, hinf, lyap) */
    int modes;              /* 0: all */
    double stream_spacing;  /* > 0: periodic-stream analysis */
    int knots;              /* pdlf knots (default 5) */
    int rate_given;
    double rate[2];         /* parameter-rate bounds [lo, hi] for the certificates */
} mlpv_scenario_analyze;

/* The sweep section (SPEC "Parametric studies"), checked when the scenario is loaded;
 * what each case runs is checked case by case by the sweep layer (mlpv/sweep.h). */
#define MLPV_SWEEP_MAX_AXES 8
#define MLPV_SWEEP_MAX_VARY 16
#define MLPV_SWEEP_MAX_CASES 10000000L
#define MLPV_SWEEP_KEY_SIZE 160
#define MLPV_SWEEP_VALUE_SIZE 64 /* a value's JSON text, at most 63 characters */

typedef enum { MLPV_SWEEP_SIMULATE = 0, MLPV_SWEEP_ANALYZE = 1 } mlpv_sweep_task;
typedef enum { MLPV_DRAW_UNIFORM = 0, MLPV_DRAW_NORMAL = 1, MLPV_DRAW_INTEGERS = 2 } mlpv_sweep_draw;

typedef struct {
    char key[MLPV_SWEEP_KEY_SIZE]; /* a scenario key as --set spells it: vehicles[0].speed */
    int count;
    char **text;  /* count values as JSON texts ("25", "\"bump\""), exact: doubles are
                   * written in their shortest round-trip form */
    double *num;  /* count values as numbers (NAN for a value that is not a number) */
    int log;      /* a range with "spacing": "log" */
} mlpv_sweep_axis;

typedef struct {
    char key[MLPV_SWEEP_KEY_SIZE];
    mlpv_sweep_draw kind;
    double a, b; /* uniform [a, b); normal mean a, standard deviation b; integers a..b */
} mlpv_sweep_vary;

typedef struct {
    int present;
    mlpv_sweep_task task;  /* default simulate */
    int zip;               /* combine: 0 product (default), 1 zip */
    int naxes;
    mlpv_sweep_axis axes[MLPV_SWEEP_MAX_AXES];
    int mc_count;          /* Monte Carlo draws per grid case; 0: none */
    unsigned long long seed;
    int nvary;
    mlpv_sweep_vary vary[MLPV_SWEEP_MAX_VARY];
    int keep_cases;        /* write each case's files under DIR/cases/ (default false) */
    long ngrid;            /* grid cases (1 with no axis) */
    long ncases;           /* ngrid * max(1, mc_count) */
} mlpv_scenario_sweep;

/* The rail section (docs/rail.md, "The EN 1991-2 check as one run"): the trains one
 * train vehicle of the scenario takes in turn, each over a range of speeds refined near
 * the resonance speeds v = n0 D / i, and the limits of the check. The scenario runs the
 * `selected` train (rail.train); its sweep section (mlpv/sweep.h) is made from the rail
 * section: the zip of rail.train and vehicles[vehicle].speed, train by train, speeds
 * ascending. */
#define MLPV_RAIL_MAX_TRAINS 32
#define MLPV_RAIL_NAME_SIZE 32
#define MLPV_RAIL_MAX_RESONANCES 16

typedef struct {
    char name[MLPV_RAIL_NAME_SIZE]; /* "A1".."A10" or the name given with an axle list */
    int hslm;                       /* 1..10: HSLM-A<hslm>; 0: an axle list */
    double coach_length;            /* D, m: HSLM's table, or "coach_length" (0: not given,
                                     * no refinement) */
    int nresonances;                /* v = n0 D / i (km/h) within the speed range, i = 1.. */
    double resonance_kmh[MLPV_RAIL_MAX_RESONANCES];
    int resonance_order[MLPV_RAIL_MAX_RESONANCES];
} mlpv_rail_train;

typedef struct {
    int present;
    int vehicle;                    /* the train vehicle the trains replace (default 0) */
    int ntrains;
    mlpv_rail_train trains[MLPV_RAIL_MAX_TRAINS];
    int selected;                   /* the train this scenario runs */
    double from_kmh, to_kmh, step_kmh;
    int refine;                     /* add speeds near v = n0 D / i (default 1) */
    double first_frequency;         /* n0 of the bridge alone, Hz */
    int direct_fastening;           /* track: 0 ballasted (3.5 m/s^2), 1 direct fastening (5) */
    double limit_acceleration;      /* m/s^2 */
    double limit_deflection;        /* m, 0: not checked */
    double limit_dynamic_factor;    /* 0: not checked */
    double line_speed_kmh;          /* 0: not given */
} mlpv_scenario_rail;

/* The parsed JSON document of a scenario, opaque outside the scenario layer. */
typedef struct mlpv_scenario_doc mlpv_scenario_doc;

typedef struct {
    char name[128];
    char path[1024];          /* file it came from ("" for text) */
    double gravity;
    mlpv_plant *plant;        /* built from bridge, vehicles, platoon, road, contact */
    mlpv_sim_options sim;     /* sim.points points at `points` below */
    int npoints;
    double points[MLPV_MAX_POINTS];
    int duration_given;
    mlpv_scenario_analyze analyze;
    mlpv_scenario_doc *doc;   /* the parsed document after --set overrides (opaque: the
                               * scenario layer's; tuned.json and the tune spec use it) */
    int has_tune;             /* a "tune" section was given (checked when loaded) */
    int plots;                /* simulate.plots (default 1): draw the PNGs */
    mlpv_scenario_sweep sweep; /* given, or made from the rail section */
    mlpv_scenario_rail rail;
    /* bridge.additional_damping "en1991-2" (docs/rail.md): given, the ratio added to every
     * mode's damping (mlpv_en1991_additional_damping of the span) and that span (m: the
     * length, the longest span of a continuous beam, the length of a modes table) */
    int additional_damping_given;
    double additional_damping, additional_damping_span;
} mlpv_scenario;

/* Parse scenario text; `origin` names it in messages (a file name or "<demo>").
 * sets[k] are "PATH=VALUE" overrides (SPEC --set), applied in order before checking:
 * PATH is keys and [index]es ("vehicles[0].speed", "simulate.points"); VALUE is JSON, or a
 * plain string when it does not parse ("road.profile=bump"). A missing key (and a missing
 * object on the way) is created, then checked like the file's keys; a missing array element
 * or a step through a value that is not an object or array is an error.
 * Errors: MLPV_ESCENARIO with err->path (JSON path) and err->line set. */
MLPV_API mlpv_status mlpv_scenario_parse(const char *text, const char *origin, const char *const *sets,
                                int nsets, mlpv_scenario **out, mlpv_error *err);
/* Read and parse a file (MLPV_EIO if it cannot be read). */
MLPV_API mlpv_status mlpv_scenario_load(const char *file, const char *const *sets, int nsets,
                               mlpv_scenario **out, mlpv_error *err);
MLPV_API void mlpv_scenario_free(mlpv_scenario *s);

/* Blank // and / * * / comments with spaces, keeping every newline and every string intact.
 * Works in place; returns MLPV_ESCENARIO (with the line) for an unterminated comment. */
MLPV_API mlpv_status mlpv_json_strip_comments(char *text, mlpv_error *err);

/* ---- what the scenario layer adds to synthesis (mlpv/synth.h) ---------------------- */

/* The scenario's tune section (checked when the scenario was loaded) as a spec: objective
 * channels default to the analyze section's, the grid to its from/to with 33 positions,
 * the crossing to the simulate section. MLPV_EINVAL if there is no tune section. */
MLPV_API mlpv_status mlpv_scenario_tune_spec(const mlpv_scenario *sc, mlpv_tune_spec *spec, mlpv_error *err);
/* DIR/tuned.json: the scenario as run (after --set), its tune section replaced by a
 * controller section holding k; with spec (may be NULL) its analyze section gets the
 * tune's grid, inputs and outputs (no speeds, no stream; compute keeps eig and the
 * objective's norm), so `mlpv analyze tuned.json` reproduces the tune's frozen numbers. */
MLPV_API mlpv_status mlpv_tune_write_scenario(const char *dir, const mlpv_scenario *sc,
                                     const mlpv_tune_spec *spec, const mlpv_controller *k,
                                     mlpv_error *err);
/* Read a schedule from tune.json ("schedule" or "parameters") or a tuned scenario
 * ("controller" section) text. Gain names must be as the laws make them (a letter or '_',
 * then letters, digits, '_', '.'), values finite. A tuned scenario's names are checked
 * against its controller only by loading it (mlpv_scenario_parse), as `mlpv export` does. */
MLPV_API mlpv_status mlpv_schedule_parse(const char *text, const char *origin, mlpv_schedule *s,
                                mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
