/* mlpv_plot_script's file names reach gnuplot (outfile='.NAME.tmp.XXXXXX' on its command
 * line, the script as its argument): a name with a quote must be refused, not run. Before the
 * check, png_name "x';system('touch injected');'.png" closed the string and gnuplot ran the
 * command in DIR. */
#include "mlpv/plot.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

static const char script[] = "set terminal dumb\nset output outfile\nplot x\n";

static int exists(const char *dir, const char *name)
{
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return access(p, F_OK) == 0;
}

static void test_hostile_names_refused(void **state)
{
    (void)state;
    char dir[] = "/tmp/mlpv_plot_names.XXXXXX";
    assert_non_null(mkdtemp(dir));
    const char *png[] = {"x';system('touch injected');'.png", "a\nsystem('touch injected')", "../x.png",
                         ".hidden.png", "-e.png", "", NULL};
    mlpv_error err;
    for (int i = 0; png[i]; i++) {
        mlpv_error_clear(&err);
        assert_int_equal(mlpv_plot_script(dir, "x.gp", script, png[i], mlpv_plot_gnuplot_available(), &err),
                         MLPV_EINVAL);
        assert_non_null(strstr(err.message, "bad png name"));
    }
    mlpv_error_clear(&err);
    assert_int_equal(mlpv_plot_script(dir, "-x.gp", script, "x.png", 0, &err), MLPV_EINVAL);
    assert_non_null(strstr(err.message, "bad script name"));
    assert_false(exists(dir, "injected"));
    assert_false(exists(dir, "x.gp")); /* refused before anything is written */
    /* a plain name still works: the script is written (and drawn when gnuplot is here) */
    mlpv_error_clear(&err);
    assert_int_equal(mlpv_plot_script(dir, "x.gp", script, "x_1-a.png", 0, &err), MLPV_OK);
    assert_true(exists(dir, "x.gp"));
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_hostile_names_refused)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
