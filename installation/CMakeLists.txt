# installation: the live loop (docs/installation.md) — SDL2 windows (projector, template),
# events and scripts, the overlay; draws every frame with raster/, everything it interprets
# comes from scene/. Only tools/rtb depends on it (docs/ARCHITECTURE: installation -> scene,
# raster, projection, figures).
find_package(PkgConfig REQUIRED)
pkg_check_modules(SDL2 REQUIRED IMPORTED_TARGET sdl2)
add_library(installation
  src/script.cpp
  src/live.cpp
  src/app.cpp
  src/tracker.cpp)
target_include_directories(installation PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(installation
  PUBLIC projection raster scene figures glm::glm
  PRIVATE $<BUILD_INTERFACE:rtb_options> fmt::fmt nlohmann_json::nlohmann_json PkgConfig::Cairo
          PkgConfig::SDL2)
