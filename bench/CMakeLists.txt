# bench: the rasteriser's own benchmark (the full sweep against llvmpipe and Embree
# is a later part of the harness).
add_executable(raster_bench raster_bench.cpp)
target_link_libraries(raster_bench PRIVATE projection raster scene rtb_options)
