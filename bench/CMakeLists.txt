# Benchmarks are built with the project but never run by the test suite.
file(GLOB MLPV_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src ${MLPV_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${MLPV_PRIVATE_INCLUDE_DIRS})
  target_link_libraries(${name} PRIVATE mlpv)
endforeach()

# bench_sweep drives the command: the one of this build and the example it sweeps.
target_compile_definitions(bench_sweep PRIVATE MLPV_BENCH_CLI="$<TARGET_FILE:mlpv_cli>"
  MLPV_BENCH_EXAMPLE="${CMAKE_SOURCE_DIR}/examples/paper_hard.json")
add_dependencies(bench_sweep mlpv_cli)
# bench_rail runs the rail check and its baseline through the command of this build.
target_compile_definitions(bench_rail PRIVATE MLPV_BENCH_CLI="$<TARGET_FILE:mlpv_cli>")
add_dependencies(bench_rail mlpv_cli)
# bench_plots times the command of this build on two examples, with and without plots,
# beside the floor of a process: process_floor links the command's libraries, does nothing.
add_executable(process_floor process_floor.c)
target_link_options(process_floor PRIVATE -Wl,--no-as-needed)
# the command's own NEEDED list (readelf -d build/mlpv): the SUNDIALS vector and dense
# parts are linked into libsundials_cvode/arkode, the command does not name them; BLAS,
# LAPACK and CSDP are loaded at first use, not linked
target_link_libraries(process_floor PRIVATE PkgConfig::CJSON
  PkgConfig::NLOPT SUNDIALS::cvode SUNDIALS::arkode m)
target_compile_definitions(bench_plots PRIVATE MLPV_BENCH_CLI="$<TARGET_FILE:mlpv_cli>"
  MLPV_BENCH_FLOOR="$<TARGET_FILE:process_floor>" MLPV_BENCH_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")
add_dependencies(bench_plots mlpv_cli process_floor)
