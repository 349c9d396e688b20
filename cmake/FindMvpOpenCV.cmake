# Finds the three OpenCV modules the imaging tools use (core, imgproc, imgcodecs) and defines the
# imported target mvp::opencv. Debian ships OpenCV's CMake config package and its pkg-config file only
# in the libopencv-dev meta-package (every module, ~190 packages); the per-module packages
# libopencv-{core,imgproc,imgcodecs}-dev carry headers and libraries alone, so a config package is
# used when there is one and a plain search for the header and the three libraries otherwise.
# Sets MvpOpenCV_VERSION.
if(TARGET mvp::opencv)
  return()
endif()
set(_mvp_cv_libs "")
find_package(OpenCV 4 QUIET CONFIG COMPONENTS core imgproc imgcodecs)
if(OpenCV_FOUND)
  set(_mvp_cv_libs opencv_core opencv_imgproc opencv_imgcodecs)
  set(MvpOpenCV_VERSION ${OpenCV_VERSION})
else()
  find_path(MVP_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
  find_library(MVP_OPENCV_CORE_LIBRARY opencv_core)
  find_library(MVP_OPENCV_IMGPROC_LIBRARY opencv_imgproc)
  find_library(MVP_OPENCV_IMGCODECS_LIBRARY opencv_imgcodecs)
  if(MVP_OPENCV_INCLUDE_DIR AND MVP_OPENCV_CORE_LIBRARY AND MVP_OPENCV_IMGPROC_LIBRARY
     AND MVP_OPENCV_IMGCODECS_LIBRARY
     AND EXISTS "${MVP_OPENCV_INCLUDE_DIR}/opencv2/imgproc.hpp"
     AND EXISTS "${MVP_OPENCV_INCLUDE_DIR}/opencv2/imgcodecs.hpp")
    file(STRINGS "${MVP_OPENCV_INCLUDE_DIR}/opencv2/core/version.hpp" _mvp_cv_ver
         REGEX "^#define CV_VERSION_(MAJOR|MINOR|REVISION) ")
    string(REGEX REPLACE ".*MAJOR +([0-9]+).*MINOR +([0-9]+).*REVISION +([0-9]+).*" "\\1.\\2.\\3"
           MvpOpenCV_VERSION "${_mvp_cv_ver}")
    foreach(_m core imgproc imgcodecs)
      string(TOUPPER ${_m} _M)
      add_library(mvp::opencv_${_m} UNKNOWN IMPORTED)
      set_target_properties(mvp::opencv_${_m} PROPERTIES
        IMPORTED_LOCATION "${MVP_OPENCV_${_M}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${MVP_OPENCV_INCLUDE_DIR}")
      list(APPEND _mvp_cv_libs mvp::opencv_${_m})
    endforeach()
  endif()
endif()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(MvpOpenCV REQUIRED_VARS _mvp_cv_libs VERSION_VAR MvpOpenCV_VERSION
  FAIL_MESSAGE "OpenCV (core, imgproc, imgcodecs) not found: install Debian's libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev")
if(MvpOpenCV_FOUND)
  add_library(mvp::opencv INTERFACE IMPORTED)
  set_target_properties(mvp::opencv PROPERTIES INTERFACE_LINK_LIBRARIES "${_mvp_cv_libs}")
endif()
