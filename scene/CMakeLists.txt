# scene: meshes (strict readers of our own), images (OpenImageIO), the CT scan of the
# mummy (volumes through Teem's nrrd, iso-surfaces by OpenVDB, decimation by OpenMesh),
# the layered phantom, peeling, turntable, the virtual projector, level of detail, texture
# re-projection and calibration, the digitiser template and the interpretation of strokes.
# OpenImageIO through pkg-config: Debian's CMake package config for it refers to files
# of other packages (the command-line tools, OpenCV's headers).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET GLOBAL OpenImageIO)

# The template shipped with the project, built in (scene::defaultTemplate).
set(RTB_DEFAULT_TEMPLATE ${PROJECT_SOURCE_DIR}/templates/gustavianum.toml)
file(READ ${RTB_DEFAULT_TEMPLATE} RTB_DEFAULT_TEMPLATE_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RTB_DEFAULT_TEMPLATE})
configure_file(src/default_template.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_template.cpp @ONLY)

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
  src/calibration.cpp
  src/interaction.cpp
  src/particles.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_template.cpp)
target_include_directories(scene PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(scene
  PUBLIC projection raster glm::glm
  PRIVATE $<BUILD_INTERFACE:rtb_options> fmt::fmt PkgConfig::OpenImageIO TBB::tbb rtb_deps::openvdb
          rtb_deps::teem ZLIB::ZLIB OpenMeshCore OpenMeshTools meshoptimizer::meshoptimizer)
# Results depend on it (docs/conventions.md, "Floating point"): code built against the
# library's headers gets it too.
target_compile_options(scene PUBLIC -ffp-contract=off)
set_target_properties(scene PROPERTIES EXPORT_NAME scene)
add_library(rtb::scene ALIAS scene)
