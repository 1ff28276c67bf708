// The live model without a window: strokes move the frame's planes and eye, start particle
// bursts that the rasteriser blends into the frame; scripts and their bad input.
#include <array>
#include <bit>
#include <cmath>

#include <arpa/inet.h>
#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <installation/live.h>
#include <installation/script.h>
#include <installation/tracker.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <projection/errors.h>
#include <projection/site.h>
#include <scene/instance.h>

#include "test_util.h"

using namespace installation;

namespace {

LiveOptions small() {
  LiveOptions o;
  o.width = 256;
  o.height = 192;
  o.raster = {.isa = raster::Isa::Scalar, .threads = 1};
  return o;
}

size_t differing(const raster::Framebuffer& a, const raster::Framebuffer& b) {
  size_t n = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      n += a.color(x, y) != b.color(x, y);
  return n;
}

} // namespace

TEST_CASE("a peel stroke moves the linen's plane in the frame and bursts particles along its cut",
          "[installation]") {
  Live live(small());
  const raster::Framebuffer before = live.render();
  REQUIRE(live.state().pose.peel[size_t(scene::PhantomObject::Linen)] == 0.5); // the scene's
  const scene::TemplateIcon& linen = *live.sheet().find("linen");
  const glm::dvec2 at = linen.start + 0.2 * (linen.end - linen.start) + glm::dvec2(4, 0);
  const scene::PenEffect e = live.pen({0.0, at, true});
  REQUIRE(e.changed == scene::PenEffect::Peel);
  REQUIRE(live.state().pose.peel[size_t(scene::PhantomObject::Linen)] == Approx(0.2));
  REQUIRE(live.particles().size() == 180); // 600 for the whole extent: 0.5 -> 0.2 is 0.3 of it
  // The frame's linen has the plane a scene with that peel gives it.
  scene::Scene posed = scene::defaultScene();
  posed.meshes.back().peel = live.state().pose.peel[size_t(scene::PhantomObject::Linen)];
  const scene::Placement want =
      scene::placeObject(*live.frame().instance->phantom, live.frame().site.viewing,
                         posed.meshes.back(), scene::poseOf(posed));
  REQUIRE(live.frame().items.back().planes == want.planes);
  // The particles are born on the cut (world frame: the linen's plane there).
  const glm::dmat4 worldFromBody = live.frame().items.back().worldFromObject;
  const glm::dvec4 planeWorld = want.planes[0] * glm::inverse(worldFromBody);
  for (const scene::Particle& p : live.particles().particles())
    REQUIRE(std::abs(glm::dot(planeWorld, glm::dvec4(p.position, 1.0))) < 1e-9);
  // Drawn, blended: the peeled frame with particles differs from the peeled frame without.
  raster::Framebuffer withParticles = live.render();
  live.advance(10.0); // every particle dies
  REQUIRE(live.particles().size() == 0);
  const raster::Framebuffer without = live.render();
  REQUIRE(differing(withParticles, without) > 50);
  REQUIRE(differing(without, before) > 500); // the peel itself
  // Reset: the scene's pose again, no particles.
  live.reset();
  REQUIRE(live.state().pose.peel[size_t(scene::PhantomObject::Linen)] == 0.5);
  REQUIRE(differing(live.render(), before) == 0);
}

TEST_CASE(
    "a gallery hit re-projects the frame for the new eye, and an eye the site refuses is kept "
    "out",
    "[installation]") {
  Live live(small());
  const scene::TemplateIcon& g = *live.sheet().find("gallery");
  // Ring 4, to the left of the table: (-3.1, 0) m, eye 3.8 m up.
  live.pen({0.0, g.centre + glm::dvec2(-3.1 / g.metresPerMm, 0.0), true});
  live.pen({0.1, g.centre, false});
  REQUIRE(live.state().eye.x == Approx(-3.1));
  REQUIRE(live.state().eye.z == 3.8);
  projection::Site s = live.site();
  s.viewing.eye = live.state().eye;
  REQUIRE(live.frame().site.clipFromWorld == projection::projectSite(s).clipFromWorld);
  REQUIRE(live.eyesRefused() == 0);
  // A template whose ring puts the eye under the table: refused, the eye stays.
  testutil::Scratch dir;
  LiveOptions o = small();
  o.templateFile = dir.write("under.toml", "size_mm = [297, 210]\n[gallery]\n"
                                           "centre = [150, 100]\nmetres_per_mm = 0.05\n"
                                           "[[gallery.ring]]\ninner_m = 1\nouter_m = 4\n"
                                           "eye_height_m = 0.2\n");
  Live low(o);
  const glm::dvec3 eye = low.state().eye;
  const glm::dmat4 clip = low.frame().site.clipFromWorld;
  low.pen({0.0, {150.0 + 2.0 / 0.05, 100.0}, true});
  REQUIRE(low.eyesRefused() == 1);
  REQUIRE(low.state().eye == eye);
  REQUIRE(low.frame().site.clipFromWorld == clip);
}

TEST_CASE("stereo: each eye's frame is the frame of a site with that eye, particles facing it",
          "[installation][stereo]") {
  // The same stroke in three lives: one drawing both eyes, and one with each eye as its site's.
  const projection::Site site = projection::defaultSite();
  const std::array<glm::dvec3, 2> eyes = projection::stereoEyes(site);
  REQUIRE(glm::distance(eyes[0], eyes[1]) == Approx(site.eyeSeparation));
  testutil::Scratch dir;
  std::string text(projection::defaultSiteText());
  const std::string eyeLine = "eye = [0.8, -2.5, 3.3]";
  const size_t at = text.find(eyeLine);
  REQUIRE(at != std::string::npos);
  Live both(small());
  const scene::TemplateIcon& linen = *both.sheet().find("linen");
  const scene::PenSample stroke{0.0, linen.start + 0.2 * (linen.end - linen.start), true};
  both.pen(stroke);
  both.advance(0.3);
  REQUIRE(both.particles().size() > 0);
  for (int k = 0; k < 2; ++k) {
    const glm::dvec3 e = eyes[size_t(k)];
    LiveOptions o = small();
    o.siteFile = dir.write(
        fmt::format("eye{}.toml", k),
        std::string(text).replace(at, eyeLine.size(),
                                  fmt::format("eye = [{:.17g}, {:.17g}, {:.17g}]", e.x, e.y, e.z)));
    Live one(o);
    one.pen(stroke);
    one.advance(0.3);
    INFO("eye " << k);
    REQUIRE(differing(both.renderEye(k), one.render()) == 0);
  }
  REQUIRE(differing(both.renderEye(0), both.renderEye(1)) > 100); // the eyes do differ
  REQUIRE(both.stereoEyesRefused() == 0);
  REQUIRE_THROWS_AS(both.renderEye(2), std::invalid_argument);
}

TEST_CASE("stereo pictures: side by side, top and bottom, anaglyph", "[installation][stereo]") {
  // 2 x 1 images, RGBA8 packed (red the low byte).
  const std::vector<uint32_t> l = {0xFF030201u, 0xFF060504u}, r = {0xFF0C0B0Au, 0xFF0F0E0Du};
  std::vector<uint32_t> out;
  REQUIRE(stereoSize(Stereo::SideBySide, 2, 1) == std::array<int, 2>{4, 1});
  composeStereo(Stereo::SideBySide, l, r, 2, 1, out);
  REQUIRE(out == std::vector<uint32_t>{l[0], l[1], r[0], r[1]});
  REQUIRE(stereoSize(Stereo::TopBottom, 2, 1) == std::array<int, 2>{2, 2});
  composeStereo(Stereo::TopBottom, l, r, 2, 1, out); // rows top-down: the left eye on top
  REQUIRE(out == std::vector<uint32_t>{l[0], l[1], r[0], r[1]});
  composeStereo(Stereo::TopBottom, {l[0], l[1]}, {r[0], r[1]}, 1, 2, out);
  REQUIRE(out == std::vector<uint32_t>{l[0], l[1], r[0], r[1]});
  composeStereo(Stereo::SideBySide, {l[0], l[1]}, {r[0], r[1]}, 1, 2, out);
  REQUIRE(out == std::vector<uint32_t>{l[0], r[0], l[1], r[1]});
  REQUIRE(stereoSize(Stereo::Anaglyph, 2, 1) == std::array<int, 2>{2, 1});
  composeStereo(Stereo::Anaglyph, l, r, 2, 1, out); // red from the left, green, blue the right
  REQUIRE(out == std::vector<uint32_t>{0xFF0C0B01u, 0xFF0F0E04u});
  REQUIRE_THROWS_AS(composeStereo(Stereo::Anaglyph, l, {r[0]}, 2, 1, out), std::invalid_argument);
  for (Stereo m : {Stereo::SideBySide, Stereo::TopBottom, Stereo::Anaglyph, Stereo::TwoWindows})
    REQUIRE(parseStereo(toString(m)) == m);
  REQUIRE_FALSE(parseStereo("sidebyside"));
  REQUIRE_FALSE(parseStereo("none"));
}

TEST_CASE("scripts: JSON lines of pen samples, every bad line naming the file, line and field",
          "[installation]") {
  const std::vector<scene::PenSample> s =
      parseScript("{\"t\": 0, \"x_mm\": 1.5, \"y_mm\": 2, \"down\": true}\n\n"
                  "  \n{\"t\": 0.25, \"x_mm\": -3, \"y_mm\": 400, \"down\": false}\n",
                  "s.jsonl");
  REQUIRE(s.size() == 2);
  REQUIRE(s[0].mm == glm::dvec2(1.5, 2));
  REQUIRE(s[0].down);
  REQUIRE(s[1].t == 0.25);
  REQUIRE_FALSE(s[1].down);
  const std::string ok = "{\"t\": 1, \"x_mm\": 1, \"y_mm\": 2, \"down\": true}\n";
  struct Case {
    std::string text, field;
    int line;
  };
  const Case cases[] = {
      {ok + "{\"t\": 1, \"x_mm\": 1, \"y_mm\": 2, \"down\": true\n", "", 2},
      {ok + "[1, 2]\n", "", 2},
      {ok + "{\"t\": 2, \"x_mm\": 1, \"y_mm\": 2, \"down\": true, \"p\": 3}\n", "p", 2},
      {"{\"x_mm\": 1, \"y_mm\": 2, \"down\": true}\n", "t", 1},
      {"{\"t\": -1, \"x_mm\": 1, \"y_mm\": 2, \"down\": true}\n", "t", 1},
      {"{\"t\": 1, \"x_mm\": \"a\", \"y_mm\": 2, \"down\": true}\n", "x_mm", 1},
      {"{\"t\": 1, \"x_mm\": 1, \"y_mm\": 1e9, \"down\": true}\n", "y_mm", 1},
      {"{\"t\": 1, \"x_mm\": 1, \"y_mm\": 2, \"down\": 1}\n", "down", 1},
      {"{\"t\": 1, \"x_mm\": 1, \"y_mm\": 2}\n", "down", 1},
      {ok + ok + "{\"t\": 0.5, \"x_mm\": 1, \"y_mm\": 2, \"down\": true}\n", "t", 3},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    try {
      parseScript(c.text, "bad.jsonl");
      FAIL("accepted");
    } catch (const projection::InputError& e) {
      REQUIRE(e.file() == "bad.jsonl");
      REQUIRE(e.line() == c.line);
      REQUIRE(e.field() == c.field);
      REQUIRE(std::string(e.what()).find('\n') == std::string::npos);
    }
  }
}

TEST_CASE("a soak's random strokes: seeded, in time order, through every kind of icon",
          "[installation]") {
  const scene::DigitiserTemplate sheet = scene::defaultTemplate();
  RandomStrokes a(sheet, 7), b(sheet, 7), c(sheet, 8);
  scene::InteractionState state;
  uint32_t effects = 0;
  double t = 0.0;
  bool down = false, differs = false;
  int strokes = 0;
  for (int i = 0; i < 5000; ++i) {
    const scene::PenSample s = a.next(), u = b.next(), v = c.next();
    REQUIRE((s.t == u.t && s.mm == u.mm && s.down == u.down)); // the same seed, the same
    differs |= s.mm != v.mm;
    REQUIRE(s.t - t >= 0.004);
    REQUIRE(s.t - t <= 0.024 + 1e-12);
    t = s.t;
    REQUIRE((s.mm.x >= -20.0 && s.mm.x <= sheet.sizeMm.x + 20.0));
    REQUIRE((s.mm.y >= -20.0 && s.mm.y <= sheet.sizeMm.y + 20.0));
    strokes += down && !s.down;
    down = s.down;
    effects |= scene::applyPen(sheet, state, s).changed;
    scene::advance(state, 0.014);
  }
  REQUIRE(differs);
  REQUIRE(strokes > 300); // 1 to 12 samples a stroke
  REQUIRE(effects ==
          (scene::PenEffect::Peel | scene::PenEffect::Lateral | scene::PenEffect::Turntable |
           scene::PenEffect::Eye | scene::PenEffect::Popup));
}

TEST_CASE("OpenTrack datagrams: six little-endian doubles, anything else malformed",
          "[installation][tracker]") {
  auto datagram = [](std::array<double, 6> v) {
    std::vector<uint8_t> d;
    for (double x : v) {
      const uint64_t bits = std::bit_cast<uint64_t>(x);
      for (int b = 0; b < 8; ++b)
        d.push_back(static_cast<uint8_t>(bits >> (8 * b)));
    }
    return d;
  };
  const auto ok = parseOpenTrack(datagram({12.5, -30.0, 80.25, 10.0, -5.0, 1.5}));
  REQUIRE(ok);
  REQUIRE(ok->position == glm::dvec3(12.5, -30.0, 80.25));
  REQUIRE(ok->yawPitchRoll == glm::dvec3(10.0, -5.0, 1.5));
  std::vector<uint8_t> shortOne = datagram({1, 2, 3, 4, 5, 6});
  shortOne.pop_back();
  REQUIRE_FALSE(parseOpenTrack(shortOne));
  std::vector<uint8_t> longOne = datagram({1, 2, 3, 4, 5, 6});
  longOne.push_back(0);
  REQUIRE_FALSE(parseOpenTrack(longOne));
  REQUIRE_FALSE(parseOpenTrack(datagram({1, std::nan(""), 3, 4, 5, 6})));
  REQUIRE_FALSE(parseOpenTrack(datagram({1, 2, 3, 4, 5, INFINITY})));
  REQUIRE_FALSE(parseOpenTrack(datagram({1, 2, 2e5, 4, 5, 6})));
  REQUIRE_FALSE(parseOpenTrack({}));
}

TEST_CASE("a UDP tracker on loopback: the newest well-formed datagram, the malformed counted",
          "[installation][tracker]") {
  UdpTracker tracker(0, true); // a free port
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  REQUIRE(s >= 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<uint16_t>(tracker.port()));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  auto send = [&](const std::vector<uint8_t>& d) {
    REQUIRE(::sendto(s, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
            static_cast<ssize_t>(d.size()));
  };
  auto datagram = [](double x, double y, double z) {
    std::vector<uint8_t> d;
    for (double v : {x, y, z, 0.0, 0.0, 0.0})
      for (int b = 0; b < 8; ++b)
        d.push_back(static_cast<uint8_t>(std::bit_cast<uint64_t>(v) >> (8 * b)));
    return d;
  };
  REQUIRE_FALSE(tracker.poll()); // nothing yet
  send(datagram(1, 2, 3));
  send(std::vector<uint8_t>(20, 7)); // malformed: too short
  send(datagram(4, 5, 6));
  send(std::vector<uint8_t>(600, 1)); // malformed: too long (and longer than the buffer)
  ::usleep(20000);
  const auto latest = tracker.poll();
  REQUIRE(latest);
  REQUIRE(latest->pose.position == glm::dvec3(4, 5, 6));
  REQUIRE(tracker.received() == 4);
  REQUIRE(tracker.dropped() == 2);
  REQUIRE_FALSE(tracker.poll());
  ::close(s);
  // A port taken: a clear error.
  REQUIRE_THROWS_AS(UdpTracker(tracker.port(), true), std::runtime_error);
}
