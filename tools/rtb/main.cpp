// rtb: the software rasteriser research testbed's command line.
//
// Exit codes: 0 success; 1 a check failed (rtb crosscheck, rtb keystone) or an oracle could
// not run;
// 2 bad input (one line on stderr naming the file, the field or line, and what is wrong;
// nothing written to stdout or to files).
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <rtb/bench.h>
#include <rtb/crosscheck.h>
#include <rtb/explain.h>
#include <rtb/keystone.h>
#include <rtb/render.h>

#include <projection/errors.h>
#include <projection/site.h>
#include <raster/framebuffer.h>
#include <raster/isa.h>
#include <scene/image_io.h>
#include <scene/phantom.h>

namespace {

constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

raster::Isa parseIsaOption(const std::string& name) {
  const auto isa = raster::parseIsa(name);
  if (!isa)
    throw UsageError("--isa " + name + ": unknown (expected scalar, sse4, avx2, avx512 or best)");
  if (!raster::isaSupported(*isa)) {
    std::string have;
    for (raster::Isa i : raster::supportedIsas())
      have += (have.empty() ? "" : ", ") + std::string(raster::toString(i));
    throw UsageError("--isa " + name + ": this CPU does not support it (it has: " + have + ")");
  }
  return *isa;
}

void parseSize(const std::string& text, int& width, int& height) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || x != 'x')
    throw UsageError("--size " + text + ": expected WIDTHxHEIGHT, such as 1024x768");
  if (w < 1 || h < 1 || w > raster::kMaxTargetSize || h > raster::kMaxTargetSize)
    throw UsageError(
        fmt::format("--size {}: each side must be within [1, {}]", text, raster::kMaxTargetSize));
  width = w;
  height = h;
}

projection::Site siteFrom(const std::string& path) {
  return path.empty() ? projection::defaultSite() : projection::loadSite(path);
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"rtb: software rasteriser research testbed", "rtb"};
  app.require_subcommand(1);

  std::string sitePath;
  bool asJson = false;
  CLI::App* explain = app.add_subcommand(
      "explain", "Every quantity of section 3.1 and the final matrices, for a site");
  explain->add_option("--site", sitePath,
                      "Site file (TOML); default: the built-in sites/gustavianum.toml");
  explain->add_flag("--json", asJson, "Print JSON instead of the text worksheet");

  rtb::RenderRequest render;
  std::string size, isa = "best";
  CLI::App* renderCmd = app.add_subcommand("render", "Render a mesh in a site with the rasteriser");
  renderCmd->add_option("--site", render.site,
                        "Site file (TOML); default: the built-in sites/gustavianum.toml");
  renderCmd->add_option("--mesh", render.mesh,
                        "Mesh file (OBJ, OFF, PLY, STL); default: the phantom, linen half peeled");
  renderCmd->add_option("--scene", render.scene, "Scene file (TOML; see docs/scene.md)");
  renderCmd->add_option("--out", render.outDir, "Output directory (default: out)");
  renderCmd->add_option("--size", size,
                        "Image size WxH (default: the projector's resolution, else 1024x768)");
  renderCmd->add_option("--isa", isa, "scalar, sse4, avx2, avx512 or best (default)");
  renderCmd->add_option("--threads", render.threads, "Threads (default 0: all cores)")
      ->check(CLI::NonNegativeNumber);
  renderCmd
      ->add_option("--triangles", render.phantomTriangles,
                   "Generate the phantom with about this many triangles (default: the "
                   "scene's, 124355)")
      ->check(CLI::Range(uint64_t(64), uint64_t(1) << 26));

  rtb::CrosscheckRequest cross;
  std::string crossSize, crossIsa = "best", against = "embree,gl", driver = "llvmpipe";
  bool crossJson = false;
  CLI::App* crossCmd = app.add_subcommand(
      "crosscheck", "Render with ours, Embree and OpenGL and compare them (docs/crosscheck.md)");
  crossCmd->add_option("--site", cross.site,
                       "Site file (TOML); default: the scene's, else the built-in default");
  crossCmd->add_option("--mesh", cross.mesh, "Mesh file (OBJ, OFF, PLY, STL)");
  crossCmd->add_option("--scene", cross.scene,
                       "Scene file (TOML); default: the built-in default scene");
  crossCmd->add_option("--against", against, "Oracles, comma separated: embree, gl (default both)");
  crossCmd->add_option("--gl-driver", driver, "Mesa driver for gl: llvmpipe (default) or softpipe");
  crossCmd->add_option("--out", cross.outDir, "Output directory (default: out/crosscheck)");
  crossCmd->add_option("--size", crossSize, "Image size WxH (default: the projector's)");
  crossCmd->add_option("--isa", crossIsa, "Our rasteriser's ISA (default best)");
  crossCmd->add_option("--threads", cross.threads, "Our rasteriser's threads (default all)")
      ->check(CLI::NonNegativeNumber);
  crossCmd
      ->add_option("--triangles", cross.phantomTriangles,
                   "Generate the phantom with about this many triangles")
      ->check(CLI::Range(uint64_t(64), uint64_t(1) << 26));
  crossCmd->add_flag("--json", crossJson, "Print crosscheck.json on standard output");

  rtb::BenchRequest benchReq;
  bool quick = false, headlineOnly = false, full = false, noProgress = false;
  std::string shardText;
  CLI::App* benchCmd = app.add_subcommand(
      "bench", "Benchmark sweeps: ours next to llvmpipe, softpipe and Embree (docs/benchmarks.md)");
  benchCmd->add_flag("--quick", quick, "The quick sweep (the default; under a minute)");
  benchCmd->add_flag("--headline", headlineOnly, "Only the headline: the paper's scene");
  benchCmd->add_flag("--full", full, "The full sweep of docs/benchmarks.md");
  benchCmd->add_option("--out", benchReq.outDir, "Output directory (default: out/bench)");
  benchCmd->add_option("--frames", benchReq.frames, "Timed frames per configuration")
      ->check(CLI::Range(1, 1000));
  benchCmd->add_option("--warmup", benchReq.warmup, "Warm-up frames per configuration")
      ->check(CLI::Range(0, 100));
  benchCmd
      ->add_option("--lead-in", benchReq.leadIn,
                   "Untimed frames right before each timed frame (default 1; 0: timed frames "
                   "start after the pause, their threads asleep)")
      ->check(CLI::Range(0, 100));
  benchCmd
      ->add_option("--max-triangles", benchReq.maxTriangles,
                   "Cap every triangle budget (small runs)")
      ->check(CLI::Range(uint64_t(64), uint64_t(1) << 26));
  benchCmd->add_option("--shard", shardText, "Run slice i of n of the sweep (i/n, 0 <= i < n)");
  benchCmd->add_flag("--no-progress", noProgress, "No progress bar");

  rtb::KeystoneRequest keystone;
  bool keystoneJson = false;
  CLI::App* keystoneCmd = app.add_subcommand(
      "keystone",
      "Check where the projector lands the image, per keystone mode (docs/keystone.md)");
  keystoneCmd->add_option("--site", keystone.site, "Site file (TOML); default: the built-in one");
  keystoneCmd->add_option("--matrix", keystone.matrix,
                          "Your own keystone matrix to check: JSON {\"matrix\": [4 rows of 4]}");
  keystoneCmd->add_option("--out", keystone.outDir, "Output directory (default: out/keystone)");
  keystoneCmd->add_flag("--json", keystoneJson, "Print keystone.json on standard output");

  std::string textureOut = "linen.png";
  int textureSize = 256;
  CLI::App* textureCmd =
      app.add_subcommand("texture", "Write the linen's woven texture as an image (OpenImageIO)");
  textureCmd->add_option("--out", textureOut, "Image file (default: linen.png)");
  textureCmd->add_option("--size", textureSize, "Width and height, a power of two (default 256)")
      ->check(CLI::IsMember({16, 32, 64, 128, 256, 512, 1024, 2048}));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "rtb: " << e.what() << " (see rtb --help)\n";
    return kExitBadInput;
  }

  try {
    if (renderCmd->parsed()) {
      if (!render.scene.empty() && !render.mesh.empty())
        throw UsageError("--scene and --mesh: give one of them");
      render.isa = parseIsaOption(isa);
      if (!size.empty())
        parseSize(size, render.width, render.height);
      const rtb::RenderResult r = rtb::runRender(render);
      std::cout << r.summary << "\n";
    }
    if (crossCmd->parsed()) {
      if (!cross.scene.empty() && !cross.mesh.empty())
        throw UsageError("--scene and --mesh: give one of them");
      cross.isa = parseIsaOption(crossIsa);
      if (!crossSize.empty())
        parseSize(crossSize, cross.width, cross.height);
      cross.embree = cross.gl = false;
      for (size_t start = 0; start <= against.size();) {
        const size_t end = std::min(against.find(',', start), against.size());
        const std::string name = against.substr(start, end - start);
        if (name == "embree")
          cross.embree = true;
        else if (name == "gl")
          cross.gl = true;
        else
          throw UsageError("--against " + against + ": unknown oracle '" + name +
                           "' (expected embree, gl or both)");
        start = end + 1;
      }
      if (driver == "llvmpipe" || driver == "softpipe")
        cross.glDriver =
            driver == "llvmpipe" ? reference::GlDriver::Llvmpipe : reference::GlDriver::Softpipe;
      else
        throw UsageError("--gl-driver " + driver + ": expected llvmpipe or softpipe");
      const rtb::CrosscheckResult r = rtb::runCrosscheck(cross);
      std::cout << (crossJson ? r.report.dump(2) : r.summary) << "\n";
      if (!r.ok)
        return kExitFailed;
    }
    if (keystoneCmd->parsed()) {
      const rtb::KeystoneResult r = rtb::runKeystone(keystone);
      std::cout << (keystoneJson ? r.report.dump(2) : r.summary) << "\n";
      if (!r.ok)
        return kExitFailed;
    }
    if (benchCmd->parsed()) {
      if (int(quick) + int(headlineOnly) + int(full) > 1)
        throw UsageError("--quick, --headline, --full: give one of them");
      benchReq.sweep = full ? "full" : headlineOnly ? "headline" : "quick";
      if (!shardText.empty()) {
        int i = -1, n = 0;
        char slash = 0, rest = 0;
        if (std::sscanf(shardText.c_str(), "%d%c%d%c", &i, &slash, &n, &rest) != 3 ||
            slash != '/' || n < 1 || i < 0 || i >= n)
          throw UsageError("--shard " + shardText + ": expected i/n with 0 <= i < n, such as 0/4");
        benchReq.shardIndex = i;
        benchReq.shardCount = n;
      }
      benchReq.progress = !noProgress;
      std::cout << rtb::runBench(benchReq) << "\n";
    }
    if (textureCmd->parsed()) {
      const std::vector<uint32_t> t = scene::wovenTexture(textureSize);
      std::vector<uint8_t> rgba(t.size() * 4);
      for (int y = 0; y < textureSize; ++y) // rows bottom-up in memory, top-down in files
        for (int x = 0; x < textureSize; ++x)
          for (int k = 0; k < 4; ++k)
            rgba[(static_cast<size_t>(textureSize - 1 - y) * textureSize + x) * 4 + k] =
                static_cast<uint8_t>(t[static_cast<size_t>(y) * textureSize + x] >> (8 * k));
      try {
        scene::writeRgba8(textureOut, textureSize, textureSize, rgba);
      } catch (const std::exception& e) {
        throw UsageError(e.what());
      }
      std::cout << "rtb texture: wrote " << textureOut << "\n";
    }
    if (explain->parsed()) {
      const projection::SiteProjection sp = projection::projectSite(siteFrom(sitePath));
      // Everything is computed before anything is written.
      const std::string out = asJson ? rtb::explainJson(sp).dump(2) + "\n" : rtb::explainText(sp);
      std::fwrite(out.data(), 1, out.size(), stdout);
    }
  } catch (const projection::InputError& e) {
    std::cerr << "rtb: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const UsageError& e) {
    std::cerr << "rtb: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::runtime_error& e) {
    // Not the input: an oracle or the machine (no EGL device, Embree failing).
    std::cerr << "rtb " << app.get_subcommands().front()->get_name() << ": " << e.what() << "\n";
    return kExitFailed;
  }
  return 0;
}
