# Finds the OpenCV modules the imaging tools use (core, imgproc, imgcodecs for the colour correction;
# features2d, calib3d, flann and stitching for the mosaics) and defines the imported target mvp::opencv. Debian ships OpenCV's CMake config package and its pkg-config file only
# in the libopencv-dev meta-package (every module, ~190 packages); the per-module packages
# libopencv-<module>-dev carry headers and libraries alone, so a config package is used when there is
# one and a plain search for the headers and the libraries otherwise.
# Sets MvpOpenCV_VERSION.
if(TARGET mvp::opencv)
  return()
endif()
set(_mvp_cv_libs "")
set(_mvp_cv_modules core imgproc imgcodecs features2d calib3d flann stitching)
find_package(OpenCV 4 QUIET CONFIG COMPONENTS ${_mvp_cv_modules})
if(OpenCV_FOUND)
  foreach(_m ${_mvp_cv_modules})
    list(APPEND _mvp_cv_libs opencv_${_m})
  endforeach()
  set(MvpOpenCV_VERSION ${OpenCV_VERSION})
else()
  find_path(MVP_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
  set(_mvp_cv_all TRUE)
  foreach(_m ${_mvp_cv_modules})
    string(TOUPPER ${_m} _M)
    find_library(MVP_OPENCV_${_M}_LIBRARY opencv_${_m})
    if(NOT MVP_OPENCV_${_M}_LIBRARY OR NOT EXISTS "${MVP_OPENCV_INCLUDE_DIR}/opencv2/${_m}.hpp")
      set(_mvp_cv_all FALSE)
    endif()
  endforeach()
  if(MVP_OPENCV_INCLUDE_DIR AND _mvp_cv_all)
    file(STRINGS "${MVP_OPENCV_INCLUDE_DIR}/opencv2/core/version.hpp" _mvp_cv_ver
         REGEX "^#define CV_VERSION_(MAJOR|MINOR|REVISION) ")
    string(REGEX REPLACE ".*MAJOR +([0-9]+).*MINOR +([0-9]+).*REVISION +([0-9]+).*" "\\1.\\2.\\3"
           MvpOpenCV_VERSION "${_mvp_cv_ver}")
    foreach(_m ${_mvp_cv_modules})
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
  FAIL_MESSAGE "OpenCV (core, imgproc, imgcodecs, features2d, calib3d, flann, stitching) not found: install Debian's libopencv-{core,imgproc,imgcodecs,features2d,calib3d,flann,stitching}-dev")
if(MvpOpenCV_FOUND)
  add_library(mvp::opencv INTERFACE IMPORTED)
  set_target_properties(mvp::opencv PROPERTIES INTERFACE_LINK_LIBRARIES "${_mvp_cv_libs}")
endif()
