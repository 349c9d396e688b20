# A C++ user on the vehicle: find the installed package and link mvp::core.
cmake_minimum_required(VERSION 3.18)
project(mvp_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(mvp_gnc 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mvp::core)
# The vehicle's program: VehicleLoop on mvp::core alone (no simulation library).
add_executable(vehicle_program vehicle_program.cpp)
target_link_libraries(vehicle_program PRIVATE mvp::core)
