# Benchmarks: each prints our figure beside a named peer's, measured in the same run. They are not
# part of the test command; a smoke run of each (--smoke) is. bench/run_allocation_bench.py drives the
# allocation benches (bench_qp_replay, bench_allocate) together with the peers (DAQP compiled once by
# the set-up, bench/setup_peers.py, from its pinned PyPI sdist into build/bench-peers/; OSQP, quadprog).
file(GLOB MVP_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
# The photomosaic bench (against cv::Stitcher) needs the imaging tools built with Ceres.
if(NOT (TARGET mvp_imaging AND MVP_HAVE_CERES))
  list(REMOVE_ITEM MVP_BENCH_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/bench_mosaic.cpp")
endif()
foreach(src ${MVP_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mvp_core mvp_simulation)
  if(name STREQUAL "bench_mosaic")
    target_link_libraries(${name} PRIVATE mvp_imaging)
  endif()
  # bench_allocate --smoke reads an example vehicle from the source tree.
  target_compile_definitions(${name} PRIVATE MVP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(MVP_BUILD_TESTS)
    add_test(NAME smoke_${name} COMMAND ${name} --smoke)
  endif()
endforeach()
