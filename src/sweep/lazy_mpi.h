/* Private: MPI, loaded when a sweep runs under an MPI launcher, not when mlpv starts.
 * Open MPI and its eight libraries (hwloc, libevent, udev, ...) cost every mlpv process
 * start-up time whatever the command: 3-4 ms of CPU (bench/README.md, "The process":
 * `mlpv --version` 14.9-16.5 -> 11.1-12.3 ms CPU once it was no longer linked). A file that talks MPI
 * includes this header instead of <mpi.h>: the types and constants are MPI's own, each
 * MPI_* function it uses is a pointer filled by mlpv__mpi_load() (dlopen of
 * MLPV_MPI_SONAME, found at configure time, RTLD_GLOBAL as Open MPI's plugins need), and
 * Open MPI's predefined handles (MPI_COMM_WORLD, MPI_INT, MPI_MAX, ...: addresses of its
 * globals) are looked up in the loaded library. Call mlpv__mpi_load() before any MPI
 * call; a program that linked MPI itself gets the same library (dlopen finds it loaded). */
#ifndef MLPV_LAZY_MPI_H
#define MLPV_LAZY_MPI_H

#include <mpi.h>

#define MLPV__MPI_FUNCTIONS(X)                                                             \
    X(Init_thread) X(Initialized) X(Query_thread) X(Is_thread_main) X(Finalize) X(Abort)   \
    X(Comm_rank) X(Comm_size) X(Send) X(Recv) X(Iprobe) X(Get_count) X(Bcast) X(Ibcast)  \
    X(Allreduce) X(Iallreduce) X(Test)

typedef struct {
#define MLPV__MPI_POINTER(name) __typeof__(MPI_##name) *name;
    MLPV__MPI_FUNCTIONS(MLPV__MPI_POINTER)
#undef MLPV__MPI_POINTER
} mlpv__mpi_api;

extern mlpv__mpi_api mlpv__mpi;

/* Load MPI once (thread-safe); NULL when it is loaded, else why not (names the library and
 * its Debian package), for messages. */
const char *mlpv__mpi_load(void);

/* An Open MPI predefined handle: the address of the global `name` in the loaded library. */
void *mlpv__mpi_object(const char *name);

#define MPI_Init_thread (*mlpv__mpi.Init_thread)
#define MPI_Initialized (*mlpv__mpi.Initialized)
#define MPI_Query_thread (*mlpv__mpi.Query_thread)
#define MPI_Is_thread_main (*mlpv__mpi.Is_thread_main)
#define MPI_Finalize (*mlpv__mpi.Finalize)
#define MPI_Abort (*mlpv__mpi.Abort)
#define MPI_Comm_rank (*mlpv__mpi.Comm_rank)
#define MPI_Comm_size (*mlpv__mpi.Comm_size)
#define MPI_Send (*mlpv__mpi.Send)
#define MPI_Recv (*mlpv__mpi.Recv)
#define MPI_Iprobe (*mlpv__mpi.Iprobe)
#define MPI_Get_count (*mlpv__mpi.Get_count)
#define MPI_Bcast (*mlpv__mpi.Bcast)
#define MPI_Ibcast (*mlpv__mpi.Ibcast)
#define MPI_Allreduce (*mlpv__mpi.Allreduce)
#define MPI_Iallreduce (*mlpv__mpi.Iallreduce)
#define MPI_Test (*mlpv__mpi.Test)

#ifdef OPEN_MPI /* its handles are &ompi_mpi_comm_world and the like (MPICH: integers) */
#undef OMPI_PREDEFINED_GLOBAL
#define OMPI_PREDEFINED_GLOBAL(type, global) ((type)mlpv__mpi_object(#global))
#endif

#endif
