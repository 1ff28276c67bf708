# A program of someone else's, built against the installed package: find_package(rtb).
cmake_minimum_required(VERSION 3.25)
project(rtb_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(rtb 0.1 REQUIRED)
# The flag the testbed's results depend on comes with its targets.
get_target_property(options rtb::raster INTERFACE_COMPILE_OPTIONS)
if(NOT "-ffp-contract=off" IN_LIST options)
  message(FATAL_ERROR "rtb::raster does not carry -ffp-contract=off (has: ${options})")
endif()
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE rtb::scene rtb::raster rtb::projection)
