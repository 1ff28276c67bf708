# bench: the benchmark harness (sweeps against llvmpipe, softpipe and Embree; run by
# `rtb bench`), the rasteriser's own benchmark, and the plots (plot.py).
add_library(bench_harness src/harness.cpp)
target_include_directories(bench_harness PUBLIC include)
target_link_libraries(bench_harness
  PUBLIC raster nlohmann_json::nlohmann_json
  PRIVATE projection scene reference rtb_options fmt::fmt)

add_executable(raster_bench raster_bench.cpp)
target_link_libraries(raster_bench PRIVATE projection raster scene rtb_options)
