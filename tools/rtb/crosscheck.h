// rtb crosscheck: one frame rendered by our rasteriser and by the oracles (Embree, OpenGL),
// compared by the rules of docs/crosscheck.md.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <rtb/render.h>

#include <raster/isa.h>
#include <reference/compare.h>
#include <reference/gl.h>
#include <scene/frame.h>

namespace rtb {

struct CrosscheckRequest {
  FrameRequest frame; // as for rtb render; isa and threads are our rasteriser's
  std::string outDir = "out/crosscheck";
  bool embree = true, gl = true;
  reference::GlDriver glDriver = reference::GlDriver::Llvmpipe;
};

struct OracleResult {
  std::string name; // "embree" or "gl"
  int snapping = 1; // renderers of the pair that snap to the sub-pixel grid (GL: 2)
  reference::Comparison comparison;
  reference::Image image;
};

struct CrosscheckResult {
  reference::Coverage coverage;
  reference::Image ours;
  std::vector<OracleResult> oracles;
  bool ok = false;
  nlohmann::ordered_json report; // what crosscheck.json holds
  std::string summary;           // lines for the terminal
};

// Renders the frame with ours and the requested oracles and compares them (no files).
// Throws std::runtime_error when an oracle cannot run (no EGL device, ...).
CrosscheckResult crosscheck(const scene::FrameSpec& frame, const CrosscheckRequest& request);

// The same from the request's inputs, writing into outDir: ours.png, <oracle>.png,
// diff_<oracle>.png and crosscheck.json. Throws projection::InputError for bad input (then
// nothing is written).
CrosscheckResult runCrosscheck(const CrosscheckRequest& request);

} // namespace rtb
