/* Internals of the scenario layer: scenario.c (document, simulate, analyze, tune),
 * scenario_json.c (comments, line index, duplicates, --set), scenario_check.c (errors,
 * paths, typed getters), scenario_model.c (bridge, vehicles -> plant), scenario_road.c. */
#ifndef MLPV_SCENARIO_IMPL_H
#define MLPV_SCENARIO_IMPL_H

#include "mlpv/element.h"
#include "mlpv/scenario.h"

#include <cjson/cJSON.h>
#include <stddef.h>

/* cJSON records no positions: the index maps each node of the parsed tree to the
 * line of its key (members) and of its value. Nodes added by --set are not in it,
 * which is how an error knows it came from the command line. */
typedef struct {
    const cJSON *node;
    int key_line, line;
} mlpv__scn_pos;

typedef struct {
    mlpv__scn_pos *pos; /* sorted by node address */
    size_t npos, cap;
    mlpv_error *err;
    char dir[1024]; /* directory of the scenario file, for relative file names */
    double gravity; /* set before the vehicles are built: nonlinear laws' preloads need it */
    int skip_sweep; /* a sweep's case: its sweep section is the base's, not parsed again */
    /* bridge.additional_damping as applied (scenario_bridge.c): the ratio added to every
     * mode, the span it is of (m), and whether "en1991-2" was asked for */
    double added_damping, added_damping_span;
    int added_damping_given;
} mlpv__scn_ctx;

/* Parse stripped text into a tree and fill the line index (syntax errors: ESCENARIO + line). */
mlpv_status mlpv__scn_parse_tree(mlpv__scn_ctx *c, const char *text, cJSON **out);
/* Reject duplicate keys anywhere in the tree. */
mlpv_status mlpv__scn_check_duplicates(mlpv__scn_ctx *c, const cJSON *node, const char *path);
/* Apply one "PATH=VALUE" override to the tree. */
mlpv_status mlpv__scn_apply_set(mlpv__scn_ctx *c, cJSON *root, const char *set);
void mlpv__scn_ctx_free(mlpv__scn_ctx *c);
/* Forget the line numbers of a subtree about to be deleted (its addresses may be reused). */
void mlpv__scn_forget(mlpv__scn_ctx *c, const cJSON *node);

/* Line of a node's value (key = 0) or key (key = 1); 0 if the node came from --set. */
int mlpv__scn_line(const mlpv__scn_ctx *c, const cJSON *node, int key);

/* Record a scenario error at `path`, located at node's value (or key). */
/* file relative to the scenario's folder into full; an error at node/path if it does not fit. */
mlpv_status mlpv__scn_full_path(mlpv__scn_ctx *c, const cJSON *node, const char *path,
                               const char *file, char *full, size_t size);
mlpv_status mlpv__scn_fail(mlpv__scn_ctx *c, const cJSON *node, const char *path, const char *fmt,
                          ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
mlpv_status mlpv__scn_fail_key(mlpv__scn_ctx *c, const cJSON *node, const char *path, const char *fmt,
                              ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
/* Turn an error a constructor put in c->err into a scenario error at path (ENOMEM stays). */
mlpv_status mlpv__scn_wrap(mlpv__scn_ctx *c, const cJSON *node, const char *path, mlpv_status s);

/* "parent.key" / "parent[i]" (just "key" at the root). */
void mlpv__scn_path(char *buf, size_t size, const char *parent, const char *key);
void mlpv__scn_path_index(char *buf, size_t size, const char *parent, int i);
/* "a string", "an array", ... for "must be a number (got a string)". */
const char *mlpv__scn_type_name(const cJSON *node);

/* Every key of obj must be in `allowed` (NULL-terminated); keys in `later` (may be NULL)
 * get "not supported yet". `what` names the object in the message ("a quarter_car"). */
mlpv_status mlpv__scn_check_keys(mlpv__scn_ctx *c, const cJSON *obj, const char *path,
                                const char *const *allowed, const char *const *later,
                                const char *what);
/* Must be an object (array): "must be an object (got a number)". */
mlpv_status mlpv__scn_check_object(mlpv__scn_ctx *c, const cJSON *node, const char *path);
mlpv_status mlpv__scn_check_array(mlpv__scn_ctx *c, const cJSON *node, const char *path);

/* Number checks (flags combine). */
enum {
    MLPV_SCN_REQUIRED = 1, /* the key must be present */
    MLPV_SCN_POSITIVE = 2, /* > 0 */
    MLPV_SCN_NONNEG = 4,   /* >= 0 */
    MLPV_SCN_RATIO = 8,    /* in [0, 1) */
    MLPV_SCN_NONZERO = 16  /* != 0 */
};
/* node at path as a [lo, hi] pair of numbers (check_number's flags) with lo <= hi. */
mlpv_status mlpv__scn_pair(mlpv__scn_ctx *c, const cJSON *node, const char *path, int flags,
                           double v[2]);
mlpv_status mlpv__scn_check_number(mlpv__scn_ctx *c, const cJSON *node, const char *path, int flags,
                                  double *out);
/* Member `key` of obj as a number; absent: *out = def (or "is required"). *given (may be
 * NULL) says whether it was there. */
mlpv_status mlpv__scn_get_number(mlpv__scn_ctx *c, const cJSON *obj, const char *path,
                                const char *key, int flags, double def, double *out, int *given);
mlpv_status mlpv__scn_check_int(mlpv__scn_ctx *c, const cJSON *node, const char *path, long min,
                               long max, long *out);
mlpv_status mlpv__scn_get_int(mlpv__scn_ctx *c, const cJSON *obj, const char *path, const char *key,
                             int flags, long min, long max, long def, long *out);
/* Member `key` as a string; `allowed` (NULL-terminated, may be NULL for any string) lists
 * the accepted values, `later` the ones that get "not supported yet". *out points into the
 * tree (def when absent). */
mlpv_status mlpv__scn_get_string(mlpv__scn_ctx *c, const cJSON *obj, const char *path,
                                const char *key, int flags, const char *def,
                                const char *const *allowed, const char *const *later,
                                const char **out);

/* Member `key` as true/false (absent: def). */
mlpv_status mlpv__scn_get_bool(mlpv__scn_ctx *c, const cJSON *obj, const char *P, const char *key,
                               int def, int *out);

/* scenario_sweep.c: the sweep section (SPEC "Parametric studies"), absent: present = 0. */
mlpv_status mlpv__scn_parse_sweep(mlpv__scn_ctx *c, const cJSON *root, mlpv_scenario *s);
void mlpv__scn_sweep_clear(mlpv_scenario_sweep *sw);

/* scenario_rail.c: the rail section (docs/rail.md). Before the plant is built: read it
 * and put the selected train's axles into its vehicle; after: the resonance speeds and,
 * unless c->skip_sweep, the sweep section it makes. Absent: present = 0. */
mlpv_status mlpv__scn_rail_select(mlpv__scn_ctx *c, cJSON *root, mlpv_scenario *s);
mlpv_status mlpv__scn_rail_cases(mlpv__scn_ctx *c, mlpv_scenario *s);

/* A train's "axles" of obj ([[offset, load], ...]) into off and load (MLPV_MAX_CONTACTS). */
mlpv_status mlpv__scn_get_train_axles(mlpv__scn_ctx *c, const cJSON *obj, const char *P,
                                      double *off, double *load, int *n);

/* element_law_scenario.c: member `key` of obj as an element law (mlpv/element.h): a number
 * (a linear law, checked with `flags` as a plain number) or a law object; spring says
 * whether it is a stiffness key. Absent: *given = 0 and the linear law `def`. */
mlpv_status mlpv__scn_get_law(mlpv__scn_ctx *c, const cJSON *obj, const char *path, const char *key,
                             int flags, int spring, double def, mlpv_law *out, int *given);
/* The quarter-car axle keys (MLPV__SCN_AXLE_LAW_KEYS) as laws (tyre_damping optional, 0). */
mlpv_status mlpv__scn_get_axle_laws(mlpv__scn_ctx *c, const cJSON *obj, const char *path,
                                   mlpv_law laws[4]);
extern const char *const MLPV__SCN_AXLE_LAW_KEYS[];
/* Whether any of keys (NULL-terminated) is an object in obj (a law, not a number). */
int mlpv__scn_any_law(const cJSON *obj, const char *const *keys);
void mlpv__scn_clear_laws(mlpv_law *laws, int n);
/* analyze.linearize_at (node: its array): set the elements' frozen linearisation points
 * (mlpv_element lin_*): [{"vehicle": i (optional: all), "element": name, "deflection": m,
 * "rate": m/s}, ...]. For the analyze section's parser to call on the built plant. */
mlpv_status mlpv__scn_linearize_at(mlpv__scn_ctx *c, const cJSON *node, const char *path,
                                  mlpv_plant *p);

/* scenario_synthesize.c: the synthesize section checked (absent: nothing to do). */
mlpv_status mlpv__scn_check_synthesize(mlpv__scn_ctx *c, const cJSON *root, const mlpv_scenario *sc);

/* scenario_road.c: the road section (absent: smooth, patch 0.24) for these vehicles. */
/* The bridge section (scenario_bridge.c) and one vehicle (scenario_vehicle.c). */
mlpv_status mlpv__scn_build_bridge(mlpv__scn_ctx *c, const cJSON *root, mlpv_continuum **out);
mlpv_status mlpv__scn_build_vehicle(mlpv__scn_ctx *c, const cJSON *v, const char *P,
                                   mlpv_vehicle *out);
mlpv_status mlpv__scn_build_road(mlpv__scn_ctx *c, const cJSON *root, const mlpv_vehicle *veh,
                                int nveh, double L, mlpv_road **out);
/* scenario_model.c: continuum, vehicles, platoon, road, contact -> plant. */
mlpv_status mlpv__scn_build_plant(mlpv__scn_ctx *c, const cJSON *root, double gravity,
                                 mlpv_plant **out);

/* The scenario's document: the opaque mlpv_scenario_doc is its cJSON tree. */
static inline const cJSON *mlpv__scn_doc_json(const mlpv_scenario *s)
{
    return (const cJSON *)s->doc;
}
/* Its "tune" section, NULL if absent. */
static inline const cJSON *mlpv__scn_doc_tune(const mlpv_scenario *s)
{
    return cJSON_GetObjectItemCaseSensitive((const cJSON *)s->doc, "tune");
}

#endif
