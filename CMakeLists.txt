# mvp-gnc: one CMake project for the Python wheel, the C++ install (vehicle deploy) and the tests.
cmake_minimum_required(VERSION 3.18)
project(mvp_gnc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the static core links into the Python module too
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MVP_BUILD_PYTHON "Build the Python extension module mvp_gnc._core" ON)
option(MVP_BUILD_TESTS "Build the GoogleTest suite and the install/consumer test" OFF)
option(MVP_BUILD_BENCH "Build the benchmarks under bench/" OFF)
option(MVP_WITH_CERES "Build the Ceres-based calibration tools" ON)
option(MVP_WITH_NLOPT "Build the NLopt-based PID auto-tuner (tuning tools)" ON)
option(MVP_WITH_IPOPT "Build the Ipopt-based offline allocation reference" ON)
option(MVP_WITH_OPENCV "Build the OpenCV-based imaging tools (underwater colour correction; photomosaics with Ceres)" ON)
option(MVP_REQUIRE_ALL "Fail (instead of switching a component off) when an optional dependency is missing" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(MvpDependencies)
include(GNUInstallDirs)

set(MVP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# ---- the vehicle core: everything the vehicle runs, up to runtime's VehicleLoop; Eigen, yaml-cpp,
# GeographicLib and (header-only, at build time) nlohmann-json only
file(GLOB_RECURSE MVP_CORE_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/core/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/config/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/actuators/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/sensors/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/allocation/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/control/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/guidance/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/navigation/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/runtime/*.cpp")
# The simulated loop is runtime too, but it sits above the simulator: it goes with mvp::simulation.
set(MVP_SIMULATED_RUNTIME_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/runtime/simulated_loop.cpp"
                                  "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/runtime/simulated_board.cpp"
                                  "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/runtime/simulated_sensors.cpp")
list(REMOVE_ITEM MVP_CORE_SOURCES ${MVP_SIMULATED_RUNTIME_SOURCES})
add_library(mvp_core STATIC ${MVP_CORE_SOURCES})
add_library(mvp::core ALIAS mvp_core)
set_target_properties(mvp_core PROPERTIES EXPORT_NAME core OUTPUT_NAME mvp_core)
target_include_directories(mvp_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Threads REQUIRED)
target_link_libraries(mvp_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE ${MVP_YAML_TARGET} mvp::geographiclib
                      $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_options(mvp_core PRIVATE ${MVP_WARNINGS})

# ---- the simulator: the plant, the simulated sensors and the simulated loop (SimulatedLoop) ----------
file(GLOB_RECURSE MVP_SIMULATION_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/simulation/*.cpp")
add_library(mvp_simulation STATIC ${MVP_SIMULATION_SOURCES} ${MVP_SIMULATED_RUNTIME_SOURCES})
add_library(mvp::simulation ALIAS mvp_simulation)
set_target_properties(mvp_simulation PROPERTIES EXPORT_NAME simulation OUTPUT_NAME mvp_simulation)
target_link_libraries(mvp_simulation PUBLIC mvp_core)
target_compile_options(mvp_simulation PRIVATE ${MVP_WARNINGS})

# ---- offline tools (optional components) ---------------------------------------------------------
if(MVP_HAVE_CERES)
  file(GLOB_RECURSE MVP_CALIBRATION_SOURCES CONFIGURE_DEPENDS
       "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/calibration/*.cpp")
  if(MVP_CALIBRATION_SOURCES)
    add_library(mvp_calibration STATIC ${MVP_CALIBRATION_SOURCES})
    add_library(mvp::calibration ALIAS mvp_calibration)
    set_target_properties(mvp_calibration PROPERTIES EXPORT_NAME calibration)
    target_link_libraries(mvp_calibration PUBLIC mvp_core PRIVATE Ceres::ceres)
    target_compile_options(mvp_calibration PRIVATE ${MVP_WARNINGS})
  endif()
  # Model identification from logs (tuning): the simulator's model fitted with Ceres.
  # PID auto-tuning on the identified model (autotune.cpp): NLopt, when found.
  file(GLOB_RECURSE MVP_TUNING_SOURCES CONFIGURE_DEPENDS
       "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/tuning/*.cpp")
  if(NOT MVP_HAVE_NLOPT)
    list(REMOVE_ITEM MVP_TUNING_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/tuning/autotune.cpp")
  endif()
  if(MVP_TUNING_SOURCES AND TARGET mvp_calibration)
    add_library(mvp_tuning STATIC ${MVP_TUNING_SOURCES})
    add_library(mvp::tuning ALIAS mvp_tuning)
    set_target_properties(mvp_tuning PROPERTIES EXPORT_NAME tuning)
    target_link_libraries(mvp_tuning PUBLIC mvp_core mvp_simulation mvp_calibration PRIVATE Ceres::ceres)
    if(MVP_HAVE_NLOPT)
      find_package(Threads REQUIRED)
      target_link_libraries(mvp_tuning PRIVATE ${MVP_NLOPT_TARGET} Threads::Threads)
      target_compile_definitions(mvp_tuning PUBLIC MVP_HAVE_AUTOTUNE=1)
    endif()
    target_compile_options(mvp_tuning PRIVATE ${MVP_WARNINGS})
  endif()
endif()

if(MVP_HAVE_IPOPT)
  file(GLOB_RECURSE MVP_REFERENCE_SOURCES CONFIGURE_DEPENDS
       "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/reference/*.cpp")
  if(MVP_REFERENCE_SOURCES)
    add_library(mvp_reference STATIC ${MVP_REFERENCE_SOURCES})
    add_library(mvp::reference ALIAS mvp_reference)
    target_link_libraries(mvp_reference PUBLIC mvp_core PRIVATE PkgConfig::MVP_PC_IPOPT)
    target_compile_options(mvp_reference PRIVATE ${MVP_WARNINGS})
  endif()
endif()

if(MVP_HAVE_OPENCV)
  file(GLOB_RECURSE MVP_IMAGING_SOURCES CONFIGURE_DEPENDS
       "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/imaging/*.cpp")
  # The photomosaics' global adjustment is a Ceres problem: without Ceres, colour correction only.
  if(NOT MVP_HAVE_CERES)
    list(REMOVE_ITEM MVP_IMAGING_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/imaging/mosaic.cpp")
  endif()
  if(MVP_IMAGING_SOURCES)
    add_library(mvp_imaging STATIC ${MVP_IMAGING_SOURCES})
    add_library(mvp::imaging ALIAS mvp_imaging)
    set_target_properties(mvp_imaging PROPERTIES EXPORT_NAME imaging)
    # OpenCV's headers are in the imaging interface (cv::Mat), so its target is public here; the
    # vehicle core never links this library.
    target_link_libraries(mvp_imaging PUBLIC mvp_core mvp::opencv)
    if(MVP_HAVE_CERES)
      target_link_libraries(mvp_imaging PRIVATE Ceres::ceres)
      target_compile_definitions(mvp_imaging PUBLIC MVP_HAVE_MOSAIC=1)
    endif()
    target_compile_options(mvp_imaging PRIVATE ${MVP_WARNINGS})
  endif()
endif()

# ---- C++ install: find_package(mvp_gnc) + mvp::core (the vehicle), mvp::simulation (the simulator) -----
# The program that runs on the vehicle (docs/vehicle_program.md): the vehicle library plus the
# simulated board it can stand in front of (links.yaml transport: simulated).
add_executable(mvp_vehicle cpp/apps/mvp_vehicle.cpp)
set_target_properties(mvp_vehicle PROPERTIES OUTPUT_NAME mvp-vehicle)
target_link_libraries(mvp_vehicle PRIVATE mvp_core mvp_simulation)
target_compile_options(mvp_vehicle PRIVATE ${MVP_WARNINGS})
target_compile_definitions(mvp_vehicle PRIVATE MVP_VERSION="${PROJECT_VERSION}")

include(CMakePackageConfigHelpers)
install(TARGETS mvp_core mvp_simulation EXPORT mvp_gncTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(TARGETS mvp_vehicle RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT dev)
if(SKBUILD_SCRIPTS_DIR)
  # pip install . puts mvp-vehicle on the environment's PATH beside mvp-gnc.
  install(TARGETS mvp_vehicle RUNTIME DESTINATION ${SKBUILD_SCRIPTS_DIR} COMPONENT python)
endif()
# Only the headers of the installed libraries: the offline tools (calibration, tuning, reference,
# imaging) are built for the Python module and the tests but not installed, so their headers would
# name symbols no installed target provides (tests/cpp/consumer checks that they are absent).
install(DIRECTORY cpp/include/mvp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev
        PATTERN "calibration" EXCLUDE PATTERN "tuning" EXCLUDE PATTERN "reference" EXCLUDE
        PATTERN "imaging" EXCLUDE)
install(EXPORT mvp_gncTargets NAMESPACE mvp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mvp_gnc
        COMPONENT dev)
configure_package_config_file(cmake/mvp_gncConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/mvp_gncConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mvp_gnc)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/mvp_gncConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/mvp_gncConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/mvp_gncConfigVersion.cmake"
              cmake/FindMvpYamlCpp.cmake cmake/FindMvpGeographicLib.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mvp_gnc COMPONENT dev)

# ---- Python extension ------------------------------------------------------------------------------
if(MVP_BUILD_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  mvp_find_pybind11()
  file(GLOB MVP_BINDING_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bindings/cpp/*.cpp")
  pybind11_add_module(_core MODULE ${MVP_BINDING_SOURCES})
  target_link_libraries(_core PRIVATE mvp_core mvp_simulation)
  if(TARGET mvp_calibration)
    target_link_libraries(_core PRIVATE mvp_calibration)
    target_compile_definitions(_core PRIVATE MVP_HAVE_CALIBRATION=1)
  endif()
  if(TARGET mvp_tuning)
    target_link_libraries(_core PRIVATE mvp_tuning)
    target_compile_definitions(_core PRIVATE MVP_HAVE_TUNING=1)
  endif()
  if(TARGET mvp_reference)
    target_link_libraries(_core PRIVATE mvp_reference)
    target_compile_definitions(_core PRIVATE MVP_HAVE_REFERENCE=1)
  endif()
  if(TARGET mvp_imaging)
    target_link_libraries(_core PRIVATE mvp_imaging)
    target_compile_definitions(_core PRIVATE MVP_HAVE_IMAGING=1)
  endif()
  target_compile_definitions(_core PRIVATE MVP_VERSION="${PROJECT_VERSION}")
  install(TARGETS _core LIBRARY DESTINATION mvp_gnc COMPONENT python)
endif()

# ---- tests and benchmarks --------------------------------------------------------------------------
if(MVP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
if(MVP_BUILD_BENCH OR MVP_BUILD_TESTS)
  add_subdirectory(bench)
endif()
