// rtb render: one frame of a mesh in a site, written as images and a report.
#pragma once

#include <string>

#include <raster/isa.h>
#include <scene/frame.h>

namespace rtb {

// The frame options render and crosscheck share.
struct FrameRequest {
  std::string site;          // empty: the scene's, else the built-in default site
  std::string mesh;          // a mesh file, drawn alone
  std::string scene;         // a scene file; with neither, the built-in default scene (the phantom,
                             // linen half peeled)
  int width = 0, height = 0; // 0: the projector's resolution, else 1024 x 768
  raster::Isa isa = raster::bestIsa();
  int threads = 0;
  uint64_t phantomTriangles = 0; // 0: the scene's budget
  // Adaptive detail (docs/adaptive.md): the linen's level (0: the scene's lod_triangles),
  // or the frame rate to choose it for at start-up (0: the scene's target_fps).
  uint64_t lodTriangles = 0;
  double targetFps = 0.0;
};

struct RenderRequest {
  FrameRequest frame;
  std::string outDir = "out";
  // Also each eye of the stereo pair (projection::stereoEyes): color_left.png and
  // color_right.png, through the same projector's keystone.
  bool stereo = false;
};

struct RenderResult {
  std::string outDir;
  std::string summary; // one line for the terminal
};

// The frame that the inputs describe: the scene file, else the mesh file alone, else the
// built-in default scene; the site given, else the scene's, else the built-in default.
// The linen at the level asked for, or at the level chosen for the target frame rate
// (timed with the request's ISA and threads; frame.lod holds what was tried). Throws
// projection::InputError for bad input.
scene::FrameSpec describeInputs(const FrameRequest& request);

// Renders and writes color.png, depth.exr, prim.exr and frame.json into outDir (with
// stereo, also color_left.png and color_right.png).
// Throws projection::InputError for bad input (then nothing is written).
RenderResult runRender(const RenderRequest& request);

} // namespace rtb
