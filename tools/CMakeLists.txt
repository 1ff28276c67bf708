# rtb: the testbed's command-line program (sub-commands in rtb/, one file each).
# cairo draws the figure sheets and plots (rtb/sheet.h): PkgConfig::Cairo, found by figures/.
add_library(rtb_commands STATIC
  rtb/explain.cpp
  rtb/render.cpp
  rtb/crosscheck.cpp
  rtb/bench.cpp
  rtb/keystone.cpp
  rtb/outputs.cpp
  rtb/phantom.cpp
  rtb/lod.cpp
  rtb/sheet.cpp
  rtb/template.cpp
  rtb/figure.cpp
  rtb/installation.cpp)
target_include_directories(rtb_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtb_commands
  PUBLIC projection raster scene reference figures installation bench_harness nlohmann_json::nlohmann_json
  PRIVATE rtb_options fmt::fmt PkgConfig::Cairo)

add_executable(rtb rtb/main.cpp)
target_link_libraries(rtb PRIVATE rtb_commands rtb_options CLI11::CLI11 fmt::fmt TBB::tbb)
