/* MPI missing (src/sweep/lazy_mpi.h): the loader compiled with the soname of a library that
 * is not installed fails with a message naming that library and the Debian package, every
 * time it is asked, and looks up no handle. The real soname's load is checked by
 * test_sweep.c (mlpv_sweep_run_mpi) and cli_sweep_mpi.sh (mlpv sweep under mpirun). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#define MLPV_MPI_SONAME "libmpi-not-installed.so.0"
#include "sweep/lazy_mpi.c" /* this copy alone: the test links no other */

#include <string.h>

static void test_missing_mpi(void **state)
{
    (void)state;
    const char *msg = mlpv__mpi_load();
    assert_non_null(msg);
    assert_non_null(strstr(msg, "MPI cannot be loaded (libmpi-not-installed.so.0"));
    assert_non_null(strstr(msg, "libopenmpi3"));
    assert_ptr_equal(mlpv__mpi_load(), msg); /* asked again: the same answer, no retry */
    assert_null(mlpv__mpi_object("ompi_mpi_comm_world"));
    assert_null(mlpv__mpi.Init_thread);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_missing_mpi)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
