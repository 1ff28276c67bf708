// The test runner. The determinism tests draw with more threads than this machine may
// have cores; TBB runs that many only when allowed, and a Rasterizer leaves process-wide
// settings to its caller (raster/pipeline.h): the runner allows 8.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <tbb/global_control.h>

int main(int argc, char** argv) {
  const tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, 8);
  return Catch::Session().run(argc, argv);
}
