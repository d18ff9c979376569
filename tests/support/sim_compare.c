/* Examples loaded and summaries compared (sim_compare.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>

#include "sim_compare.h"

mlpv_scenario *test_load_example(const char *example, const char *set)
{
    const char *src = getenv("MLPV_SOURCE_DIR");
    char file[1024];
    snprintf(file, sizeof file, "%s/examples/%s", src ? src : "../..", example);
    mlpv_error e;
    mlpv_error_clear(&e);
    mlpv_scenario *sc = NULL;
    mlpv_status s = mlpv_scenario_load(file, &set, set ? 1 : 0, &sc, &e);
    if (s) print_error("%s: %s\n", file, e.message);
    assert_int_equal(s, 0);
    return sc;
}

#define SAME_ARRAY(x, n) assert_memory_equal(a->x, b->x, (size_t)(n) * sizeof *a->x)
#define SAME(x) assert_memory_equal(&a->x, &b->x, sizeof a->x)

void test_same_summary(const mlpv_sim_summary *a, const mlpv_sim_summary *b)
{
    SAME(npoints), SAME(ncontacts), SAME(nt), SAME(nactuators), SAME(nveh), SAME(nbody);
    SAME_ARRAY(max_w, a->npoints), SAME_ARRAY(min_w, a->npoints);
    SAME_ARRAY(max_abs_a, a->npoints);
    SAME_ARRAY(max_W, a->ncontacts), SAME_ARRAY(min_W, a->ncontacts);
    SAME_ARRAY(max_dynamic_force, a->ncontacts), SAME_ARRAY(static_force, a->ncontacts);
    SAME_ARRAY(w_mid, a->nt), SAME_ARRAY(w_static_mid, a->nt);
    SAME(mid), SAME(max_w_mid), SAME(t_max_w_mid), SAME(max_w_static_mid), SAME(t_max_static);
    SAME(DAF), SAME(t_end), SAME(nwarnings), SAME(warnings);
    SAME(i_max_a), SAME(max_a_deck), SAME(x_max_a_deck), SAME(t_max_a_deck);
    SAME(modes), SAME(rail);
    SAME_ARRAY(max_body_acc, a->nveh), SAME_ARRAY(t_max_body_acc, a->nveh);
    SAME_ARRAY(body_state, a->nveh);
    SAME_ARRAY(max_actuator_force, a->nactuators);
}
