// The ray-casting oracle: Embree 3 (robust scene), one ray per pixel centre.
//
// Each ray is unprojected in double through the inverse of keystone * frustum * T, which
// the oracle composes itself from the projection library's values, so it works for every
// keystone mode; the ray runs from the near plane (NDC z = -1) to the far plane (z = +1).
// User clip planes are honoured exactly by an intersection filter that rejects hits on
// the clipped side, so that a clipped layer reveals what is behind it. The hit is then
// recomputed in double: its window depth through the same matrix, and the colour from
// the frame's shading evaluated there.
#pragma once

#include <memory>

#include <reference/image.h>
#include <scene/frame.h>

namespace reference {

// Embree's version string ("3.13.5").
std::string embreeVersion();

// The frame's scene built once (the BVH: what the benchmark times as the build), to be
// traced many times. `threads` 0: all hardware threads. The frame must outlive it.
class EmbreeCaster {
public:
  explicit EmbreeCaster(const scene::FrameSpec& frame, int threads = 0);
  ~EmbreeCaster();
  EmbreeCaster(const EmbreeCaster&) = delete;
  EmbreeCaster& operator=(const EmbreeCaster&) = delete;
  Image render() const; // one ray per pixel centre

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Renders the frame. Throws std::runtime_error when Embree fails.
Image renderEmbree(const scene::FrameSpec& frame);

} // namespace reference
