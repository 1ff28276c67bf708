// The OpenGL oracle: Mesa through EGL without a display (llvmpipe by default, softpipe
// on request), set up exactly as the paper's code:
//
//   glMatrixMode(GL_PROJECTION); glLoadIdentity(); glMultMatrixd(K);
//   glFrustum(l, r, b, t, near, far);
//   glMatrixMode(GL_MODELVIEW); glLoadIdentity(); glMultMatrixd(T); glMultMatrixd(model);
//   glClipPlane(GL_CLIP_PLANE0 + k, plane);   // in the object's frame, under its modelview
//
// with every value from the projection library and the scene. Vertex buffers, the depth
// test, and the frame's shading in a small GLSL program that reads the fixed-function
// matrices and clip planes (gl_ModelViewProjectionMatrix, gl_ClipVertex). Colour and depth
// (a float32 depth buffer) are read back; a second pass writes primitive ids as colours.
#pragma once

#include <memory>
#include <string>

#include <reference/image.h>
#include <scene/frame.h>

namespace reference {

enum class GlDriver { Llvmpipe, Softpipe };
std::string_view toString(GlDriver d);

struct GlInfo {
  std::string renderer, version; // GL_RENDERER, GL_VERSION
};

// The driver's GL_RENDERER and GL_VERSION (creating the context if needed).
GlInfo glInfo(GlDriver driver = GlDriver::Llvmpipe);

// The frame set up once in GL (vertex buffers, texture, framebuffer, matrices), to be
// drawn many times: what the benchmark times. The frame must outlive the renderer.
class GlRenderer {
public:
  GlRenderer(const scene::FrameSpec& frame, GlDriver driver = GlDriver::Llvmpipe);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  std::string renderer() const;      // GL_RENDERER, GL_VERSION
  void draw();                       // clear, draw every item, glFinish
  void readColorDepth(Image& image); // colour and depth of the last draw
  Image readBack(); // colour, depth, then the ids (a second pass, left in the framebuffer)

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Renders the frame. Throws std::runtime_error with a clear message when no EGL device or
// context can be created, or the GL reports an error; never skips. llvmpipe and softpipe
// can both be used in one process (two EGL displays).
Image renderGl(const scene::FrameSpec& frame, GlDriver driver = GlDriver::Llvmpipe);

} // namespace reference
