cmake_minimum_required(VERSION 3.19)
project(mlpv VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Release or Debug" FORCE)
endif()

option(MLPV_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(MLPV_WERROR "Treat warnings as errors" OFF)
option(MLPV_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang only) instead of the tests" OFF)
option(MLPV_MPI "Distribute mlpv sweep across MPI ranks when MPI is found (Debian: libopenmpi-dev)" ON)

add_compile_options(-Wall -Wextra -Wshadow -Wno-unused-parameter)
if(MLPV_WERROR)
  add_compile_options(-Werror)
endif()
if(MLPV_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MLPV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_definitions(_XOPEN_SOURCE=700)
include(GNUInstallDirs)

# Dependencies: each missing one names the Debian package that provides it.
find_package(PkgConfig REQUIRED)
macro(mlpv_require_pc var module debpkg)
  pkg_check_modules(${var} IMPORTED_TARGET ${module})
  if(NOT ${var}_FOUND)
    message(FATAL_ERROR "mlpv needs ${module}: install the Debian package '${debpkg}' (apt-get install ${debpkg}), or run 'make run' as root")
  endif()
endmacro()
mlpv_require_pc(LAPACK lapack liblapack-dev)
mlpv_require_pc(BLAS blas libopenblas-dev)
mlpv_require_pc(CJSON libcjson libcjson-dev)
mlpv_require_pc(NLOPT nlopt libnlopt-dev)
find_package(SUNDIALS 6 CONFIG QUIET COMPONENTS cvode arkode nvecserial sunlinsoldense sunmatrixdense)
if(NOT SUNDIALS_FOUND OR SUNDIALS_VERSION VERSION_GREATER_EQUAL 7)
  # 7 removed CVodeSetErrHandlerFn (src/sim/sim.c); its config file accepts any newer version
  message(FATAL_ERROR "mlpv needs SUNDIALS CVODE 6.x: install the Debian package 'libsundials-dev'")
endif()
find_library(CSDP_LIBRARY sdp)
find_path(CSDP_INCLUDE_DIR csdp/declarations.h)
if(NOT CSDP_LIBRARY OR NOT CSDP_INCLUDE_DIR)
  message(FATAL_ERROR "mlpv needs CSDP: install the Debian package 'libsdp-dev' (apt-get install libsdp-dev)")
endif()
# The soname of a library file, for dlopen (default when the file or objdump is missing).
find_program(MLPV_OBJDUMP objdump)
function(mlpv_soname var file default)
  set(so "${default}")
  if(file AND MLPV_OBJDUMP)
    execute_process(COMMAND ${MLPV_OBJDUMP} -p ${file} OUTPUT_VARIABLE dump ERROR_QUIET)
    string(REGEX MATCH "SONAME +([^ \n]+)" match "${dump}")
    if(CMAKE_MATCH_1)
      set(so "${CMAKE_MATCH_1}")
    endif()
  endif()
  set(${var} "${so}" PARENT_SCOPE)
endfunction()
mlpv_require_pc(MATIO matio libmatio-dev)
# matio is loaded when a .mat file is first used (src/base/matio_lazy.c), not linked: its
# dependencies (HDF5, curl, gnutls, ...) cost every process ~16 ms of start-up. Its soname
# is read here from the library pkg-config found.
find_library(MLPV_MATIO_FILE NAMES matio HINTS ${MATIO_LIBRARY_DIRS})
mlpv_soname(MLPV_MATIO_SONAME "${MLPV_MATIO_FILE}" "libmatio.so")
message(STATUS "matio: loaded at first use as ${MLPV_MATIO_SONAME}")
# BLAS, LAPACK and CSDP are loaded at their first call (src/base/lapack.c, lpv/lmi/sdp_csdp.c),
# not linked: OpenBLAS took 6.4 of the 9.7 ms a process spent loading the command's libraries,
# and a crossing calls none of them. Their sonames, as for matio.
find_library(MLPV_LAPACK_FILE NAMES lapack HINTS ${LAPACK_LIBRARY_DIRS})
mlpv_soname(MLPV_LAPACK_SONAME "${MLPV_LAPACK_FILE}" "liblapack.so.3")
find_library(MLPV_BLAS_FILE NAMES blas HINTS ${BLAS_LIBRARY_DIRS})
mlpv_soname(MLPV_BLAS_SONAME "${MLPV_BLAS_FILE}" "libblas.so.3")
mlpv_soname(MLPV_CSDP_SONAME "${CSDP_LIBRARY}" "libsdp.so.0")
message(STATUS "BLAS, LAPACK, CSDP: loaded at first use as ${MLPV_BLAS_SONAME}, ${MLPV_LAPACK_SONAME}, ${MLPV_CSDP_SONAME}")
set(MLPV_DEPS PkgConfig::CJSON PkgConfig::NLOPT
  SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense
  ${CMAKE_DL_LIBS} m pthread)
# MPI is optional: without it mlpv sweep runs in one process (src/sweep/sweep_mpi.c is left out)
set(MLPV_HAVE_MPI OFF)
if(MLPV_MPI)
  find_package(MPI COMPONENTS C QUIET)
  if(MPI_C_FOUND)
    # loaded when a sweep runs under a launcher (src/sweep/lazy_mpi.c), not linked: its
    # libraries cost every process start-up time. Its soname, as for matio.
    set(MLPV_HAVE_MPI ON)
    list(GET MPI_C_LIBRARIES 0 _mlpv_mpi_file)
    mlpv_soname(MLPV_MPI_SONAME "${_mlpv_mpi_file}" "libmpi.so")
    message(STATUS "MPI: loaded by mlpv sweep under a launcher as ${MLPV_MPI_SONAME}")
  else()
    message(STATUS "MPI not found: mlpv sweep runs in one process (install libopenmpi-dev for mpirun)")
  endif()
endif()

# The library's layers, lowest first (docs/architecture.md): each is one OBJECT library
# whose files may use only their own layer and the ones before it. Its private headers
# are visible only from there up, and every public header names its layer, so a
# forbidden include fails the build; tests/package/layers.sh checks the symbols the same way.
set(MLPV_LAYERS base bridge vehicle road plant sim io lpv synth scenario sweep)
set(MLPV_DIRS_base src/base)
set(MLPV_DIRS_bridge src/bridge)
set(MLPV_DIRS_vehicle src/vehicle)
set(MLPV_DIRS_road src/road)
set(MLPV_DIRS_plant src/plant)
set(MLPV_DIRS_sim src/sim)
set(MLPV_DIRS_io src/io)
set(MLPV_DIRS_lpv lpv/norms lpv/lmi lpv/form lpv/sweep lpv/stream lpv/cert lpv/grid lpv/io)
set(MLPV_DIRS_synth synth synth/law synth/tune synth/lpvsyn synth/io)
set(MLPV_DIRS_scenario src/scenario)
set(MLPV_DIRS_sweep src/sweep src/sweep/io)
set(MLPV_LAYER_RANKS)
set(rank 0)
foreach(layer IN LISTS MLPV_LAYERS)
  string(TOUPPER ${layer} L)
  list(APPEND MLPV_LAYER_RANKS MLPV_LAYER_${L}=${rank})
  math(EXPR rank "${rank} + 1")
endforeach()
set(MLPV_LAYER_CLI ${rank})
list(APPEND MLPV_LAYER_RANKS MLPV_LAYER_CLI=${MLPV_LAYER_CLI})

configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/include/mlpv/version.h @ONLY)
configure_file(cmake/config.h.in ${CMAKE_BINARY_DIR}/include/mlpv/config.h @ONLY)
set(MLPV_PUBLIC_INCLUDE ${CMAKE_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/include)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(MLPV_OBJECTS)
set(MLPV_PRIVATE_INCLUDE_DIRS) # grows layer by layer: a layer sees the private headers below it
set(rank 0)
foreach(layer IN LISTS MLPV_LAYERS)
  set(sources)
  foreach(dir IN LISTS MLPV_DIRS_${layer})
    file(GLOB dir_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*.c)
    if(NOT MLPV_HAVE_MPI)
      list(FILTER dir_sources EXCLUDE REGEX "_mpi\\.c$")
    endif()
    list(APPEND sources ${dir_sources})
    list(APPEND MLPV_PRIVATE_INCLUDE_DIRS ${CMAKE_SOURCE_DIR}/${dir})
  endforeach()
  add_library(mlpv_${layer} OBJECT ${sources})
  set_target_properties(mlpv_${layer} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(mlpv_${layer} PRIVATE ${MLPV_PUBLIC_INCLUDE} ${MLPV_PRIVATE_INCLUDE_DIRS}
    ${CSDP_INCLUDE_DIR} ${MATIO_INCLUDE_DIRS} ${MPI_C_INCLUDE_DIRS})
  target_compile_definitions(mlpv_${layer} PRIVATE MLPV_LAYER=${rank} ${MLPV_LAYER_RANKS}
    MLPV_MATIO_SONAME="${MLPV_MATIO_SONAME}" MLPV_MPI_SONAME="${MLPV_MPI_SONAME}"
    MLPV_LAPACK_SONAME="${MLPV_LAPACK_SONAME}" MLPV_BLAS_SONAME="${MLPV_BLAS_SONAME}"
    MLPV_CSDP_SONAME="${MLPV_CSDP_SONAME}")
  target_link_libraries(mlpv_${layer} PRIVATE ${MLPV_DEPS})
  list(APPEND MLPV_OBJECTS $<TARGET_OBJECTS:mlpv_${layer}>)
  math(EXPR rank "${rank} + 1")
endforeach()

# libmlpv.a (target mlpv: the command, the tests and the benchmarks link it, internal
# functions included) and libmlpv.so (only MLPV_API functions exported).
add_library(mlpv STATIC ${MLPV_OBJECTS})
add_library(mlpv_shared SHARED ${MLPV_OBJECTS})
set_target_properties(mlpv PROPERTIES EXPORT_NAME mlpv_static)
set_target_properties(mlpv_shared PROPERTIES OUTPUT_NAME mlpv EXPORT_NAME mlpv
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
foreach(t mlpv mlpv_shared)
  target_include_directories(${t} INTERFACE "$<BUILD_INTERFACE:${MLPV_PUBLIC_INCLUDE}>"
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endforeach()
target_link_libraries(mlpv PUBLIC ${MLPV_DEPS})
# CSDP, loaded later, must bind its per-iteration hook user_exit to mlpv's
# (lpv/lmi/sdp_csdp.c): a program linking libmlpv.a exports it. libmlpv.so exports it itself.
target_link_options(mlpv INTERFACE "LINKER:--export-dynamic-symbol=user_exit")
target_link_libraries(mlpv_shared PRIVATE ${MLPV_DEPS})

file(GLOB MLPV_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.c)
add_executable(mlpv_cli ${MLPV_CLI_SOURCES})
set_target_properties(mlpv_cli PROPERTIES OUTPUT_NAME mlpv)
target_include_directories(mlpv_cli PRIVATE ${MLPV_PRIVATE_INCLUDE_DIRS} ${MPI_C_INCLUDE_DIRS})
target_compile_definitions(mlpv_cli PRIVATE MLPV_LAYER=${MLPV_LAYER_CLI} ${MLPV_LAYER_RANKS})
target_link_libraries(mlpv_cli PRIVATE mlpv)

# The installed targets carry in the build tree the search path they get when installed
# (none: the system's directories). Otherwise CMake pads their build-tree RUNPATH with a
# trailing ':' for the install-time rewrite, and the loader reads that empty element as the
# working directory: a libcjson.so.1 left in a results folder ran inside `mlpv` started there
# (tests/security/library_search_path.sh).
set_target_properties(mlpv_cli mlpv_shared PROPERTIES BUILD_WITH_INSTALL_RPATH ON)

# make install PREFIX=... (SPEC "Installing the library")
file(RELATIVE_PATH MLPV_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
set(MLPV_PC_PRIVATE_LIBS "-lsundials_cvode -lsundials_arkode -lsundials_nvecserial -lsundials_sunlinsoldense -lsundials_sunmatrixdense -ldl -lm -lpthread -Wl,--export-dynamic-symbol=user_exit")
configure_file(cmake/mlpv.pc.in ${CMAKE_BINARY_DIR}/mlpv.pc @ONLY)
install(TARGETS mlpv mlpv_shared EXPORT mlpvTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS mlpv_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
file(GLOB MLPV_PUBLIC_HEADERS ${CMAKE_SOURCE_DIR}/include/mlpv/*.h)
install(FILES ${MLPV_PUBLIC_HEADERS} ${CMAKE_BINARY_DIR}/include/mlpv/version.h
  ${CMAKE_BINARY_DIR}/include/mlpv/config.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mlpv)
install(FILES ${CMAKE_BINARY_DIR}/mlpv.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
include(CMakePackageConfigHelpers)
set(MLPV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mlpv)
configure_package_config_file(cmake/mlpvConfig.cmake.in ${CMAKE_BINARY_DIR}/mlpvConfig.cmake
  INSTALL_DESTINATION ${MLPV_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/mlpvConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/mlpvConfig.cmake ${CMAKE_BINARY_DIR}/mlpvConfigVersion.cmake
  DESTINATION ${MLPV_CMAKE_DIR})
install(EXPORT mlpvTargets NAMESPACE mlpv:: DESTINATION ${MLPV_CMAKE_DIR})

if(MLPV_FUZZ) # tests/fuzz/run.sh: the harnesses, linked with libFuzzer's main
  foreach(name fuzz_scenario fuzz_csv fuzz_set fuzz_lpv_file)
    add_executable(${name} tests/fuzz/${name}.c)
    target_include_directories(${name} PRIVATE ${MLPV_PRIVATE_INCLUDE_DIRS})
    target_link_libraries(${name} PRIVATE mlpv)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
  return()
endif()

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
