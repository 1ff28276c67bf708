// rtb template as a user runs it: the sheet in three formats, drawn where the template
// puts its icons, the icons as JSON, and bad input.
#include <filesystem>

#include <OpenImageIO/imageio.h>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <scene/interaction.h>

#include "test_util.h"

namespace fs = std::filesystem;
using testutil::rtb;
using testutil::Scratch;
using testutil::slurp;

TEST_CASE("rtb template --json gives every icon with the fields of its kind", "[tools][template]") {
  const testutil::Run r = rtb("template --json");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  REQUIRE(j.at("size_mm") == nlohmann::json::array({297.0, 210.0}));
  const scene::DigitiserTemplate tpl = scene::defaultTemplate();
  REQUIRE(j.at("icons").size() == tpl.icons.size());
  for (size_t i = 0; i < tpl.icons.size(); ++i) {
    const scene::TemplateIcon& t = tpl.icons[i];
    const nlohmann::json& ic = j.at("icons").at(i);
    INFO(ic.dump());
    REQUIRE(ic.at("name") == t.name);
    REQUIRE(ic.at("kind") == std::string(scene::iconKindName(t.kind)));
    const bool line = t.kind == scene::IconKind::Peel || t.kind == scene::IconKind::Lateral;
    const bool circle = !line;
    REQUIRE(ic.contains("start") == line);
    REQUIRE(ic.contains("end") == line);
    REQUIRE(ic.contains("centre") == circle);
    REQUIRE(ic.contains("radius_mm") == circle);
    REQUIRE(ic.contains("capture_mm") == (line || t.kind == scene::IconKind::Turntable));
    if (line) {
      REQUIRE(ic.at("start") == nlohmann::json::array({t.start.x, t.start.y}));
      REQUIRE(ic.at("end") == nlohmann::json::array({t.end.x, t.end.y}));
      REQUIRE(ic.at("capture_mm") == t.captureMm);
    } else {
      REQUIRE(ic.at("centre") == nlohmann::json::array({t.centre.x, t.centre.y}));
      REQUIRE(ic.at("radius_mm").get<double>() == Approx(t.radiusMm));
    }
  }
  const nlohmann::json& g = j.at("icons").at(4);
  REQUIRE(g.at("kind") == "viewpoint");
  REQUIRE(g.at("rings").size() == 5);
  REQUIRE(g.at("rings").at(2).at("eye_height_m") == 3.3);
  REQUIRE(g.at("radius_mm").get<double>() == Approx(3.9 / 0.075));
}

TEST_CASE("rtb template draws the sheet at its size, its icons where the template puts them",
          "[tools][template]") {
  Scratch s;
  for (const char* name : {"sheet.pdf", "sheet.svg", "sheet.png"}) {
    const fs::path out = s.dir / "sub" / name;
    const testutil::Run r = rtb("template --dpi 100 --out \"" + out.string() + "\"");
    INFO(r.err);
    REQUIRE(r.exitCode == 0);
    REQUIRE(r.out.find("8 icons on 297 x 210 mm") != std::string::npos);
    const std::string head = slurp(out).substr(0, 200);
    if (out.extension() == ".pdf") {
      REQUIRE(head.rfind("%PDF", 0) == 0);
      // The page is the sheet: 297 x 210 mm in points.
      REQUIRE(slurp(out).find("/MediaBox [ 0 0 841.889764 595.275591 ]") != std::string::npos);
    }
    if (out.extension() == ".svg") {
      REQUIRE(head.find("<svg") != std::string::npos);
      REQUIRE(head.find("width=\"841.889764pt\"") != std::string::npos);
    }
  }
  // The PNG: 100 dpi, so 1 mm = 100 / 25.4 pixels; every icon's centre is drawn on, and a
  // point of the sheet away from every icon is white.
  auto in = OIIO::ImageInput::open((s.dir / "sub" / "sheet.png").string());
  REQUIRE(in);
  const int w = in->spec().width, h = in->spec().height, n = in->spec().nchannels;
  REQUIRE(w == 1169);
  REQUIRE(h == 827);
  std::vector<uint8_t> px(size_t(w) * h * n);
  REQUIRE(in->read_image(0, 0, 0, n, OIIO::TypeDesc::UINT8, px.data()));
  auto white = [&](glm::dvec2 mm) {
    const int x = int(mm.x * 100 / 25.4), y = int((210 - mm.y) * 100 / 25.4); // rows top-down
    const uint8_t* p = &px[(size_t(y) * w + x) * n];
    return p[0] > 250 && p[1] > 250 && p[2] > 250;
  };
  for (const scene::TemplateIcon& t : scene::defaultTemplate().icons) {
    INFO(t.name);
    if (t.kind == scene::IconKind::Peel || t.kind == scene::IconKind::Lateral) {
      REQUIRE_FALSE(white(0.5 * (t.start + t.end)));
      REQUIRE_FALSE(white(t.start + 0.1 * (t.end - t.start)));
    } else {
      REQUIRE_FALSE(white(t.centre + glm::dvec2(0.5 * t.radiusMm, 0.0)));
    }
  }
  REQUIRE(white({180.0, 70.0}));
  REQUIRE(white({60.0, 20.0}));
}

TEST_CASE("rtb template refuses bad input with one line, writing nothing", "[tools][template]") {
  Scratch s;
  const std::string bad = s.write("bad.toml", "size_mm = [297, 210]\n[turntable]\n"
                                              "centre = [5, 50]\nradius_mm = 10\ncapture_mm = 3\n");
  struct Case {
    std::string args, says;
  };
  const fs::path out = s.dir / "t.pdf";
  const Case cases[] = {
      {"template --out \"" + (s.dir / "t.bmp").string() + "\"", "--out: expected a file name"},
      {"template --out \"" + s.dir.string() + "\"", "--out: expected a file name"},
      {"template --dpi 5 --out \"" + out.string() + "\"", "--dpi: must be within [10, 1200]"},
      {"template --template \"" + bad + "\" --out \"" + out.string() + "\"",
       "bad.toml:3: turntable.centre: the icon reaches [-5, 40] to [15, 60] mm, off the sheet"},
      {"template --template \"" + (s.dir / "none.toml").string() + "\" --json", "none.toml"},
      {"template --template /dev/zero --json", "/dev/zero: cannot read template file"},
  };
  for (const Case& c : cases) {
    const testutil::Run r = rtb(c.args);
    INFO(c.args << "\n" << r.err);
    CHECK(r.exitCode == 2);
    CHECK(r.err.find(c.says) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  // Nothing written but the bad template.
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(s.dir))
    files += e.path().filename() != "bad.toml";
  REQUIRE(files == 0);
}
