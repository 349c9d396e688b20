# libFuzzer targets (clang only), built by tests/fuzz/run.sh: the vehicle loader, the mission loader,
# the thrust-curve inversion, the motor board's line reader, the links loader, the operator channel's
# message check and the navigation sensors' parsers (NMEA 0183, VectorNav, the DVL A50's JSON), on the modules they exercise (core, actuators, config, and the
# sensors and guidance the mission loader and helm use) compiled with the fuzzer's instrumentation and
# ASan + UBSan. Not part of the normal build or of CI.
cmake_minimum_required(VERSION 3.16)
project(mvp_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(MVP_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../..")
list(APPEND CMAKE_MODULE_PATH "${MVP_ROOT}/cmake")
set(MVP_WITH_CERES OFF)
set(MVP_WITH_IPOPT OFF)
include(MvpDependencies)
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g -O1)
file(GLOB MVP_FUZZ_SOURCES "${MVP_ROOT}/cpp/src/core/*.cpp" "${MVP_ROOT}/cpp/src/actuators/*.cpp"
     "${MVP_ROOT}/cpp/src/config/*.cpp" "${MVP_ROOT}/cpp/src/guidance/*.cpp"
     "${MVP_ROOT}/cpp/src/sensors/*.cpp" "${MVP_ROOT}/cpp/src/runtime/mcu_protocol.cpp"
     "${MVP_ROOT}/cpp/src/runtime/sensor_protocols.cpp" "${MVP_ROOT}/cpp/src/runtime/json_text.cpp")
add_library(mvp_fuzz_core STATIC ${MVP_FUZZ_SOURCES})
target_include_directories(mvp_fuzz_core PUBLIC "${MVP_ROOT}/cpp/include")
target_link_libraries(mvp_fuzz_core PUBLIC Eigen3::Eigen ${MVP_YAML_TARGET} mvp::geographiclib nlohmann_json::nlohmann_json)
# The operator channel's message check, with the bounded JSON parser it reads through.
find_package(Threads REQUIRED)
file(GLOB MVP_FUZZ_CORE_ONLY "${MVP_ROOT}/cpp/src/core/*.cpp")
add_library(mvp_fuzz_operator STATIC "${MVP_ROOT}/cpp/src/runtime/operator_channel.cpp"
            "${MVP_ROOT}/cpp/src/runtime/json_text.cpp" ${MVP_FUZZ_CORE_ONLY})
target_include_directories(mvp_fuzz_operator PUBLIC "${MVP_ROOT}/cpp/include" "${MVP_ROOT}/cpp/src/runtime")
target_link_libraries(mvp_fuzz_operator PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
foreach(target vehicle_yaml mission_yaml thrust_curve mcu_lines links_yaml operator_channel nmea vectornav a50)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  if(target STREQUAL operator_channel)
    target_link_libraries(fuzz_${target} PRIVATE mvp_fuzz_operator)  # needs only core and its own two files
  else()
    target_link_libraries(fuzz_${target} PRIVATE mvp_fuzz_core)
  endif()
  target_compile_definitions(fuzz_${target} PRIVATE MVP_ROOT_DIR="${MVP_ROOT}")
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
