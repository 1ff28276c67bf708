# raster: the from-scratch SIMD rasteriser. Knows matrices, clip planes and buffers;
# nothing of sites or meshes.
find_package(hwy REQUIRED)
find_package(TBB REQUIRED)

add_library(raster
  src/isa.cpp
  src/framebuffer.cpp
  src/draw.cpp
  src/vertex.cpp
  src/clip.cpp
  src/setup.cpp
  src/affine.cpp
  src/bin.cpp
  src/kernels.cpp # rasterize-inl.h, depth-inl.h, shade-inl.h per SIMD target
  src/resolve.cpp
  src/pipeline.cpp
  src/reference.cpp) # the readable reference for coverage (raster/reference.h)
target_include_directories(raster PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include> PRIVATE src)
target_link_libraries(raster
  PUBLIC glm::glm
  PRIVATE $<BUILD_INTERFACE:rtb_options> hwy::hwy TBB::tbb)
# The targets: HWY_SCALAR as the portable baseline on every compiler (instead of
# EMU128), SSE4, AVX2, AVX-512; SSSE3 adds nothing over SSE4 here.
set_source_files_properties(src/kernels.cpp PROPERTIES
  COMPILE_DEFINITIONS "HWY_BROKEN_EMU128=1;HWY_DISABLED_TARGETS=HWY_SSSE3")
# Results depend on it (docs/conventions.md, "Floating point"): code built against the
# library's headers gets it too.
target_compile_options(raster PUBLIC -ffp-contract=off)
set_target_properties(raster PROPERTIES EXPORT_NAME raster)
add_library(rtb::raster ALIAS raster)
