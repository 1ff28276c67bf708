cmake_minimum_required(VERSION 3.25)
project(rtb VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Software rasteriser research testbed")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RTB_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(RTB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RTB_BUILD_TESTS "Build the Catch2 test suite" ON)
option(RTB_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; the fuzz preset)" OFF)

# Every target of the project gets the same warnings and floating-point rules.
# -ffp-contract=off: no silent fused multiply-add, so that results do not
# depend on the compiler's choice of instructions (see docs/conventions.md).
add_library(rtb_options INTERFACE)
target_compile_options(rtb_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -ffp-contract=off)
# Implicit narrowing is an error in the libraries and tools; test data mixes int, float
# and double freely, so targets with the property RTB_TEST_CODE skip -Wconversion.
target_compile_options(rtb_options INTERFACE
  $<$<NOT:$<BOOL:$<TARGET_PROPERTY:RTB_TEST_CODE>>>:-Wconversion -Wno-sign-conversion>)
if(RTB_WERROR)
  target_compile_options(rtb_options INTERFACE -Werror)
endif()
if(RTB_SANITIZE)
  # Global, so that every object and the final links agree.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(RTB_FUZZ)
  # Coverage for libFuzzer in every object; the fuzz targets link the fuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(ZLIB REQUIRED)
include(cmake/rtbDeps.cmake)

add_subdirectory(projection)
add_subdirectory(raster)
add_subdirectory(scene)
add_subdirectory(reference)
add_subdirectory(figures)
add_subdirectory(installation)
add_subdirectory(tools)
add_subdirectory(bench)

# The libraries as a CMake package: find_package(rtb) gives rtb::projection, rtb::raster
# and rtb::scene (cmake/rtbConfig.cmake.in; tests/package builds a consumer against it).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS projection raster scene EXPORT rtbTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(lib projection raster scene)
  install(DIRECTORY ${lib}/include/${lib} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
set(RTB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rtb)
install(EXPORT rtbTargets NAMESPACE rtb:: DESTINATION ${RTB_CMAKE_DIR})
configure_package_config_file(cmake/rtbConfig.cmake.in ${PROJECT_BINARY_DIR}/rtbConfig.cmake
                              INSTALL_DESTINATION ${RTB_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rtbConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rtbConfig.cmake ${PROJECT_BINARY_DIR}/rtbConfigVersion.cmake
              cmake/rtbDeps.cmake
        DESTINATION ${RTB_CMAKE_DIR})

if(RTB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RTB_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
