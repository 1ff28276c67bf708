#include <fmt/format.h>

#include <reference/image.h>

namespace reference {

Image::Image(int w, int h)
    : width(w), height(h), color(static_cast<size_t>(w) * h, raster::packRgba8(0, 0, 0, 255)),
      depth(static_cast<size_t>(w) * h, 1.0f),
      prim(static_cast<size_t>(w) * h, raster::kNoPrimitive) {}

std::vector<uint8_t> Image::rgbaTopDown() const {
  std::vector<uint8_t> out(color.size() * 4);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const uint32_t c = color[index(x, y)];
      uint8_t* o = &out[(static_cast<size_t>(height - 1 - y) * width + x) * 4];
      for (int k = 0; k < 4; ++k)
        o[k] = static_cast<uint8_t>(c >> (8 * k));
    }
  return out;
}

Image renderOurs(const scene::FrameSpec& frame, const raster::RasterOptions& options,
                 raster::FrameStats* stats) {
  const std::vector<raster::DrawCall> draws = scene::drawCalls(frame);
  return renderOurs(frame, draws, options, stats);
}

Image renderOurs(const scene::FrameSpec& frame, std::span<const raster::DrawCall> draws,
                 const raster::RasterOptions& options, raster::FrameStats* stats) {
  raster::Framebuffer fb(frame.width, frame.height);
  raster::Rasterizer rasterizer(options);
  const raster::FrameStats s =
      rasterizer.draw(fb, draws, raster::ClearValues{raster::packRgba8(0, 0, 0, 255), 1.0f});
  if (stats)
    *stats = s;
  Image img(frame.width, frame.height);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const size_t i = img.index(x, y);
      img.color[i] = fb.color(x, y);
      img.depth[i] = fb.depth(x, y);
      img.prim[i] = fb.primitive(x, y);
    }
  img.renderer = fmt::format("ours ({}, {} threads)", raster::toString(s.isa), s.threads);
  return img;
}

} // namespace reference
