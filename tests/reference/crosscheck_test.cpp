// The cross-checks (docs/crosscheck.md): ours against the Embree ray caster and OpenGL
// over a matrix of scenes, eyes, keystone modes and clip planes; the rules can fail.
#include <algorithm>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>
#include <rtb/crosscheck.h>

#include <projection/site.h>
#include <reference/compare.h>
#include <reference/embree.h>
#include <reference/gl.h>
#include <scene/frame.h>
#include <scene/heatmap.h>
#include <scene/scene_file.h>

namespace fs = std::filesystem;
using namespace reference;

namespace {

enum class View { OnAxis, Oblique, Grazing };

const char* name(View v) {
  return v == View::OnAxis ? "on-axis" : v == View::Oblique ? "oblique" : "grazing";
}

// The default site with another eye and keystone mode (the window stays).
projection::Site siteFor(View view, projection::KeystoneMode mode) {
  projection::Site s = projection::defaultSite();
  const glm::dvec3 c = s.viewing.window.centre;
  if (view == View::OnAxis)
    s.viewing.eye = c + glm::dvec3(0.0, 0.0, 2.5); // above the table centre
  else if (view == View::Grazing)
    s.viewing.eye = c + glm::dvec3(0.25, -3.8, 0.45); // low, along the table, ~7 degrees up
  // Oblique: the default gallery eye.
  s.keystone = mode;
  return s;
}

// n user planes per mesh item, in the object's frame, around the centre of its bounds:
// normals on a spiral, each plane a quarter of the radius from the centre, so that the
// kept part is a polytope cut out of the object.
void addPlanes(scene::FrameSpec& f, int n) {
  for (scene::FrameItem& it : f.items) {
    if (it.background || n == 0)
      continue;
    glm::dvec3 lo(1e30), hi(-1e30);
    for (const glm::vec3& p : it.mesh->positions) {
      lo = glm::min(lo, glm::dvec3(p));
      hi = glm::max(hi, glm::dvec3(p));
    }
    const glm::dvec3 c = 0.5 * (lo + hi);
    const double r = 0.5 * glm::length(hi - lo);
    for (int k = 0; k < n && it.planes.size() < raster::kMaxClipPlanes; ++k) {
      const double z = 1.0 - (2.0 * k + 1.0) / n * 0.9, a = 2.399963 * k; // golden angle
      const glm::dvec3 nrm(std::sqrt(1 - z * z) * std::cos(a), std::sqrt(1 - z * z) * std::sin(a),
                           z);
      it.planes.emplace_back(nrm, -glm::dot(nrm, c) + 0.25 * r);
    }
  }
}

// Renders with ours and both oracles and checks every rule, reporting the counts.
void checkFrame(const scene::FrameSpec& f, const std::string& label) {
  const Coverage cov = classify(f);
  const Image ours = renderOurs(f);
  const Image oracles[2] = {renderEmbree(f), renderGl(f)};
  for (int k = 0; k < 2; ++k) {
    const Comparison c = compare(f, cov, ours, oracles[k], k == 0 ? 1 : 2);
    INFO(label << " vs " << c.oracle << ": FULL " << c.full << " NONE " << c.none << " PARTIAL "
               << c.partial << "; FULL/NONE mismatches " << c.fullMismatches << "/"
               << c.noneMismatches << "; depth over bound " << c.depthOverBound << " (max "
               << c.maxDepthError << ", bound " << c.boundAtMax << "); colour >1 " << c.colorOver1
               << "/" << c.colorCompared << " >2 " << c.colorOver2 << "; textured >8 "
               << c.texturedOver8 << "/" << c.texturedCompared);
    CHECK(c.fullMismatches == 0);
    CHECK(c.noneMismatches == 0);
    CHECK(c.depthOk());
    CHECK(c.colorOk());
    CHECK(c.texturedOk());
    // Something is drawn and compared: a frame of background alone proves nothing.
    CHECK(c.full > 1000);
  }
}

fs::path cachedMesh(const char* file) {
  return fs::path(RTB_SOURCE_DIR) / ".cache" / "meshes" / file;
}

// The matrix for one scene: three eyes, three keystone modes, 0/1/2/6 added planes. Under the
// sanitizers (ten times slower) each eye and mode is drawn with one of the plane counts, in
// turn, so that every eye, mode and count is still drawn: 9 frames of the 36.
void runMatrix(const scene::Scene& sc, const std::string& sceneName) {
  constexpr int kWidth = 512, kHeight = 384;
#ifdef RTB_SANITIZED
  constexpr bool kWhole = false;
#else
  constexpr bool kWhole = true;
#endif
  const scene::FrameSpec base = scene::describeFrame(
      sc, siteFor(View::Oblique, projection::KeystoneMode::Exact), kWidth, kHeight);
  constexpr int kPlaneCounts[] = {0, 1, 2, 6};
  int pair = 0; // the eye and mode's place in the matrix
  for (View view : {View::OnAxis, View::Oblique, View::Grazing})
    for (projection::KeystoneMode mode :
         {projection::KeystoneMode::None, projection::KeystoneMode::Paper,
          projection::KeystoneMode::Exact}) {
      for (int k = 0; k < 4; ++k) {
        if (!kWhole && k != pair % 4)
          continue;
        const int planes = kPlaneCounts[k];
        scene::FrameSpec f = scene::withSite(base, siteFor(view, mode));
        addPlanes(f, planes);
        checkFrame(f, fmt::format("{}, {} eye, keystone {}, +{} planes", sceneName, name(view),
                                  projection::toString(mode), planes));
      }
      ++pair;
    }
}

scene::Scene wholePhantom() {
  scene::Scene sc = scene::defaultScene();
  for (scene::SceneMesh& m : sc.meshes)
    m.peel = 0.0;
  return sc;
}

} // namespace

TEST_CASE("cross-check matrix: the whole phantom", "[reference][matrix]") {
  runMatrix(wholePhantom(), "phantom");
}

TEST_CASE("cross-check matrix: the peeled phantom (the default scene)", "[reference][matrix]") {
  runMatrix(scene::defaultScene(), "peeled phantom");
}

TEST_CASE("cross-check matrix: real meshes from libcgal-demo", "[reference][matrix]") {
  for (const char* file : {"bunny00.off", "head.off", "femur.off"}) {
    const fs::path p = cachedMesh(file);
    REQUIRE(fs::exists(p)); // scripts/fetch-meshes.sh (run by test.sh) puts them there
    runMatrix(scene::meshScene(p.string()), file);
  }
}

namespace {

// Ours with altered draw calls against the oracles' unaltered frame.
Comparison alteredOurs(const scene::FrameSpec& f, const Coverage& cov, const Image& oracle,
                       int snapping,
                       const std::function<void(std::vector<raster::DrawCall>&)>& alter) {
  std::vector<raster::DrawCall> draws = scene::drawCalls(f);
  alter(draws);
  return compare(f, cov, renderOurs(f, draws), oracle, snapping);
}

} // namespace

TEST_CASE("independence: a wrong matrix or clip plane in ours makes the cross-check fail",
          "[reference]") {
  const scene::FrameSpec f =
      scene::describeFrame(scene::defaultScene(), projection::defaultSite(), 512, 384);
  const Coverage cov = classify(f);
  const Image embree = renderEmbree(f), gl = renderGl(f);
  const auto none = [](std::vector<raster::DrawCall>&) {};
  REQUIRE(alteredOurs(f, cov, embree, 1, none).ok());
  REQUIRE(alteredOurs(f, cov, gl, 2, none).ok());

  SECTION("the matrix shifted by a quarter of a pixel") {
    glm::dmat4 shift(1.0);
    shift[3][0] = 0.5 / f.width; // x' = x + (2 * 0.25 / W) w
    for (const Image* oracle : {&embree, &gl}) {
      const Comparison c = alteredOurs(f, cov, *oracle, oracle == &gl ? 2 : 1, [&](auto& draws) {
        for (raster::DrawCall& d : draws)
          d.clipFromObject = shift * d.clipFromObject;
      });
      INFO(c.oracle);
      CHECK(c.fullMismatches > 0);
      CHECK_FALSE(c.ok());
    }
  }
  SECTION("the printed keystone instead of the site's") {
    const glm::dmat4 printed =
        projection::paperPrintedMatrix(f.site.keystone.paper->D, f.site.keystone.paper->alpha);
    const Comparison c = alteredOurs(f, cov, embree, 1, [&](auto& draws) {
      for (raster::DrawCall& d : draws)
        d.clipFromObject = printed * glm::inverse(f.site.keystone.matrix) * d.clipFromObject;
    });
    CHECK(c.fullMismatches + c.noneMismatches > 1000);
  }
  SECTION("the linen's peel plane moved by a millimetre") {
    const Comparison c = alteredOurs(f, cov, gl, 2, [&](auto& draws) {
      for (raster::DrawCall& d : draws)
        if (d.clipPlaneMask & 1u)
          d.clipPlanes[0].w += 0.001 * glm::length(glm::dvec3(d.clipPlanes[0]));
    });
    CHECK(c.fullMismatches > 0);
  }
  SECTION("the clip planes given in the object's frame instead of under its modelview") {
    std::vector<raster::DrawCall> draws = scene::drawCalls(f);
    const Comparison c = alteredOurs(f, cov, embree, 1, [&](auto& ds) {
      for (size_t i = 0; i < ds.size(); ++i)
        for (size_t k = 0; k < f.items[i].planes.size(); ++k)
          ds[i].clipPlanes[k] = f.items[i].planes[k];
    });
    CHECK(c.fullMismatches > 0);
  }
}

TEST_CASE("the keystone matrix identity renders as no keystone in the ray caster", "[reference]") {
  projection::Site none = projection::defaultSite();
  none.keystone = projection::KeystoneMode::None;
  const scene::FrameSpec a = scene::describeFrame(scene::defaultScene(), none, 320, 240);
  scene::FrameSpec b = scene::withSite(a, projection::defaultSite());
  b.site.keystone.matrix = glm::dmat4(1.0); // the site's keystone replaced by identity
  b.site.clipFromWorld = a.site.clipFromWorld;
  const Image ia = renderEmbree(a), ib = renderEmbree(b);
  CHECK(ia.prim == ib.prim);
  CHECK(ia.depth == ib.depth);
  CHECK(ia.color == ib.color);
}

TEST_CASE("the GL oracle runs llvmpipe and softpipe side by side in one process", "[reference]") {
  const scene::FrameSpec f =
      scene::describeFrame(scene::defaultScene(), projection::defaultSite(), 192, 144);
  const Coverage cov = classify(f);
  const Image ours = renderOurs(f);
  const Comparison lp = compare(f, cov, ours, renderGl(f, GlDriver::Llvmpipe), 2);
  const Comparison sp = compare(f, cov, ours, renderGl(f, GlDriver::Softpipe), 2);
  const Comparison lp2 = compare(f, cov, ours, renderGl(f, GlDriver::Llvmpipe), 2);
  CHECK_THAT(glInfo(GlDriver::Llvmpipe).renderer, Catch::Contains("llvmpipe"));
  CHECK_THAT(glInfo(GlDriver::Softpipe).renderer, Catch::Contains("softpipe"));
  CHECK_THAT(glInfo(GlDriver::Llvmpipe).version, Catch::Contains("Compatibility Profile"));
  INFO(lp.oracle << " / " << sp.oracle);
  CHECK(lp.ok());
  CHECK(sp.ok());
  CHECK(lp2.ok());
  CHECK(sp.full > 1000);
}

TEST_CASE("the rules: each kind of disagreement is counted", "[reference]") {
  const scene::FrameSpec f =
      scene::describeFrame(scene::defaultScene(), projection::defaultSite(), 256, 192);
  const Coverage cov = classify(f);
  const Image ours = renderOurs(f);
  REQUIRE(compare(f, cov, ours, ours, 1).ok());
  // Find one FULL pixel of a Lambert item and one NONE pixel.
  size_t full = 0, none = 0;
  for (size_t i = 0; i < cov.cls.size(); ++i) {
    const scene::FrameItem* it = f.itemOf(cov.prim[i]);
    if (!full && cov.cls[i] == PixelClass::Full && it && it->shading == raster::Shading::Lambert)
      full = i;
    if (!none && cov.cls[i] == PixelClass::None)
      none = i;
  }
  REQUIRE(full);
  REQUIRE(none);
  Image other = ours;
  SECTION("a FULL pixel with another primitive") {
    other.prim[full] ^= 1u;
    CHECK(compare(f, cov, ours, other, 1).fullMismatches == 1);
  }
  SECTION("a NONE pixel drawn") {
    other.prim[none] = 7;
    CHECK(compare(f, cov, ours, other, 1).noneMismatches == 1);
  }
  SECTION("depth beyond its bound") {
    other.depth[full] += static_cast<float>(depthBound(cov.depthSlope[full], 1) * 1.5);
    const Comparison c = compare(f, cov, ours, other, 1);
    CHECK(c.depthOverBound == 1);
    CHECK_FALSE(c.ok());
  }
  SECTION("one pixel 3/255 off fails the colour rule") {
    other.color[full] += 3; // red channel
    const Comparison c = compare(f, cov, ours, other, 1);
    CHECK(c.colorOver2 == 1);
    CHECK_FALSE(c.colorOk());
  }
  SECTION("more than 1 % of pixels 2/255 off fails it too, fewer pass") {
    const size_t limit = static_cast<size_t>(0.01 * double(cov.width * cov.height));
    size_t changed = 0;
    for (size_t i = 0; i < cov.cls.size() && changed <= limit + 10; ++i)
      if (cov.cls[i] == PixelClass::None) {
        other.color[i] += 2;
        ++changed;
      }
    const Comparison c = compare(f, cov, ours, other, 1);
    CHECK(c.colorOver1 == changed);
    CHECK(c.colorOver2 == 0);
    CHECK_FALSE(c.colorOk());
  }
}

TEST_CASE("back-face culling: ours and GL cull alike, and a closed mesh looks the same culled",
          "[reference]") {
  auto culled = [](scene::FrameSpec f) {
    for (scene::FrameItem& it : f.items)
      it.cullBackFaces = !it.background;
    return f;
  };
  auto channelsApart = [](uint32_t p, uint32_t q) {
    int worst = 0;
    for (int k = 0; k < 32; k += 8)
      worst = std::max(worst, std::abs(int((p >> k) & 255) - int((q >> k) & 255)));
    return worst;
  };
  scene::Scene whole = scene::defaultScene();
  for (scene::SceneMesh& m : whole.meshes)
    m.peel = 0.0;
  // Cut open by two planes per object, the phantom shows its insides: culled, they go, in
  // ours and in GL alike.
  scene::FrameSpec open = scene::describeFrame(whole, projection::defaultSite(), 256, 192);
  addPlanes(open, 2);
  const scene::FrameSpec openCulled = culled(open);
  const Image ours = renderOurs(open), oursCulled = renderOurs(openCulled);
  const Image gl = renderGl(open), glCulled = renderGl(openCulled);
  size_t changedOurs = 0, changedGl = 0, apart = 0;
  for (size_t i = 0; i < ours.color.size(); ++i) {
    changedOurs += channelsApart(ours.color[i], oursCulled.color[i]) > 2;
    changedGl += channelsApart(gl.color[i], glCulled.color[i]) > 2;
    apart += channelsApart(oursCulled.color[i], glCulled.color[i]) > 2;
  }
  INFO(changedOurs << " pixels changed in ours, " << changedGl << " in GL, " << apart
                   << " apart culled");
  CHECK(changedOurs > ours.color.size() / 100);
  CHECK(changedGl > ours.color.size() / 100);
  CHECK(apart < changedOurs / 10); // the same faces culled: only edge pixels apart
  // The whole phantom is closed: culled, it draws fewer fragments and looks the same but
  // for the odd silhouette pixel where a back face was nearer by a rounding.
  const scene::FrameSpec closed = scene::describeFrame(whole, projection::defaultSite(), 256, 192);
  raster::FrameStats sa, sb;
  const Image c = renderOurs(closed, {}, &sa), d = renderOurs(culled(closed), {}, &sb);
  size_t differ = 0;
  for (size_t i = 0; i < c.color.size(); ++i)
    differ += c.color[i] != d.color[i];
  INFO(differ << " pixels differ");
  CHECK(differ <= c.color.size() / 1000);
  CHECK(sb.afterCull < sa.afterCull);
  CHECK(sb.pixelsShaded < sa.pixelsShaded);
}

TEST_CASE("image difference and the heat maps rtb keystone writes", "[reference][keystone]") {
  reference::Image a(4, 2), b(4, 2);
  for (size_t k = 0; k < a.color.size(); ++k) {
    a.color[k] = raster::packRgba8(100, 100, 100, 255);
    b.color[k] = raster::packRgba8(100, 100, k < 2 ? 130 : 110, 255); // blue +30 or +10
  }
  const reference::ImageDifference same = reference::difference(a, a);
  REQUIRE(same.mean == 0.0);
  REQUIRE(same.fraction == 0.0);
  const reference::ImageDifference d = reference::difference(a, b);
  REQUIRE(d.mean == Approx((2 * 30 + 6 * 10) / 24.0));
  REQUIRE(d.fraction == 2.0 / 8.0); // off by more than 24 in a channel
  REQUIRE(d.map.color[0] == raster::packRgba8(0, 0, 120, 255));
  // The ramp's ends; a constant field in one colour; white where a value is unbounded.
  uint8_t lo[4], hi[4];
  scene::rampColour(0.0, lo);
  scene::rampColour(1.0, hi);
  REQUIRE((lo[0] == 0 && lo[2] == 255));               // blue
  REQUIRE((hi[0] == 255 && hi[1] == 0 && hi[2] == 0)); // red
  const std::vector<double> field = {1.0, 2.0, std::numeric_limits<double>::infinity(), 2.0};
  const std::vector<uint8_t> map = scene::heatMap(field, 2, 2, 1.0, 2.0);
  REQUIRE(map.size() == 16);                                   // rows bottom-up out too
  REQUIRE(std::equal(map.begin(), map.begin() + 4, lo));       // (0, 0) = 1: blue
  REQUIRE(std::equal(map.begin() + 4, map.begin() + 8, hi));   // (1, 0) = 2: red
  REQUIRE((map[8] == 255 && map[9] == 255 && map[10] == 255)); // (0, 1) = inf: white
  const std::vector<uint8_t> flat = scene::heatMap({3.0, 3.0, 3.0, 3.0}, 2, 2, 3.0, 3.0);
  for (size_t k = 0; k < 4; ++k)
    REQUIRE(std::equal(flat.begin() + 4 * k, flat.begin() + 4 * k + 4, lo));
}

TEST_CASE("blended particles: ours and GL agree in colour, and the surfaces under them stay the "
          "oracles'",
          "[reference][blend]") {
  scene::FrameSpec f = scene::describeFrame(
      scene::meshScene(std::string(RTB_SOURCE_DIR) + "/tests/scene/data/tetrahedron.off"),
      projection::defaultSite(), 320, 240);
  // The near plane is the window's: the mesh sunk 30 cm under it, and three layers of
  // overlapping square particles 1 to 6 cm under the window, over the mesh, drawn after the
  // surfaces: two blended by alpha, one additive.
  const projection::Window& w = f.site.site.viewing.window;
  f.items.back().worldFromObject =
      glm::translate(glm::dmat4(1.0), -0.3 * glm::normalize(w.normal)) *
      f.items.back().worldFromObject;
  const scene::FrameSpec opaque = f;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const struct {
    raster::Blend blend;
    glm::vec4 color;
  } layers[] = {{raster::Blend::Alpha, {1.0f, 0.5f, 0.1f, 0.6f}},
                {raster::Blend::Alpha, {0.2f, 0.9f, 0.4f, 0.3f}},
                {raster::Blend::Additive, {0.5f, 0.2f, 0.8f, 0.5f}}};
  for (const auto& layer : layers) {
    scene::Mesh quads;
    for (int i = 0; i < 40; ++i) {
      const glm::dvec3 c =
          w.centre + glm::dvec3((unit(rng) - 0.5) * 0.5 * w.width,
                                (unit(rng) - 0.5) * 0.8 * w.height, -0.01 - 0.05 * unit(rng));
      const double r = 0.02 + 0.06 * unit(rng);
      const uint32_t base = static_cast<uint32_t>(quads.positions.size());
      for (const glm::dvec2 k :
           {glm::dvec2(-1, -1), glm::dvec2(1, -1), glm::dvec2(1, 1), glm::dvec2(-1, 1)})
        quads.positions.emplace_back(c + r * glm::dvec3(k, 0.0));
      for (uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u})
        quads.indices.push_back(base + k);
    }
    scene::addMesh(f, std::move(quads), "particles", layer.color);
    scene::FrameItem& it = f.items.back();
    it.worldFromObject = glm::dmat4(1.0); // made in the world frame
    it.shading = raster::Shading::Flat;
    it.blend = layer.blend;
  }
  const Coverage cov = classify(f);
  const Image ours = renderOurs(f), gl = renderGl(f), embree = renderEmbree(f);
  const Comparison g = compare(f, cov, ours, gl, 2);
  INFO(fmt::format("GL: {} full mismatches, {} none, colour over 1: {} of {}, over 2: {}, max {}",
                   g.fullMismatches, g.noneMismatches, g.colorOver1, g.colorCompared, g.colorOver2,
                   g.colorMax));
  REQUIRE(g.ok());
  // Embree traces the surfaces only: its ids and depths are those under the particles.
  const Comparison e = compare(f, cov, ours, embree, 1);
  REQUIRE(e.coverageOk());
  REQUIRE(e.depthOk());
  // The particles were there and compared: pixels whose colour they changed, away from their
  // edges, in the thousands; the ids and depth are those of the frame without them.
  const Image bare = renderOurs(opaque);
  size_t blendedCompared = 0;
  for (size_t i = 0; i < ours.color.size(); ++i) {
    REQUIRE(ours.prim[i] == bare.prim[i]);
    REQUIRE(ours.depth[i] == bare.depth[i]);
    blendedCompared += ours.color[i] != bare.color[i] && cov.cls[i] != PixelClass::Partial;
  }
  INFO(blendedCompared << " pixels blended and compared");
  REQUIRE(blendedCompared > 5000);
}
