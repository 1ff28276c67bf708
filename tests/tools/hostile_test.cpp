// Hostile input, family by family, as an attacker tries it on the rtb program: each case
// must end in exit 2 with one printable line on standard error naming the file or option
// at fault, nothing on standard output and nothing written. Each family here once crashed,
// hung, ran without bound or gave a wrong verdict.
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <rtb/explain.h>
#include <rtb/outputs.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <projection/errors.h>
#include <projection/landing.h>
#include <projection/site.h>
#include <scene/virtual_projector.h>

#include "test_util.h"

namespace fs = std::filesystem;

namespace {

using testutil::Scratch;

// The site text with one line replaced (the first line that starts with `key`); by
// default, the default site's.
std::string siteWith(const std::string& key, const std::string& line,
                     std::string text = std::string(projection::defaultSiteText())) {
  const size_t at = text.find("\n" + key);
  REQUIRE(at != std::string::npos);
  const size_t end = text.find('\n', at + 1);
  return text.substr(0, at + 1) + line + text.substr(end);
}

// Runs rtb and checks the contract of bad input; returns standard error.
std::string refused(const std::string& args, const fs::path& out, const std::string& expect,
                    const std::string& also = "") {
  const testutil::Run r = testutil::rtb(args);
  INFO("rtb " << args << "\n" << r.err);
  CHECK(r.exitCode == 2);
  CHECK(r.out.empty());
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  for (char c : r.err)
    if (c != '\n')
      CHECK(static_cast<unsigned char>(c) >= 0x20);
  CHECK_THAT(r.err, Catch::Contains(expect));
  CHECK_THAT(r.err, Catch::Contains(also));
  CHECK_FALSE(fs::exists(out));
  return r.err;
}

} // namespace

TEST_CASE("hostile: numbers are parsed with range checks, conflicting options refused",
          "[tools][hostile]") {
  Scratch s;
  const fs::path out = s.dir / "out";
  const std::string o = " --out \"" + out.string() + "\"";
  refused("render --size 4294967360x48" + o, out, "--size \"4294967360x48\"");
  refused("render --size 64x48x" + o, out, "--size");
  refused("render --size -64x48" + o, out, "--size");
  refused("bench --shard 4294967296/4294967297" + o, out, "--shard");
  refused("bench --shard 3/3" + o, out, "--shard");
  refused("render --threads 100000" + o, out, "--threads");
  refused("crosscheck --threads 257" + o, out, "--threads");
  refused("render --triangles 67108864" + o, out, "--triangles"); // 2^26, once documented
  refused("render --mesh x.off --triangles 4000" + o, out, "--mesh excludes --triangles");
  refused("crosscheck --mesh x.off --scene y.toml" + o, out, "--mesh excludes --scene");
  refused("crosscheck --against embree --gl-driver softpipe" + o, out, "--gl-driver");
  refused("crosscheck --against embree,vulkan" + o, out, "--against");
  refused("bench --quick --full" + o, out, "excludes");
  refused("render --isa \"$(printf 'avx\\033[2J')\"" + o, out, "--isa: avx\\x1b[2J not in");
}

TEST_CASE("hostile: files that are not regular files, or too large", "[tools][hostile]") {
  Scratch s;
  const fs::path out = s.dir / "out";
  const std::string o = " --out \"" + out.string() + "\"";
  REQUIRE(::mkfifo((s.dir / "fifo.toml").c_str(), 0600) == 0);
  fs::create_symlink("/dev/urandom", s.dir / "random.ply");
  fs::create_directory(s.dir / "dir.json");
  const std::string big = s.write("big.toml", "");
  fs::resize_file(big, std::uintmax_t(1) << 31); // sparse
  refused("explain --site /dev/zero", out, "/dev/zero: cannot read site file: not a regular file");
  refused("render --site \"" + (s.dir / "fifo.toml").string() + "\"" + o, out,
          "not a regular file");
  refused("render --scene /dev/zero" + o, out, "not a regular file");
  refused("render --scene \"" + s.dir.string() + "\"" + o, out, "it is a directory");
  refused("render --mesh \"" + (s.dir / "random.ply").string() + "\"" + o, out,
          "not a regular file");
  refused("keystone --matrix \"" + (s.dir / "dir.json").string() + "\"" + o, out,
          "it is a directory");
  refused("explain --site \"" + big + "\"", out, "too large");
}

TEST_CASE("hostile: derived quantities are checked and blamed on their field", "[tools][hostile]") {
  Scratch s;
  const fs::path out = s.dir / "out";
  const std::string o = " --out \"" + out.string() + "\"";
  // The site file, and the line of the field at fault in it.
  auto site = [&](const std::string& name, const std::string& key, const std::string& line,
                  const std::string& field) {
    const std::string text = siteWith(key, line);
    const size_t at = text.find("\n" + key);
    const std::string path = s.write(name, text);
    const auto lineNo = std::count(text.begin(), text.begin() + static_cast<long>(at), '\n') + 2;
    return std::pair{" --site \"" + path + "\"", fmt::format("{}:{}: {}", name, lineNo, field)};
  };
  auto withOut = [&](const char* cmd) {
    return std::string(cmd) + (std::string(cmd).rfind("explain", 0) == 0 ? "" : o);
  };
  // far = 1e-300: d + far == d, the frustum's depth row infinite.
  const auto [farSite, farAt] = site("far.toml", "far", "far = 1e-300", "frustum.far");
  for (const char* cmd : {"explain", "explain --json", "render", "crosscheck", "keystone"})
    refused(withOut(cmd) + farSite, out, farAt, "the depth range is degenerate");
  // A window a nanometre wide (once an int overflow), 10 um wide (10 GB in keystone).
  const auto [w9, w9At] = site("w9.toml", "width", "width = 1e-9", "window.width");
  refused("keystone" + w9 + o, out, w9At, "must be at least 0.001 m");
  const auto [w5, w5At] = site("w5.toml", "width", "width = 1e-5", "window.width");
  refused("render" + w5 + o, out, w5At); // not projector.keystone
  const auto [thin, thinAt] = site("thin.toml", "width", "width = 0.01", "window.width");
  refused("keystone" + thin + o, out, thinAt, "the window's sides must be within a factor of 100");
  refused("explain" + site("near.toml", "far", "far = 10.0\nnear = 1e-7", "").first, out,
          "frustum.near: far / near");
  // A projector that cannot light the table: looking away, aside, whatever the mode.
  const std::string none = siteWith("keystone", "keystone = \"none\"");
  for (const auto& [name, line, text] : std::vector<std::array<std::string, 3>>{
           {"away.toml", "look_at = [0.0, -10.0, 2.6]", std::string(projection::defaultSiteText())},
           {"aside.toml", "look_at = [3.0, 0.0, 0.80]", std::string(projection::defaultSiteText())},
           {"away_none.toml", "look_at = [0.0, -10.0, 2.6]", none}}) {
    const std::string path = s.write(name, siteWith("look_at", line, text));
    for (const char* cmd : {"explain", "render", "keystone"})
      refused(withOut(cmd) + " --site \"" + path + "\"", out, name,
              "projector.look_at: the projector cannot light the table");
  }
  const auto [throwSite, throwAt] =
      site("throw.toml", "throw_ratio", "throw_ratio = 1e4", "projector.throw_ratio");
  refused("keystone" + throwSite + o, out, throwAt, "must be within [0.05, 100]");
}

TEST_CASE("hostile: messages escape and shorten what they quote", "[tools][hostile]") {
  Scratch s;
  const fs::path out = s.dir / "out";
  const std::string esc =
      refused("explain --site \"" +
                  s.write("esc.toml", siteWith("keystone", "keystone = \"\\u001b[2J\\nx\"")) + "\"",
              out, "unknown mode \"\\x1b[2J\\nx\"");
  CHECK(esc.find('\x1b') == std::string::npos);
  const std::string nul =
      refused("explain --site \"" +
                  s.write("nul.toml", siteWith("keystone", "keystone = \"a\\u0000b\"")) + "\"",
              out, "unknown mode \"a\\x00b\" (expected");
  const std::string huge =
      refused("explain --site \"" +
                  s.write("huge.toml", siteWith("keystone", "keystone = \"" +
                                                                std::string(1 << 16, 'k') + "\"")) +
                  "\"",
              out, "more bytes)");
  CHECK(huge.size() < 1000);
  // A key with an escape in it.
  refused(
      "explain --site \"" +
          s.write("key.toml", siteWith("width", "width = 0.6\n\"\\u001b]0;owned\\u0007\" = 1")) +
          "\"",
      out, "window.\\x1b]0;owned\\x07: unknown key");
}

TEST_CASE("hostile: outputs are all or nothing", "[tools][hostile]") {
  Scratch s;
  // An output name taken by a directory: nothing is renamed, no temporary file stays.
  const fs::path out = s.dir / "taken";
  fs::create_directories(out / "prim.exr");
  const testutil::Run r = testutil::rtb("render --size 64x48 --out \"" + out.string() + "\"");
  INFO(r.err);
  CHECK(r.exitCode == 2);
  CHECK_THAT(r.err, Catch::Contains("prim.exr: cannot write the output file"));
  size_t entries = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    CHECK(e.path().filename() == "prim.exr");
    ++entries;
  }
  CHECK(entries == 1);
  // An output directory that is a file.
  const std::string file = s.write("file", "x");
  refused("render --size 64x48 --out \"" + file + "/sub\"", s.dir / "never",
          "cannot create the output directory");
  refused("keystone --out \"" + file + "\"", s.dir / "never", "is not a directory");
  // Bad input found late: the directory rtb keystone would have made is not left behind.
  refused("keystone --site \"" + s.write("far.toml", siteWith("far", "far = 1e-300")) +
              "\" --out \"" + (s.dir / "a" / "b").string() + "\"",
          s.dir / "a", "frustum.far");
}

TEST_CASE("hostile: the work a scene asks for is bounded", "[tools][hostile]") {
  Scratch s;
  const fs::path out = s.dir / "out";
  const std::string o = " --out \"" + out.string() + "\"";
  std::string many;
  for (int i = 0; i < 257; ++i)
    many += "[[mesh]]\nphantom = \"liver\"\n";
  refused("render --scene \"" + s.write("many.toml", many) + "\"" + o, out,
          "mesh: at most 256 [[mesh]] tables (got 257)");
  // A mesh of 2^17 triangles drawn 129 times: past 2^24 in all, refused at the 129th.
  std::string off =
      "OFF\n" + std::to_string((1 << 17) + 2) + " " + std::to_string(1 << 17) + " 0\n";
  for (int i = 0; i < (1 << 17) + 2; ++i)
    off += fmt::format("{} {} 0\n", i % 512, i / 512);
  for (int i = 0; i < (1 << 17); ++i)
    off += fmt::format("3 {} {} {}\n", i, i + 1, i + 2);
  s.write("strip.off", off);
  std::string repeated;
  for (int i = 0; i < 129; ++i)
    repeated += "[[mesh]]\nfile = \"strip.off\"\n";
  refused("render --scene \"" + s.write("repeated.toml", repeated) + "\"" + o, out,
          "mesh[128].file: the scene draws more than 16777216 triangles");
  // The phantom at the largest budget, every object twice: refused before it is built.
  std::string twice = "phantom_triangles = 16777216\n";
  for (int k = 0; k < 2; ++k)
    for (const char* obj : {"skull", "arms", "leg_upper", "knee", "leg_lower", "chest", "spine",
                            "liver", "heart", "skin", "linen"})
      twice += fmt::format("[[mesh]]\nphantom = \"{}\"\n", obj);
  refused("render --scene \"" + s.write("twice.toml", twice) + "\"" + o, out,
          "the scene draws more than 16777216 triangles");
}

namespace {

// A site file at the edges of what the parser accepts: sizes log-uniform over every
// bound of docs/conventions.md, any orientation, a projector anywhere on the viewer's
// side pointed near the window.
std::string edgeSite(std::mt19937_64& rng, int maxResolution) {
  auto uni = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  auto logUni = [&](double lo, double hi) { return std::exp(uni(std::log(lo), std::log(hi))); };
  auto vec = [](glm::dvec3 v) { return fmt::format("[{:.17g}, {:.17g}, {:.17g}]", v.x, v.y, v.z); };
  const double width = logUni(1e-3, 50.0), height = width * logUni(0.01, 100.0);
  const glm::dvec3 centre(uni(-100, 100), uni(-100, 100), uni(-100, 100));
  const double d = logUni(1e-3, 5e3);
  const glm::dvec3 eye = centre + glm::dvec3(uni(-2, 2) * width, uni(-2, 2) * height, d);
  const glm::dvec3 projector =
      centre + glm::dvec3(uni(-1, 1) * width, uni(-1, 1) * height, logUni(1e-2, 5e3));
  const glm::dvec3 lookAt = centre + glm::dvec3(uni(-0.5, 0.5) * width, uni(-0.5, 0.5) * height, 0);
  const char* modes[] = {"exact", "paper", "paper-printed", "none"};
  std::string text = fmt::format(
      "[window]\ncentre = {}\nnormal = [0, 0, {}]\nup = [0, 1, 0]\nwidth = {:.17g}\nheight = "
      "{:.17g}\n[viewer]\neye = {}\n[frustum]\nfar = {:.17g}\n",
      vec(centre), uni(0.5, 2.0), width, height, vec(eye), logUni(1e-3, 1e4));
  if (rng() % 4 != 0)
    text += fmt::format("[projector]\nposition = {}\nlook_at = {}\nup_hint = [0, 1, 0.1]\n"
                        "throw_ratio = {:.17g}\nresolution = [{}, {}]\nkeystone = \"{}\"\n",
                        vec(projector), vec(lookAt), logUni(0.05, 100.0), 1 + rng() % maxResolution,
                        1 + rng() % maxResolution, modes[rng() % 4]);
  return text;
}

void requireFinite(const nlohmann::ordered_json& j) {
  if (j.is_number_float())
    REQUIRE(std::isfinite(j.get<double>()));
  if (j.is_structured())
    for (const auto& item : j)
      requireFinite(item);
}

} // namespace

TEST_CASE("hostile: every site the parser accepts derives finite numbers and bounded work",
          "[tools][hostile]") {
  std::mt19937_64 rng(13);
  int accepted = 0, refused = 0;
  for (int i = 0; i < 400; ++i) {
    const std::string text = edgeSite(rng, projection::kMaxResolution);
    INFO(text);
    projection::SiteProjection sp;
    try {
      sp = projection::projectSite(projection::parseSite(text, "edge.toml"));
    } catch (const projection::InputError& e) {
      ++refused;
      REQUIRE(std::string(e.what()).find('\n') == std::string::npos);
      continue;
    }
    ++accepted;
    requireFinite(rtb::explainJson(sp)); // explain --json: no NaN, no infinity
    // What rtb keystone draws and measures is bounded by the site's bounds.
    const scene::PatternMesh pattern = scene::dotPattern(sp.viewing);
    REQUIRE(pattern.columns * pattern.rows <= 7 * 799); // spacing min(side) / 8, aspect <= 100
    if (sp.projector) {
      const projection::LandingReport l =
          projection::measureLanding(sp.keystone.matrix, sp.viewing, *sp.projector);
      REQUIRE(l.samples > 0); // it lights the window
      REQUIRE_FALSE(std::isnan(l.maxMm));
    }
  }
  INFO(accepted << " accepted, " << refused << " refused");
  CHECK(accepted > 100);
  CHECK(refused > 10);
}

TEST_CASE("hostile: rtb keystone and crosscheck on accepted edge sites stay within memory",
          "[tools][hostile]") {
  Scratch s;
  std::mt19937_64 rng(7);
  int runs = 0;
  while (runs < 2) {
    const std::string text = edgeSite(rng, 96);
    try {
      const auto sp = projection::projectSite(projection::parseSite(text, "edge.toml"));
      if (!sp.projector)
        continue;
    } catch (const projection::InputError&) {
      continue;
    }
    const std::string site = s.write(fmt::format("edge{}.toml", runs), text);
    const std::string out = (s.dir / fmt::format("o{}", runs)).string();
    for (const char* cmd : {"keystone", "crosscheck --against embree --size 96x64"}) {
      const testutil::Run r =
          testutil::rtb(fmt::format("{} --site \"{}\" --out \"{}\"", cmd, site, out));
      INFO(cmd << "\n" << text << "\n" << r.err);
      CHECK((r.exitCode == 0 || r.exitCode == 1)); // a verdict, not a crash or bad input
      rusage u{};
      REQUIRE(::getrusage(RUSAGE_CHILDREN, &u) == 0);
      CHECK(u.ru_maxrss < 4L * 1024 * 1024); // KiB: under 4 GiB (ASan included)
    }
    ++runs;
  }
}

TEST_CASE("hostile: a run stopped by a signal leaves no temporary files", "[tools][hostile]") {
  Scratch s;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    const fs::path dir = s.dir / "made" / fmt::format("by{}", sig);
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) { // a run that has written part of its outputs when it is stopped
      rtb::Outputs out(dir);
      std::FILE* f = std::fopen(out.temp("color.png").c_str(), "w");
      std::fputs("partial", f);
      std::fclose(f);
      out.temp("depth.exr"); // named, not yet written
      std::raise(sig);
      std::_Exit(0); // not reached: the signal ends the process
    }
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == sig);
    CHECK_FALSE(fs::exists(dir)); // the temporary file and the directories made for it
  }
  CHECK_FALSE(fs::exists(s.dir / "made"));
}
