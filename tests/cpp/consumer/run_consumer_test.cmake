# ctest driver: cmake --install the dev component into a scratch prefix, then configure, build and
# run the consumer project against it.
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --component dev
                        --prefix "${WORK_DIR}/prefix" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed (${rc})")
endif()
# Headers ship only with their library: the offline tools' are absent, the vehicle's present.
foreach(dir calibration tuning reference imaging)
  if(EXISTS "${WORK_DIR}/prefix/include/mvp/${dir}")
    message(FATAL_ERROR "include/mvp/${dir} installed, but no installed target provides it")
  endif()
endforeach()
foreach(header allocation/allocator.hpp control/controller.hpp simulation/simulator.hpp)
  if(NOT EXISTS "${WORK_DIR}/prefix/include/mvp/${header}")
    message(FATAL_ERROR "include/mvp/${header} not installed")
  endif()
endforeach()
execute_process(COMMAND "${CMAKE_COMMAND}" -S "${SOURCE_DIR}" -B "${WORK_DIR}/build" -G "${GENERATOR}"
                        "-DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix" -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer against the installed package failed (${rc})")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" --build "${WORK_DIR}/build" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed (${rc})")
endif()
execute_process(COMMAND "${WORK_DIR}/build/consumer" "${EXAMPLE}" RESULT_VARIABLE rc
                OUTPUT_VARIABLE out)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer program failed (${rc})")
endif()
if(NOT out MATCHES "vehicle alpha: 4 thrusters" OR NOT out MATCHES "100 m up is down = -100.000 m"
   OR NOT out MATCHES "allocate u = 20 N: ok, achieved u = 20.000000 N"
   OR NOT out MATCHES "controller z 0 -> 2 m: ok, tau z = 40.000 N; allocated: ok, achieved z = 40.000 N")
  message(FATAL_ERROR "unexpected consumer output")
endif()

# The vehicle program: a mission flown by VehicleLoop against readings the program makes up.
execute_process(COMMAND "${WORK_DIR}/build/vehicle_program" "${MISSION}" RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the vehicle program failed (${rc})")
endif()
if(NOT out MATCHES "0 failure\\(s\\)")
  message(FATAL_ERROR "unexpected vehicle program output")
endif()
