# Finding Debian's libraries in the way that works on Debian 12 and 13 alike.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(MvpYamlCpp REQUIRED)
set(MVP_YAML_TARGET mvp::yaml_cpp)
# Geodesy (navigation): part of the vehicle build, so required.
find_package(MvpGeographicLib REQUIRED)

# An optional component is switched off (with a message) when its library is missing, unless
# MVP_REQUIRE_ALL is ON (as in CI), where a missing library is an error: no test skips silently.
macro(mvp_optional_missing option what hint)
  if(MVP_REQUIRE_ALL)
    message(FATAL_ERROR "${option} is ON and MVP_REQUIRE_ALL is ON, but ${what} was not found: ${hint}")
  else()
    message(WARNING "${what} not found: ${option} switched off (${hint})")
    set(${option} OFF)
  endif()
endmacro()

set(MVP_HAVE_CERES OFF)
if(MVP_WITH_CERES)
  find_package(Ceres QUIET)
  if(Ceres_FOUND)
    if(Ceres_VERSION VERSION_LESS 2.1)
      mvp_optional_missing(MVP_WITH_CERES "Ceres >= 2.1 (Manifold API)" "found ${Ceres_VERSION}")
    else()
      set(MVP_HAVE_CERES ON)
      message(STATUS "mvp-gnc: Ceres ${Ceres_VERSION}: calibration tools ON")
    endif()
  else()
    mvp_optional_missing(MVP_WITH_CERES "Ceres" "apt-get install libceres-dev")
  endif()
endif()

set(MVP_HAVE_IPOPT OFF)
if(MVP_WITH_IPOPT)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(MVP_PC_IPOPT QUIET IMPORTED_TARGET ipopt)
  endif()
  if(MVP_PC_IPOPT_FOUND)
    set(MVP_HAVE_IPOPT ON)
    message(STATUS "mvp-gnc: Ipopt ${MVP_PC_IPOPT_VERSION}: offline allocation reference ON")
  else()
    mvp_optional_missing(MVP_WITH_IPOPT "Ipopt (pkg-config ipopt)" "apt-get install coinor-libipopt-dev")
  endif()
endif()

set(MVP_HAVE_OPENCV OFF)
if(MVP_WITH_OPENCV)
  find_package(MvpOpenCV QUIET)
  if(MvpOpenCV_FOUND)
    set(MVP_HAVE_OPENCV ON)
    message(STATUS "mvp-gnc: OpenCV ${MvpOpenCV_VERSION} (core, imgproc, imgcodecs): imaging tools ON")
  else()
    mvp_optional_missing(MVP_WITH_OPENCV "OpenCV (core, imgproc, imgcodecs)"
      "apt-get install libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev")
  endif()
endif()

# pybind11 >= 3.0 comes from the Python build requirements (Debian 12's 2.10 cannot handle numpy 2):
# point CMake at the pip-installed one explicitly, never at /usr/lib/cmake/pybind11.
macro(mvp_find_pybind11)
  if(NOT pybind11_DIR)
    execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
                    OUTPUT_VARIABLE _mvp_pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                    RESULT_VARIABLE _mvp_pybind11_rc)
    if(NOT _mvp_pybind11_rc EQUAL 0)
      message(FATAL_ERROR "pybind11 >= 3.0 is needed in ${Python_EXECUTABLE}: pip install 'pybind11>=3'")
    endif()
    set(pybind11_DIR "${_mvp_pybind11_dir}")
  endif()
  find_package(pybind11 3.0 CONFIG REQUIRED NO_DEFAULT_PATH PATHS "${pybind11_DIR}")
  message(STATUS "mvp-gnc: pybind11 ${pybind11_VERSION} from ${pybind11_DIR}")
endmacro()
