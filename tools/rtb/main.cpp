// rtb: the software rasteriser research testbed's command line.
//
// Exit codes: 0 success; 2 bad input (one line on stderr naming the file, the field
// or line, and what is wrong; nothing written to stdout or to files).
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <rtb/explain.h>
#include <rtb/render.h>

#include <projection/errors.h>
#include <projection/site.h>
#include <raster/framebuffer.h>
#include <raster/isa.h>

namespace {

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
  }
  return 0;
}
