// Uses each exported library once: the default site (projection), a sphere placed on its
// window (scene), drawn through the site's matrices (raster). Prints what it drew.
#include <cstdio>

#include <projection/site.h>
#include <raster/pipeline.h>
#include <scene/mesh.h>

int main() {
  const projection::SiteProjection sp = projection::projectSite(projection::defaultSite());
  const scene::Mesh sphere = scene::icosphere(2);
  raster::DrawCall d;
  d.positions = sphere.positions;
  d.indices = sphere.indices;
  d.clipFromObject = sp.clipFromWorld * scene::placeOnWindow(sphere, sp.viewing);
  raster::Framebuffer fb(256, 192);
  raster::Rasterizer r({.threads = 1});
  const raster::FrameStats s = r.draw(fb, std::span(&d, 1), raster::ClearValues{});
  std::printf("consumer: %llu triangles, %llu fragments\n",
              static_cast<unsigned long long>(s.submitted),
              static_cast<unsigned long long>(s.pixelsShaded));
  return s.pixelsShaded > 0 ? 0 : 1;
}
