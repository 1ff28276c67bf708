# figures: vector pictures drawn with cairo (PDF, SVG, PNG): the printable template sheet
# of `rtb template` and the figures of the set-up of `rtb figure`. Draws nothing with the
# rasteriser (docs/ARCHITECTURE: figures -> projection, scene).
find_package(PkgConfig REQUIRED)
pkg_check_modules(Cairo REQUIRED IMPORTED_TARGET GLOBAL cairo)
pkg_check_modules(Fontconfig REQUIRED IMPORTED_TARGET fontconfig)
add_library(figures
  src/canvas.cpp
  src/template_sheet.cpp
  src/setup_figures.cpp)
target_include_directories(figures PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(figures
  PUBLIC projection scene glm::glm
  PRIVATE $<BUILD_INTERFACE:rtb_options> fmt::fmt PkgConfig::Cairo PkgConfig::Fontconfig)
