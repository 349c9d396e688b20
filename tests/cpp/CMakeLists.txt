find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE MVP_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp")
# The tests of an optional tool library (Ceres, Ipopt, OpenCV: left out of a vehicle or cross build)
# are built only with that library.
foreach(part calibration tuning reference imaging)
  if(NOT TARGET mvp_${part})
    list(FILTER MVP_TEST_SOURCES EXCLUDE REGEX "/${part}/test_[^/]*\\.cpp$")
  endif()
endforeach()
file(GLOB MVP_TEST_SUPPORT CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp")
add_executable(mvp_tests ${MVP_TEST_SOURCES} ${MVP_TEST_SUPPORT})
# The vehicle core's private headers (cpp/src) too: its JSON parser is tested on its own.
target_include_directories(mvp_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/cpp/src/runtime")
target_link_libraries(mvp_tests PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(mvp_tests PRIVATE mvp_core mvp_simulation mvp::geographiclib GTest::gtest_main)
if(TARGET mvp_calibration)
  target_link_libraries(mvp_tests PRIVATE mvp_calibration)
  target_compile_definitions(mvp_tests PRIVATE MVP_HAVE_CALIBRATION=1)
endif()
if(TARGET mvp_tuning)
  target_link_libraries(mvp_tests PRIVATE mvp_tuning)
  target_compile_definitions(mvp_tests PRIVATE MVP_HAVE_TUNING=1)
endif()
if(TARGET mvp_reference)
  target_link_libraries(mvp_tests PRIVATE mvp_reference)
  target_compile_definitions(mvp_tests PRIVATE MVP_HAVE_REFERENCE=1)
endif()
if(TARGET mvp_imaging)
  target_link_libraries(mvp_tests PRIVATE mvp_imaging)
  target_compile_definitions(mvp_tests PRIVATE MVP_HAVE_IMAGING=1)
endif()
target_compile_definitions(mvp_tests PRIVATE
  MVP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MVP_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
# Every heap allocation in the test binary (the static core included) goes through the counters of
# support/alloc_counter.cpp, so that tests can prove the real-time paths allocate nothing.
target_link_options(mvp_tests PRIVATE
  -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=free)
gtest_discover_tests(mvp_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES ENVIRONMENT "MVP_SHARED_DATA_DIR=${PROJECT_SOURCE_DIR}/../shared/data")

# The vehicle's view: install the C++ package, then build and run a tiny program against it with
# find_package(mvp_gnc) and mvp::core.
add_test(NAME install_and_consume
  COMMAND "${CMAKE_COMMAND}"
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_test
    -DEXAMPLE=${PROJECT_SOURCE_DIR}/examples/alpha/vehicle.yaml
    -DMISSION=${PROJECT_SOURCE_DIR}/examples/alpha/survey.yaml
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(install_and_consume PROPERTIES TIMEOUT 600)

# Module layering: every include in cpp/ goes to a module below the includer (scripts/check_layering.py).
# The second runs the check on a fixture with one upward include and expects it reported.
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter)
add_test(NAME layering COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layering.py
                               ${PROJECT_SOURCE_DIR})
add_test(NAME layering_reports_an_upward_include
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layering.py
          ${PROJECT_SOURCE_DIR}/tests/data/layering_upward)
set_tests_properties(layering_reports_an_upward_include PROPERTIES
  PASS_REGULAR_EXPRESSION "cpp/src/config/upward.cpp:3: module config includes module guidance \\(not below it\\)")
# ... and a vehicle runtime file that includes the simulator (only the simulated loop may).
add_test(NAME layering_keeps_the_simulator_out_of_the_vehicle_loop
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layering.py
          ${PROJECT_SOURCE_DIR}/tests/data/layering_upward)
set_tests_properties(layering_keeps_the_simulator_out_of_the_vehicle_loop PROPERTIES
  PASS_REGULAR_EXPRESSION "cpp/src/runtime/vehicle_loop.cpp:3: vehicle runtime file includes simulation/simulator.hpp")
