# Benchmarks: each prints our figure beside a named peer's, measured in the same run. They are not
# part of the test command; a smoke run of each (--smoke) is.
file(GLOB MVP_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(src ${MVP_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mvp_core)
  if(MVP_BUILD_TESTS)
    add_test(NAME smoke_${name} COMMAND ${name} --smoke)
  endif()
endforeach()
