# projection: the viewing metaphor, frustum, keystone, projector model and site files.
set(RTB_DEFAULT_SITE ${PROJECT_SOURCE_DIR}/sites/gustavianum.toml)
file(READ ${RTB_DEFAULT_SITE} RTB_DEFAULT_SITE_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RTB_DEFAULT_SITE})
configure_file(src/default_site.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_site.cpp @ONLY)

add_library(projection
  src/viewing.cpp
  src/projector.cpp
  src/keystone.cpp
  src/convention.cpp
  src/landing.cpp
  src/site.cpp
  src/input.cpp
  src/matrix_file.cpp
  src/toml_fields.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_site.cpp)
target_include_directories(projection PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(projection
  PUBLIC glm::glm tomlplusplus::tomlplusplus
  PRIVATE $<BUILD_INTERFACE:rtb_options> fmt::fmt nlohmann_json::nlohmann_json)
# Results depend on it (docs/conventions.md, "Floating point"): code built against the
# library's headers gets it too.
target_compile_options(projection PUBLIC -ffp-contract=off)
set_target_properties(projection PROPERTIES EXPORT_NAME projection)
add_library(rtb::projection ALIAS projection)
