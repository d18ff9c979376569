# Tests are grouped in folders by layer (base, models, plant, sim, lpv, synth, scenario, cli,
# security, package). Every tests/*/test_*.c is one CTest test linked against mlpv and
# cmocka; tests/support/ holds what several share.
pkg_check_modules(CMOCKA IMPORTED_TARGET cmocka)
if(NOT CMOCKA_FOUND)
  message(FATAL_ERROR "mlpv tests need cmocka: install the Debian package 'libcmocka-dev'")
endif()
file(GLOB MLPV_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.c)
file(GLOB MLPV_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.c)
if(NOT MLPV_HAVE_MPI) # MPI's loader is built with MPI only
  list(FILTER MLPV_TESTS EXCLUDE REGEX "/test_lazy_mpi\\.c$")
endif()
foreach(src ${MLPV_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} ${MLPV_TEST_SUPPORT})
  target_include_directories(${name} PRIVATE ${MLPV_PRIVATE_INCLUDE_DIRS} ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/support)
  # PkgConfig::MATIO: the tests that write or read .mat files with matio themselves
  target_link_libraries(${name} PRIVATE mlpv PkgConfig::CMOCKA PkgConfig::MATIO)
  target_include_directories(${name} PRIVATE ${MPI_C_INCLUDE_DIRS}) # test_lazy_mpi: <mpi.h>
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT
    "MLPV_SOURCE_DIR=${CMAKE_SOURCE_DIR};MLPV_BINARY_DIR=${CMAKE_BINARY_DIR};CMOCKA_MESSAGE_OUTPUT=stdout")
endforeach()
# Shell-driven end-to-end tests of the command: tests/cli/cli_*.sh
file(GLOB MLPV_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_*.sh)
list(FILTER MLPV_CLI_TESTS EXCLUDE REGEX "_mpi\\.sh$")
foreach(script ${MLPV_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${script} $<TARGET_FILE:mlpv_cli> ${CMAKE_SOURCE_DIR}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
# mlpv sweep under mpirun: built with MPI and with a launcher only (exit 77: it cannot start)
if(MLPV_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  add_test(NAME cli_sweep_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_sweep_mpi.sh
    $<TARGET_FILE:mlpv_cli> ${CMAKE_SOURCE_DIR} ${MPIEXEC_EXECUTABLE}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(cli_sweep_mpi PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
# Hostile input files: tests/security/*.sh (the reproducers of the hardening issue)
file(GLOB MLPV_SECURITY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/security/*.sh)
list(FILTER MLPV_SECURITY_TESTS EXCLUDE REGEX "/common\\.sh$")
foreach(script ${MLPV_SECURITY_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME security_${name} COMMAND bash ${script} $<TARGET_FILE:mlpv_cli> ${CMAKE_SOURCE_DIR}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
# The one-way rule between the library's folders (docs/architecture.md), on the objects
add_test(NAME layers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/layers.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
# make install's package used by a program (not under the sanitizers: a program that links
# an instrumented libmlpv.so needs the sanitizer runtime itself)
if(NOT MLPV_SANITIZE)
  add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/install.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
endif()
# test_alloc_failure fails the library's allocations one by one through linker wraps.
if(TARGET test_alloc_failure)
  target_link_options(test_alloc_failure PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
endif()
