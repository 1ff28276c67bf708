// rtb installation as a user runs it, under SDL's offscreen driver: a scripted session
// through every kind of icon, the state, the last frame and the template written at the end,
// and bad input refused before any window opens.
#include <atomic>
#include <bit>
#include <cstring>
#include <filesystem>
#include <thread>

#include <OpenImageIO/imageio.h>
#include <arpa/inet.h>
#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <installation/tracker.h>
#include <netinet/in.h>
#include <nlohmann/json.hpp>
#include <sys/socket.h>
#include <unistd.h>

#include <projection/site.h>
#include <scene/interaction.h>
#include <scene/scene_file.h>

#include "test_util.h"

namespace fs = std::filesystem;
using testutil::rtb;
using testutil::Scratch;
using testutil::slurp;

namespace {

const std::string kOffscreen = "SDL_VIDEODRIVER=offscreen";

std::string sample(double t, glm::dvec2 mm, bool down) {
  return fmt::format("{{\"t\": {}, \"x_mm\": {}, \"y_mm\": {}, \"down\": {}}}\n", t, mm.x, mm.y,
                     down ? "true" : "false");
}

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba; // rows top-down, as the file has them
  uint32_t at(int x, int y) const {
    uint32_t p;
    std::memcpy(&p, &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4], 4);
    return p;
  }
};

Image readPng(const fs::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  REQUIRE(in);
  Image im{in->spec().width, in->spec().height, {}};
  REQUIRE(in->spec().nchannels == 4);
  im.rgba.resize(size_t(im.width) * size_t(im.height) * 4);
  REQUIRE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, im.rgba.data()));
  return im;
}

} // namespace

TEST_CASE("rtb installation --stereo: each eye's image that of rtb render --stereo, side by "
          "side, top and bottom, red-cyan or in two windows",
          "[tools][installation][stereo]") {
  Scratch s;
  const testutil::Run ref =
      rtb("render --stereo --size 96x72 --out \"" + (s.dir / "render").string() + "\"");
  INFO(ref.err);
  REQUIRE(ref.exitCode == 0);
  const Image left = readPng(s.dir / "render" / "color_left.png"),
              right = readPng(s.dir / "render" / "color_right.png");
  REQUIRE(left.rgba != right.rgba);
  const int w = left.width, h = left.height;
  for (const std::string mode : {"side-by-side", "top-bottom", "anaglyph", "two-windows"}) {
    INFO(mode);
    const fs::path out = s.dir / mode;
    const testutil::Run r = rtb("installation --size 96x72 --frames 2 --no-overlay --stereo " +
                                    mode + " --dump \"" + out.string() + "\"",
                                kOffscreen);
    INFO(r.err);
    REQUIRE(r.exitCode == 0);
    REQUIRE(slurp(out / "frame_left.png") == slurp(s.dir / "render" / "color_left.png"));
    REQUIRE(slurp(out / "frame_right.png") == slurp(s.dir / "render" / "color_right.png"));
    const nlohmann::json j = nlohmann::json::parse(slurp(out / "state.json"));
    REQUIRE(j.at("stereo").at("mode") == mode);
    REQUIRE(j.at("stereo").at("eyes_refused") == 0);
    const Image f = readPng(out / "frame.png");
    const Image shown = readPng(out / "projector.png"); // no overlay: the same picture
    REQUIRE(shown.rgba == f.rgba);
    size_t wrong = 0;
    if (mode == "side-by-side") {
      REQUIRE((f.width == 2 * w && f.height == h));
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          wrong += (f.at(x, y) != left.at(x, y)) + (f.at(w + x, y) != right.at(x, y));
    } else if (mode == "top-bottom") {
      REQUIRE((f.width == w && f.height == 2 * h));
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          wrong += (f.at(x, y) != left.at(x, y)) + (f.at(x, h + y) != right.at(x, y));
    } else if (mode == "anaglyph") {
      REQUIRE((f.width == w && f.height == h));
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          wrong +=
              f.at(x, y) != ((left.at(x, y) & 0xFFu) | (right.at(x, y) & 0xFFFF00u) | 0xFF000000u);
    } else {
      REQUIRE(f.rgba == left.rgba); // the left window
      REQUIRE(readPng(out / "projector_right.png").rgba == right.rgba);
    }
    REQUIRE(wrong == 0);
  }
  const testutil::Run bad = rtb("installation --frames 1 --stereo sbs", kOffscreen);
  REQUIRE(bad.exitCode == 2);
  REQUIRE(bad.err.find("--stereo: sbs not in") != std::string::npos);
  REQUIRE(std::count(bad.err.begin(), bad.err.end(), '\n') == 1);
}

TEST_CASE("rtb installation runs a scripted session through every icon and dumps its state",
          "[tools][installation]") {
  Scratch s;
  const scene::DigitiserTemplate tpl = scene::defaultTemplate();
  const scene::TemplateIcon &skin = *tpl.find("skin"), &lateral = *tpl.find("lateral"),
                            &dial = *tpl.find("turntable"), &g = *tpl.find("gallery"),
                            &chest = *tpl.find("chest");
  std::string script;
  double t = 0.05;
  auto stroke = [&](std::vector<glm::dvec2> pts) {
    for (const glm::dvec2& p : pts)
      script += sample(t += 0.03, p, true);
    script += sample(t += 0.03, pts.back(), false);
  };
  stroke({skin.start + glm::dvec2(5, 0), skin.start + 0.3 * (skin.end - skin.start)});
  stroke({lateral.start, lateral.start + 0.6 * (lateral.end - lateral.start) + glm::dvec2(0, 3)});
  stroke({dial.centre + glm::dvec2(0, 25), dial.centre + glm::dvec2(-20, 0)}); // +90 degrees
  stroke({g.centre + glm::dvec2(0, -2.0 / g.metresPerMm)});                    // ring 2, south
  stroke({chest.centre});
  const std::string file = s.write("session.jsonl", script);
  const fs::path out = s.dir / "dump";
  const testutil::Run r =
      rtb("installation --size 320x240 --script \"" + file + "\" --dump \"" + out.string() + "\"",
          kOffscreen);
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  REQUIRE(r.out.find("frames, median") != std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "state.json"));
  INFO(j.dump());
  REQUIRE(j.at("peel").at("skin").get<double>() == Approx(0.3));
  REQUIRE(j.at("peel").at("linen").get<double>() == 0.5); // the scene's, untouched
  REQUIRE(j.at("lateral").get<double>() == Approx(0.6));
  REQUIRE(j.at("turntable_deg").get<double>() == Approx(90.0));
  REQUIRE(j.at("eye").at(0).get<double>() == Approx(0.0).margin(1e-9));
  REQUIRE(j.at("eye").at(1).get<double>() == Approx(-2.0));
  REQUIRE(j.at("eye").at(2).get<double>() == 2.8);
  REQUIRE(j.at("popup").at("object") == "chest");
  REQUIRE(j.at("popup").at("t").get<double>() == 1.0); // the run waits for the animation
  REQUIRE(j.at("frames").get<int>() > 5);
  REQUIRE(j.at("ms_median").get<double>() > 0.0);
  REQUIRE(j.at("particles").get<int>() >= 0);
  for (const char* png : {"frame.png", "template.png"}) {
    auto in = OIIO::ImageInput::open((out / png).string());
    REQUIRE(in);
    if (std::string(png) == "frame.png") {
      REQUIRE(in->spec().width == 320);
      REQUIRE(in->spec().height == 240);
    } else {
      REQUIRE(in->spec().width == 891); // 3 px a millimetre
      REQUIRE(in->spec().height == 630);
    }
  }
  // --frames ends a run without a script; --help lists the keys.
  const testutil::Run f = rtb("installation --size 64x48 --frames 3 --no-overlay", kOffscreen);
  INFO(f.err);
  REQUIRE(f.exitCode == 0);
  REQUIRE(f.out.find("3 frames") != std::string::npos);
  const testutil::Run h = rtb("installation --help");
  REQUIRE(h.exitCode == 0);
  for (const char* key : {"Esc, q", "reset", "overlay", "screenshot", "fullscreen"})
    REQUIRE(h.out.find(key) != std::string::npos);
}

TEST_CASE("rtb installation refuses bad input with one line before a window opens, writing "
          "nothing",
          "[tools][installation]") {
  Scratch s;
  const std::string bad = s.write("bad.jsonl", "{\"t\": 0, \"x_mm\": 1, \"y_mm\": 2, "
                                               "\"down\": true}\n{\"t\": 1, \"x_mm\": 1}\n");
  const std::string tpl = s.write("bad.toml", "size_mm = [297, 210]\n");
  const std::string dump = " --dump \"" + (s.dir / "dump").string() + "\"";
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {"installation --script \"" + bad + "\"" + dump, "bad.jsonl:2: y_mm: missing"},
      {"installation --template \"" + tpl + "\"" + dump, "bad.toml: the template has no icon"},
      {"installation --script \"" + (s.dir / "none.jsonl").string() + "\"" + dump,
       "none.jsonl: cannot open script"},
      {"installation --display 7 --frames 1" + dump, "--display: 7: there"},
      {"installation --size 0x10 --frames 1" + dump, "--size \"0x10\": expected WIDTHxHEIGHT"},
      {"installation --frames 1 --dump /proc/version/x", "/proc/version"},
      {"installation --frames 1 --tracker udp:0" + dump, "--tracker \"udp:0\": expected udp:PORT"},
      {"installation --frames 1 --tracker tcp:4242" + dump, "expected udp:PORT"},
      {"installation --frames 1 --tracker udp:70000" + dump, "expected udp:PORT"},
      {"installation --frames 1 --tracker udp:4242" + dump,
       "sites/gustavianum.toml: tracker: --tracker needs the site's [tracker] table"},
  };
  for (const Case& c : cases) {
    const testutil::Run r = rtb(c.args, kOffscreen);
    INFO(c.args << "\n" << r.err);
    CHECK(r.exitCode == 2);
    CHECK(r.err.find(c.says) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  REQUIRE_FALSE(fs::exists(s.dir / "dump"));
}

TEST_CASE("soak: 10,000 frames of random strokes through every icon, resident memory flat",
          "[tools][installation][soak]") {
  // Under the sanitizers (ten times slower, and ASan's quarantine keeps freed memory
  // resident by design) a fifth of the frames, smaller, checked for reports only.
#ifdef RTB_SANITIZED
  constexpr int kFrames = 2000;
  constexpr bool kMemory = false;
  const std::string size = "128x96";
#else
  constexpr int kFrames = 10000;
  constexpr bool kMemory = true;
  const std::string size = "640x480"; // 80 tiles: the bins of a wandering view (docs/raster.md)
#endif
  Scratch s;
  scene::Scene sc = scene::defaultScene();
  sc.phantomTriangles = 8192; // the phantom the suite's other tests use: frames of a few ms
  const std::string sceneFile = s.write("soak.toml", scene::writeScene(sc));
  const fs::path out = s.dir / "dump";
  const testutil::Run r =
      rtb(fmt::format("installation --scene \"{}\" --size {} --soak 2026 --frames {} "
                      "--dump \"{}\"",
                      sceneFile, size, kFrames, out.string()),
          kOffscreen);
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "state.json"));
  INFO(j.dump());
  REQUIRE(j.at("frames").get<int>() == kFrames);
  const double warm = j.at("rss_kb_warm").get<double>(), end = j.at("rss_kb_end").get<double>();
  REQUIRE(warm > 0);
  if (kMemory)
    REQUIRE(end <= 1.05 * warm);
  // Frame times are the machine's (measured, not asserted: docs/installation.md).
  WARN(fmt::format("soak: {} frames, median {:.2f} ms, 99th percentile {:.2f} ms, max {:.2f} ms "
                   "({:.1f} x the median, {} frames over 3 x); resident {:.0f} kB after warm-up, "
                   "{:.0f} kB at the end",
                   kFrames, j.at("ms_median").get<double>(), j.at("ms_p99").get<double>(),
                   j.at("ms_max").get<double>(),
                   j.at("ms_max").get<double>() / j.at("ms_median").get<double>(),
                   j.at("frames_over_3x_median").get<int>(), warm, end));
  // The strokes went through the icons: the state moved from the scene's.
  REQUIRE(j.at("turntable_deg").get<double>() != 0.0);
}

TEST_CASE("rtb installation --tracker: the eye from OpenTrack datagrams on loopback, the "
          "malformed dropped and counted",
          "[tools][installation][tracker]") {
  Scratch s;
  const std::string site =
      s.write("tracked.toml", std::string(projection::defaultSiteText()) +
                                  "\n[tracker]\norigin = [0.0, -3.0, 2.0]\n"
                                  "x_axis = [1.0, 0.0, 0.0]\ny_axis = [0.0, 0.0, 1.0]\n");
  int port = 0;
  {
    installation::UdpTracker probe(0, true); // a free port, given back at once
    port = probe.port();
  }
  // Good datagrams at (30, 120, 40) cm, every tenth malformed, for longer than the run.
  std::atomic<bool> stop = false;
  std::thread sender([&] {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<uint16_t>(port));
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    std::vector<uint8_t> good;
    for (double v : {30.0, 120.0, 40.0, 5.0, 0.0, 0.0})
      for (int b = 0; b < 8; ++b)
        good.push_back(static_cast<uint8_t>(std::bit_cast<uint64_t>(v) >> (8 * b)));
    const std::vector<uint8_t> bad(13, 0xFF);
    for (int k = 0; !stop && k < 4000; ++k) {
      const std::vector<uint8_t>& d = k % 10 == 9 ? bad : good;
      ::sendto(fd, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
      ::usleep(5000);
    }
    ::close(fd);
  });
  const fs::path out = s.dir / "dump";
  const testutil::Run r =
      rtb(fmt::format("installation --site \"{}\" --size 64x48 --tracker udp:{} --seconds 3 "
                      "--dump \"{}\"",
                      site, port, out.string()),
          kOffscreen);
  stop = true;
  sender.join();
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "state.json"));
  INFO(j.dump());
  // (30, 120, 40) cm: x to the site's x, y up, z towards the site's -y.
  REQUIRE(j.at("eye").at(0).get<double>() == Approx(0.3));
  REQUIRE(j.at("eye").at(1).get<double>() == Approx(-3.0 - 0.4));
  REQUIRE(j.at("eye").at(2).get<double>() == Approx(2.0 + 1.2));
  const nlohmann::json& t = j.at("tracker");
  REQUIRE(t.at("received").get<int>() > 50);
  REQUIRE(t.at("dropped").get<int>() > 5);
  REQUIRE(t.at("dropped").get<int>() < t.at("received").get<int>() / 5);
  REQUIRE(t.at("latency_ms_median").get<double>() > 0.0);
  REQUIRE(t.at("latency_ms_median").get<double>() < 1000.0);
}
