# The libFuzzer targets (clang only: the "fuzz" preset). Every library they reach is built
# with coverage, ASan and UBSan (RTB_FUZZ in the top CMakeLists); tests/fuzz/run.sh builds
# and runs them. Each target's header says what it holds for every input.
set(RTB_FUZZERS mesh site scene matrix raster volume template)
foreach(name IN LISTS RTB_FUZZERS)
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name}_fuzzer PRIVATE projection scene raster rtb_options)
  target_include_directories(${name}_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  set_target_properties(${name}_fuzzer PROPERTIES RTB_TEST_CODE ON)
endforeach()
# explainJson, without the rest of the rtb commands (and so without the oracles).
target_sources(site_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/tools/rtb/explain.cpp)
target_include_directories(site_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(site_fuzzer PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
list(TRANSFORM RTB_FUZZERS APPEND _fuzzer)
add_custom_target(fuzzers DEPENDS ${RTB_FUZZERS})
