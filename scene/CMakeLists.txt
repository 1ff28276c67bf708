# scene: meshes (strict readers of our own; OpenMesh for mesh processing), images (OpenImageIO), and (to come) the layered phantom,
# peeling, turntable, level of detail, texture re-projection and interaction.
find_package(OpenMesh REQUIRED)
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
  src/virtual_projector.cpp)
target_include_directories(scene PUBLIC include)
target_link_libraries(scene
  PUBLIC projection raster glm::glm
  PRIVATE rtb_options fmt::fmt OpenMeshCore PkgConfig::OpenImageIO)
