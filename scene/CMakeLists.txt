# scene: meshes (strict readers of our own), images (OpenImageIO), the CT scan of the
# mummy (volumes through Teem's nrrd, iso-surfaces by OpenVDB, decimation by OpenMesh),
# the layered phantom, peeling, turntable, the virtual projector; (to come) level of detail, texture
# re-projection and interaction.
# OpenImageIO through pkg-config: Debian's CMake package config for it refers to files
# of other packages (the command-line tools, OpenCV's headers).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET GLOBAL OpenImageIO)

add_library(scene
  src/mesh.cpp
  src/mesh_text.cpp
  src/mesh_ply.cpp
  src/mesh_stl.cpp
  src/phantom.cpp
  src/scene_file.cpp
  src/instance.cpp
  src/frame.cpp
  src/image_io.cpp
  src/virtual_projector.cpp
  src/heatmap.cpp
  src/scan.cpp
  src/volume_io.cpp
  src/surfaces.cpp
  src/photographs.cpp
  src/lod.cpp
  src/calibration.cpp)
target_include_directories(scene PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(scene
  PUBLIC projection raster glm::glm
  PRIVATE $<BUILD_INTERFACE:rtb_options> fmt::fmt PkgConfig::OpenImageIO TBB::tbb rtb_deps::openvdb
          rtb_deps::teem OpenMeshCore OpenMeshTools)
# Results depend on it (docs/conventions.md, "Floating point"): code built against the
# library's headers gets it too.
target_compile_options(scene PUBLIC -ffp-contract=off)
set_target_properties(scene PROPERTIES EXPORT_NAME scene)
add_library(rtb::scene ALIAS scene)
