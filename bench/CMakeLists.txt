# bench: the benchmark harness (sweeps against llvmpipe, softpipe and Embree; run by
# `rtb bench`), the rasteriser's own benchmark, what a gather costs (gather_bench), and the plots
# (plot.py).
add_library(bench_harness src/harness.cpp)
target_include_directories(bench_harness PUBLIC include)
target_link_libraries(bench_harness
  PUBLIC raster nlohmann_json::nlohmann_json
  PRIVATE projection scene reference rtb_options fmt::fmt)

add_executable(raster_bench raster_bench.cpp)
target_link_libraries(raster_bench PRIVATE projection raster scene rtb_options)

find_package(hwy REQUIRED)
add_executable(gather_bench gather_bench.cpp)
target_include_directories(gather_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}) # HWY_TARGET_INCLUDE
target_link_libraries(gather_bench PRIVATE hwy::hwy rtb_options)
