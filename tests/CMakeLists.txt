# One Catch2 runner for the whole suite, its cases tagged by library
# ([projection], [tools], ...) and registered one by one with CTest.
find_package(Catch2 2 REQUIRED)
find_package(embree 3 REQUIRED) # scan_test: silhouettes and self-intersection, by Embree
include(Catch)

add_executable(rtb_tests
  main.cpp
  projection/viewing_test.cpp
  projection/kooima_test.cpp
  projection/projector_test.cpp
  projection/input_test.cpp
  projection/keystone_test.cpp
  projection/convention_test.cpp
  projection/site_test.cpp
  projection/landing_test.cpp
  raster/fill_test.cpp
  raster/clip_test.cpp
  raster/interpolation_test.cpp
  raster/isa_test.cpp
  raster/stages_test.cpp
  raster/blend_test.cpp
  scene/mesh_test.cpp
  scene/phantom_test.cpp
  scene/scan_test.cpp
  scene/lod_test.cpp
  scene/interaction_test.cpp
  scene/particles_test.cpp
  scene/scene_file_test.cpp
  scene/virtual_projector_test.cpp
  reference/crosscheck_test.cpp
  installation/live_test.cpp
  bench/harness_test.cpp
  tools/bench_cli_test.cpp
  tools/crosscheck_cli_test.cpp
  tools/keystone_cli_test.cpp
  tools/explain_test.cpp
  tools/hostile_test.cpp
  tools/render_test.cpp
  tools/lod_cli_test.cpp
  tools/template_cli_test.cpp
  tools/figure_test.cpp
  tools/exercises_test.cpp
  tools/installation_cli_test.cpp)
target_include_directories(rtb_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtb_tests PRIVATE projection raster scene reference installation rtb_commands rtb_options
                                        Catch2::Catch2 nlohmann_json::nlohmann_json fmt::fmt
                                        PkgConfig::OpenImageIO TBB::tbb embree OpenMeshCore)
target_compile_definitions(rtb_tests PRIVATE
  RTB_EXECUTABLE="$<TARGET_FILE:rtb>"
  RTB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(rtb_tests PROPERTIES RTB_TEST_CODE ON)
add_dependencies(rtb_tests rtb)
# -w NoTests: a CTest entry whose name matches no test case (a name with a ";" is split
# by CMake) fails instead of passing with nothing run.
# RTB_CACHE_DIR: the tests share one phantom cache, by default one for every build of
# this source tree (build/phantom-cache), so that the sanitizer build's tests draw the
# phantoms the release build's tests made (building them under ASan takes minutes each:
# OpenMesh's decimation). Tests that build the phantom from scratch bypass it.
set(RTB_TEST_CACHE_DIR "${PROJECT_SOURCE_DIR}/build/phantom-cache" CACHE PATH
    "The phantom cache the tests share")
catch_discover_tests(rtb_tests EXTRA_ARGS -w NoTests
                     PROPERTIES ENVIRONMENT "RTB_CACHE_DIR=${RTB_TEST_CACHE_DIR}")
# Under the sanitizers, the from-scratch build runs on a coarser scan (docs/scene.md).
if(RTB_SANITIZE)
  target_compile_definitions(rtb_tests PRIVATE RTB_SANITIZED=1)
endif()

# The installed package, as another project uses it.
set(RTB_CONSUMER_FLAGS "")
if(RTB_SANITIZE)
  set(RTB_CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME "package: a project of its own builds against the installed rtb package"
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package -DCXX=${CMAKE_CXX_COMPILER}
                 -DFLAGS=${RTB_CONSUMER_FLAGS} -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run.cmake)

# A benchmark study across a Slurm cluster, on a real single-node Slurm this test starts and
# stops (bench/slurm/). It tests the scripts and the cluster's path, not the program's memory,
# so it runs in the release build alone.
if(NOT RTB_SANITIZE)
  add_test(NAME "bench: a study as a Slurm job array on a real single-node cluster, merged into the rows of the shards"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench/slurm_study_test.sh $<TARGET_FILE:rtb>
                   ${PROJECT_SOURCE_DIR})
endif()

# What a gather costs against lane-by-lane reads (bench/gather_bench.cpp): its output and its
# refusal of a bad count; the times themselves are the benchmark's, not a test's.
add_test(NAME "bench: gather_bench times gathers against lane-by-lane reads and refuses a bad count"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench/gather_bench_test.sh
                 $<TARGET_FILE:gather_bench>)

# The template window's own event path: the real X pointer under Xvfb (xdotool).
add_test(NAME "installation: the X pointer strikes along a line and points into the gallery in the template window (xdotool under Xvfb)"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/installation/x11_pointer_test.sh $<TARGET_FILE:rtb>)
set_tests_properties("installation: the X pointer strikes along a line and points into the gallery in the template window (xdotool under Xvfb)"
                     PROPERTIES ENVIRONMENT
                     "RTB_CACHE_DIR=${RTB_TEST_CACHE_DIR};LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/installation/lsan.supp:print_suppressions=0")
