# Benchmarks are built with the project but never run by the test suite.
file(GLOB MLPV_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src ${MLPV_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${MLPV_PRIVATE_INCLUDE_DIRS})
  target_link_libraries(${name} PRIVATE mlpv)
endforeach()
