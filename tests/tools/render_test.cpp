// rtb render, run as a user runs it: the default frame, the report, and bad input.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <OpenImageIO/imageio.h>
#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <projection/site.h>
#include <raster/isa.h>
#include <scene/phantom.h>

#include "test_util.h"

namespace fs = std::filesystem;

namespace {

using testutil::Scratch;
using testutil::slurp;

using testutil::rtb;

} // namespace

TEST_CASE("rtb render writes the default frame and its report", "[tools][render]") {
  Scratch s;
  const fs::path out = s.dir / "frame";
  const testutil::Run r = rtb("render --out \"" + out.string() + "\" --threads 2");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  for (const char* f : {"color.png", "depth.exr", "prim.exr", "frame.json"})
    REQUIRE(fs::exists(out / f));
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "frame.json"));
  REQUIRE(j.at("site") == "sites/gustavianum.toml");
  REQUIRE(j.at("size") == nlohmann::json::array({1024, 768})); // the projector's resolution
  REQUIRE(j.at("isa") == std::string(raster::toString(raster::bestIsa())));
  REQUIRE(j.at("threads") == 2);
  REQUIRE(j.at("keystone_mode") == "exact");
  REQUIRE(j.at("meshes").at(0).at("clip_from_object").size() == 4);
  // The window (2 triangles), then the phantom's 11 objects.
  REQUIRE(j.at("meshes").size() == 12);
  REQUIRE(j.at("meshes").at(11).at("name") == "linen");
  REQUIRE(j.at("clip_planes").size() == 1); // the linen's peel plane
  const int submitted = j.at("triangles").at("submitted").get<int>();
  REQUIRE(std::abs(submitted - 2 - 124355) < 124355 / 100);
  REQUIRE(j.at("triangles").at("after_culling").get<int>() > 0);
  for (const char* stage : {"vertex", "clip_setup_bin", "rasterize_depth_shade", "resolve"})
    REQUIRE(j.at("ms").at(stage).is_number());
  // The images: the mesh is in view, and the prim ids are exact uint32.
  auto in = OIIO::ImageInput::open((out / "prim.exr").string());
  REQUIRE(in);
  REQUIRE(in->spec().width == 1024);
  REQUIRE(in->spec().format == OIIO::TypeDesc::UINT32);
  std::vector<uint32_t> prim(1024 * 768);
  REQUIRE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT32, prim.data()));
  size_t phantomPixels = 0;
  for (uint32_t p : prim)
    phantomPixels += p >= 2u && p != 0xFFFFFFFFu;
  REQUIRE(phantomPixels > 50000);
}

TEST_CASE("rtb render: bad input is one line, exit 2, nothing written", "[tools][render]") {
  Scratch s;
  std::ofstream(s.dir / "bad.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n";
  std::ofstream(s.dir / "bad.toml") << "[window]\ncentre = [0, 0, 0]\n";
  std::ofstream(s.dir / "bad_scene.toml") << "[[mesh]]\nphantom = \"skull\"\npeel = 2\n";
  std::ofstream(s.dir / "missing_mesh.toml") << "[[mesh]]\nfile = \"nowhere.off\"\n";
  const std::string out = "--out \"" + (s.dir / "out").string() + "\"";
  std::vector<std::string> cases = {
      "render --mesh \"" + (s.dir / "missing.obj").string() + "\" " + out,
      "render --mesh \"" + (s.dir / "bad.off").string() + "\" " + out,
      "render --site \"" + (s.dir / "bad.toml").string() + "\" " + out,
      "render --scene \"" + (s.dir / "bad_scene.toml").string() + "\" " + out,
      "render --scene \"" + (s.dir / "missing_mesh.toml").string() + "\" " + out,
      "render --scene \"" + (s.dir / "absent.toml").string() + "\" " + out,
      "render --scene \"" + (s.dir / "bad_scene.toml").string() + "\" --mesh x.off " + out,
      "render --size 9000x100 " + out,
      "render --size 100 " + out,
      "render --isa neon " + out,
  };
  for (raster::Isa isa : {raster::Isa::Avx512, raster::Isa::Avx2})
    if (!raster::isaSupported(isa))
      cases.push_back("render --isa " + std::string(raster::toString(isa)) + " " + out);
  for (const std::string& args : cases) {
    INFO(args);
    const testutil::Run r = rtb(args);
    INFO(r.err);
    REQUIRE(r.exitCode == 2);
    REQUIRE(r.out.empty());
    REQUIRE(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    REQUIRE_FALSE(fs::exists(s.dir / "out"));
  }
}

TEST_CASE("rtb render --scene draws a scene file", "[tools][render]") {
  Scratch s;
  const fs::path out = s.dir / "frame";
  const testutil::Run r =
      rtb("render --scene \"" + std::string(RTB_SOURCE_DIR) +
          "/scenes/peeled_turned.toml\" --out \"" + out.string() + "\" --size 320x240");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "frame.json"));
  REQUIRE(j.at("size") == nlohmann::json::array({320, 240}));
  // skin: its peel plane and the lateral plane; linen: the same two.
  REQUIRE(j.at("clip_planes").size() == 4);
}

TEST_CASE("rtb render --triangles and rtb texture", "[tools][render]") {
  Scratch s;
  const fs::path out = s.dir / "frame";
  const testutil::Run r =
      rtb("render --triangles 20000 --size 160x120 --out \"" + out.string() + "\"");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "frame.json"));
  REQUIRE(std::abs(j.at("triangles").at("submitted").get<int>() - 2 - 20000) < 400);
  const testutil::Run t = rtb("texture --size 64 --out \"" + (s.dir / "linen.png").string() + "\"");
  REQUIRE(t.exitCode == 0);
  auto in = OIIO::ImageInput::open((s.dir / "linen.png").string());
  REQUIRE(in);
  REQUIRE(in->spec().width == 64);
  REQUIRE(in->spec().nchannels == 4);
  REQUIRE(rtb("texture --size 100").exitCode == 2);
  // Image files are top-down, the testbed's buffers bottom-up: the file's first row is the
  // texture's last (the writers of scene/image_io.h flip, once).
  std::vector<uint8_t> file(64 * 64 * 4);
  REQUIRE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, file.data()));
  const std::vector<uint32_t> texels = scene::wovenTexture(64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      for (int k = 0; k < 4; ++k)
        REQUIRE(file[(size_t(63 - y) * 64 + x) * 4 + k] ==
                uint8_t(texels[size_t(y) * 64 + x] >> (8 * k)));
}

TEST_CASE("rtb render --stereo: each eye half the separation along the viewer's right, each "
          "image the frame of a site with that eye",
          "[tools][render][stereo]") {
  Scratch s;
  const fs::path out = s.dir / "pair";
  const testutil::Run r = rtb("render --stereo --size 96x72 --out \"" + out.string() + "\"");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "frame.json"));
  const nlohmann::json& st = j.at("stereo");
  const glm::dvec3 left(st.at("left_eye")[0], st.at("left_eye")[1], st.at("left_eye")[2]);
  const glm::dvec3 right(st.at("right_eye")[0], st.at("right_eye")[1], st.at("right_eye")[2]);
  const projection::Site site = projection::defaultSite();
  const glm::dvec3 eye = site.viewing.eye, gaze = site.viewing.window.centre - eye;
  REQUIRE(glm::length(right - left) == Approx(projection::kDefaultEyeSeparation));
  REQUIRE(glm::length(0.5 * (left + right) - eye) < 1e-12);
  REQUIRE(std::abs(right.z - left.z) < 1e-12);             // level
  REQUIRE(std::abs(glm::dot(right - left, gaze)) < 1e-12); // across the gaze
  REQUIRE(glm::cross(gaze, right - left).z < 0.0);         // the right eye to the right
  REQUIRE(projection::stereoEyes(site)[0] == left);
  // The left image is rtb render's for a site whose eye is the left one, byte for byte.
  std::string text(projection::defaultSiteText());
  const std::string from = "eye = [0.8, -2.5, 3.3]";
  REQUIRE(text.find(from) != std::string::npos);
  text.replace(text.find(from), from.size(),
               fmt::format("eye = [{:.17g}, {:.17g}, {:.17g}]", left.x, left.y, left.z));
  const std::string leftSite = s.write("left.toml", text);
  const testutil::Run l = rtb("render --site \"" + leftSite + "\" --size 96x72 --out \"" +
                              (s.dir / "l").string() + "\"");
  REQUIRE(l.exitCode == 0);
  REQUIRE(slurp(out / "color_left.png") == slurp(s.dir / "l" / "color.png"));
  REQUIRE(slurp(out / "color_left.png") != slurp(out / "color_right.png"));
}
