# reference: the oracles every frame of the rasteriser is cross-checked against (Embree ray
# casts, OpenGL through EGL) and the frame comparison (docs/crosscheck.md).
find_package(embree 3 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(TBB REQUIRED)

add_library(reference
  src/image.cpp
  src/coverage.cpp
  src/compare.cpp
  src/embree.cpp
  src/gl.cpp)
target_include_directories(reference PUBLIC include)
target_link_libraries(reference
  PUBLIC scene raster projection glm::glm
  PRIVATE rtb_options fmt::fmt embree TBB::tbb OpenGL::OpenGL OpenGL::EGL)
