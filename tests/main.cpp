// The test runner. The determinism tests draw with more threads than this machine may
// have cores; TBB runs that many only when allowed, and a Rasterizer leaves process-wide
// settings to its caller (raster/pipeline.h): the runner allows 8. Tests that draw figures
// in the process (cairo, fontconfig) leave those libraries' caches behind, released last,
// as rtb does, so that the leak checker sees only leaks.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <figures/canvas.h>
#include <tbb/global_control.h>

int main(int argc, char** argv) {
  int result = 0;
  {
    const tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, 8);
    result = Catch::Session().run(argc, argv);
  }
  figures::releaseStaticData();
  return result;
}
