// rtb: the software rasteriser research testbed's command line.
//
// Exit codes: 0 success; 1 a check failed (rtb crosscheck, rtb keystone) or an oracle could
// not run;
// 2 bad input (one line on stderr naming the file, the field or line, and what is wrong;
// nothing written to stdout or to files).
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <CLI/CLI.hpp>
#include <figures/canvas.h>
#include <fmt/format.h>
#include <rtb/bench.h>
#include <rtb/crosscheck.h>
#include <rtb/explain.h>
#include <rtb/figure.h>
#include <rtb/installation.h>
#include <rtb/keystone.h>
#include <rtb/lod.h>
#include <rtb/phantom.h>
#include <rtb/render.h>
#include <rtb/template.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <projection/errors.h>
#include <projection/input.h>
#include <projection/site.h>
#include <raster/framebuffer.h>
#include <raster/isa.h>
#include <raster/pipeline.h>
#include <reference/gl.h>
#include <scene/image_io.h>
#include <scene/phantom.h>
#include <scene/scene_file.h>

namespace {

constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int64_t kMaxShards = 1 << 20;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One line on standard error, whatever the message holds (values from the command line
// and files are escaped and shortened).
void report(const std::string& prefix, const std::string& message) {
  std::cerr << prefix << projection::printable(message, 800) << "\n";
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// "A<sep>B": two decimal integers, each in [lo, hi], and nothing else. Parsed with range
// checks (no wrapping: 4294967360x48 is out of range, not 64x48).
std::optional<std::pair<int64_t, int64_t>> parsePair(std::string_view text, char sep, int64_t lo,
                                                     int64_t hi) {
  const size_t at = text.find(sep);
  if (at == std::string_view::npos)
    return std::nullopt;
  int64_t v[2] = {0, 0};
  const std::string_view part[2] = {text.substr(0, at), text.substr(at + 1)};
  for (int k = 0; k < 2; ++k) {
    const char* end = part[k].data() + part[k].size();
    const auto [p, ec] = std::from_chars(part[k].data(), end, v[k]);
    if (part[k].empty() || ec != std::errc() || p != end || v[k] < lo || v[k] > hi)
      return std::nullopt;
  }
  return std::pair{v[0], v[1]};
}

void parseSize(const std::string& text, int& width, int& height) {
  const auto wh = parsePair(text, 'x', 1, raster::kMaxTargetSize);
  if (!wh)
    throw UsageError(fmt::format("--size {}: expected WIDTHxHEIGHT, each side an integer within "
                                 "[1, {}], such as 1024x768",
                                 projection::quote(text), raster::kMaxTargetSize));
  width = static_cast<int>(wh->first);
  height = static_cast<int>(wh->second);
}

// What render and crosscheck share: the inputs of the frame, its size, our rasteriser's
// ISA and threads. Checks what needs more than one option after parsing (finish()).
class FrameOptions {
public:
  FrameOptions(CLI::App* cmd, rtb::FrameRequest& f, const std::string& siteHelp)
      : f_(f), cmd_(cmd) {
    CLI::Option_group* in = cmd->add_option_group("Frame", "What is drawn, and how");
    in->add_option("--site", f.site, siteHelp);
    CLI::Option* mesh =
        in->add_option("--mesh", f.mesh,
                       "Mesh file (OBJ, OFF, PLY, STL) drawn alone; default: the phantom, linen "
                       "half peeled");
    in->add_option("--scene", f.scene, "Scene file (TOML; see docs/scene.md)")->excludes(mesh);
    in->add_option("--size", size_, "Image size WxH (default: the projector's, else 1024x768)");
    in->add_option("--isa", isa_,
                   "Our rasteriser's SIMD target: scalar, sse4, avx2, avx512 or best (default)")
        ->check(CLI::IsMember({"scalar", "sse4", "avx2", "avx512", "best"}, CLI::ignore_case));
    in->add_option("--threads", f.threads,
                   fmt::format("Our rasteriser's threads, at most {} (default 0: all cores)",
                               raster::kMaxThreads))
        ->check(CLI::Range(0, raster::kMaxThreads));
    in->add_option("--triangles", f.phantomTriangles,
                   fmt::format("Generate the phantom with about this many triangles, within [{}, "
                               "{}] (default: the scene's, 124355)",
                               scene::kMinPhantomTriangles, scene::kMaxPhantomTriangles))
        ->check(CLI::Range(scene::kMinPhantomTriangles, scene::kMaxPhantomTriangles))
        ->excludes(mesh);
    addLodOptions(in, f, mesh);
  }
  // --lod-triangles and --target-fps (adaptive detail, docs/adaptive.md).
  static void addLodOptions(CLI::Option_group* in, rtb::FrameRequest& f, CLI::Option* mesh) {
    CLI::Option* lod =
        in->add_option("--lod-triangles", f.lodTriangles,
                       "Draw the linen at this level of detail (triangles; re-projected)")
            ->check(CLI::Range(uint64_t(4), scene::kMaxSceneTriangles));
    CLI::Option* fps = in->add_option("--target-fps", f.targetFps,
                                      "Choose the linen's level at start-up for this frame rate, "
                                      "timed on this host (docs/adaptive.md)")
                           ->check(CLI::Range(0.0, scene::kMaxTargetFps))
                           ->excludes(lod);
    if (mesh) {
      lod->excludes(mesh);
      fps->excludes(mesh);
    }
  }
  void finish() {
    f_.isa = raster::parseIsa(lower(isa_)).value(); // IsMember above let only the names by
    if (!raster::isaSupported(f_.isa)) {
      std::string have;
      for (raster::Isa i : raster::supportedIsas())
        have += (have.empty() ? "" : ", ") + std::string(raster::toString(i));
      throw UsageError(fmt::format("--isa {}: this CPU does not support it (it has: {})",
                                   raster::toString(f_.isa), have));
    }
    if (!size_.empty())
      parseSize(size_, f_.width, f_.height);
    if (f_.targetFps < 0.0 || (f_.targetFps == 0.0 && targetGiven()))
      throw UsageError(
          fmt::format("--target-fps {:g}: must be above 0 (frames per second)", f_.targetFps));
  }
  bool targetGiven() const { return cmd_->get_option("--target-fps")->count() > 0; }

private:
  rtb::FrameRequest& f_;
  CLI::App* cmd_;
  std::string size_, isa_ = "best";
};

projection::Site siteFrom(const std::string& path,
                          std::span<const projection::SiteOverride> set = {}) {
  return path.empty() ? projection::defaultSite(set) : projection::loadSite(path, set);
}

// More threads than cores when asked for: a Rasterizer leaves TBB's process-wide limit to
// its caller (raster/pipeline.h). Holds for the caller's scope.
std::optional<tbb::global_control> allowThreads(int threads) {
  std::optional<tbb::global_control> parallelism;
  if (threads > tbb::info::default_concurrency())
    parallelism.emplace(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  return parallelism;
}

// A sub-command: its options are added to the program, and run() gives the exit code.
// Each keeps its option values in state of its own, shared with run().
struct Command {
  CLI::App* app;
  std::function<int()> run;
};

Command addExplain(CLI::App& app) {
  struct State {
    std::string site;
    std::vector<std::string> set;
    std::string convention = "gl";
    bool json = false;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand(
      "explain", "Every quantity of section 3.1 and the final matrices, for a site");
  cmd->add_option("--site", st->site,
                  "Site file (TOML); default: the built-in sites/gustavianum.toml");
  cmd->add_option("--set", st->set,
                  "TABLE.KEY=VALUE: a site field, a TOML value, as if the file said it "
                  "(--set viewer.eye=[0.3,-2,2.5]); repeatable")
      ->allow_extra_args(false);
  cmd->add_option("--convention", st->convention,
                  "gl | d3d | vulkan | reversed-z: clip_from_world (and section 5) in that "
                  "depth convention (default gl)")
      ->check(CLI::IsMember({"gl", "d3d", "vulkan", "reversed-z"}));
  cmd->add_flag("--json", st->json, "Print JSON instead of the text worksheet");
  return {cmd, [st] {
            const projection::Convention convention =
                projection::parseConvention(st->convention).value();
            std::vector<projection::SiteOverride> set;
            for (const std::string& s : st->set)
              set.push_back(projection::parseSiteOverride(s));
            const projection::SiteProjection sp = projection::projectSite(siteFrom(st->site, set));
            // Everything is computed before anything is written.
            const std::string out = st->json ? rtb::explainJson(sp, convention).dump(2) + "\n"
                                             : rtb::explainText(sp, convention);
            std::fwrite(out.data(), 1, out.size(), stdout);
            return 0;
          }};
}

Command addRender(CLI::App& app) {
  struct State {
    rtb::RenderRequest request;
    std::optional<FrameOptions> frame;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand("render", "Render a mesh in a site with the rasteriser");
  st->frame.emplace(cmd, st->request.frame,
                    "Site file (TOML); default: the scene's, else the built-in "
                    "sites/gustavianum.toml");
  cmd->add_option("--out", st->request.outDir, "Output directory (default: out)");
  cmd->add_flag("--stereo", st->request.stereo,
                "Also each eye of the stereo pair (viewer.eye_separation apart, the same "
                "projector's keystone): color_left.png, color_right.png");
  return {cmd, [st] {
            st->frame->finish();
            const auto parallelism = allowThreads(st->request.frame.threads);
            std::cout << rtb::runRender(st->request).summary << "\n";
            return 0;
          }};
}

Command addCrosscheck(CLI::App& app) {
  struct State {
    rtb::CrosscheckRequest request;
    std::optional<FrameOptions> frame;
    std::vector<std::string> against = {"embree", "gl"};
    std::string driver = "llvmpipe";
    CLI::Option* driverOption = nullptr;
    bool json = false;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand(
      "crosscheck", "Render with ours, Embree and OpenGL and compare them (docs/crosscheck.md)");
  st->frame.emplace(cmd, st->request.frame,
                    "Site file (TOML); default: the scene's, else the built-in default");
  cmd->add_option("--against", st->against, "Oracles, comma separated: embree, gl (default both)")
      ->delimiter(',')
      ->check(CLI::IsMember({"embree", "gl"}));
  st->driverOption =
      cmd->add_option("--gl-driver", st->driver,
                      "Mesa driver for the gl oracle: llvmpipe (default) or softpipe")
          ->check(CLI::IsMember({"llvmpipe", "softpipe"}, CLI::ignore_case));
  cmd->add_option("--out", st->request.outDir, "Output directory (default: out/crosscheck)");
  cmd->add_flag("--json", st->json, "Print crosscheck.json on standard output");
  return {cmd, [st] {
            st->frame->finish();
            rtb::CrosscheckRequest& r = st->request;
            auto has = [&](const char* name) {
              return std::find(st->against.begin(), st->against.end(), name) != st->against.end();
            };
            r.embree = has("embree");
            r.gl = has("gl");
            r.glDriver = lower(st->driver) == "softpipe" ? reference::GlDriver::Softpipe
                                                         : reference::GlDriver::Llvmpipe;
            if (st->driverOption->count() > 0 && !r.gl)
              throw UsageError("--gl-driver: only for the gl oracle, and --against leaves it out");
            const auto parallelism = allowThreads(r.frame.threads);
            const rtb::CrosscheckResult result = rtb::runCrosscheck(r);
            std::cout << (st->json ? result.report.dump(2) : result.summary) << "\n";
            return result.ok ? 0 : kExitFailed;
          }};
}

Command addBench(CLI::App& app) {
  struct State {
    rtb::BenchRequest request;
    bool quick = false, headline = false, full = false, adaptive = false, amdahl = false,
         noProgress = false;
    std::string shard;
  };
  auto st = std::make_shared<State>();
  rtb::BenchRequest& r = st->request;
  CLI::App* cmd = app.add_subcommand(
      "bench", "Benchmark sweeps: ours next to llvmpipe, softpipe and Embree (docs/benchmarks.md)");
  CLI::Option* quick =
      cmd->add_flag("--quick", st->quick, "The quick sweep (the default; under a minute)");
  CLI::Option* headline =
      cmd->add_flag("--headline", st->headline, "Only the headline: the paper's scene")
          ->excludes(quick);
  CLI::Option* full = cmd->add_flag("--full", st->full, "The full sweep of docs/benchmarks.md")
                          ->excludes(quick)
                          ->excludes(headline);
  cmd->add_flag("--adaptive", st->adaptive,
                "Adaptive detail: the linen's levels, textured and not, ours and llvmpipe "
                "(docs/adaptive.md)")
      ->excludes(quick)
      ->excludes(headline)
      ->excludes(full);
  CLI::Option* amdahl =
      cmd->add_flag(
             "--amdahl", st->amdahl,
             "Where more cores stop helping: ours' stages on one thread, profiled, projected "
             "to 2 .. 64 cores (amdahl.json)")
          ->excludes(quick)
          ->excludes(headline)
          ->excludes(full)
          ->excludes("--adaptive");
  cmd->add_option("--out", r.outDir, "Output directory (default: out/bench)");
  cmd->add_option("--frames", r.frames, "Timed frames per configuration")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--warmup", r.warmup, "Warm-up frames per configuration")
      ->check(CLI::Range(0, 100));
  cmd->add_option("--lead-in", r.leadIn,
                  "Untimed frames right before each timed frame (default 1; 0: timed frames "
                  "start after the pause, their threads asleep)")
      ->check(CLI::Range(0, 100));
  cmd->add_option("--lead-in-ms", r.leadInMs,
                  "And lead-in frames until this many milliseconds of them are drawn (default "
                  "100; 0: the --lead-in count alone)")
      ->check(CLI::Range(0, 10000));
  cmd->add_option("--max-triangles", r.maxTriangles, "Cap every triangle budget (small runs)")
      ->check(CLI::Range(scene::kMinPhantomTriangles, scene::kMaxPhantomTriangles));
  cmd->add_option("--shard", st->shard, "Run slice i of n of the sweep (i/n, 0 <= i < n)")
      ->excludes(amdahl); // --amdahl measures two frames, not a sweep to slice
  cmd->add_flag("--no-progress", st->noProgress, "No progress bar");
  return {cmd, [st] {
            rtb::BenchRequest& req = st->request;
            req.sweep = st->full       ? "full"
                        : st->headline ? "headline"
                        : st->adaptive ? "adaptive"
                        : st->amdahl   ? "amdahl"
                                       : "quick";
            if (!st->shard.empty()) {
              const auto in = parsePair(st->shard, '/', 0, kMaxShards);
              if (!in || in->second < 1 || in->first >= in->second)
                throw UsageError(
                    fmt::format("--shard {}: expected i/n with 0 <= i < n <= {}, such as 0/4",
                                projection::quote(st->shard), kMaxShards));
              req.shardIndex = static_cast<int>(in->first);
              req.shardCount = static_cast<int>(in->second);
            }
            req.progress = !st->noProgress;
            std::cout << rtb::runBench(req) << "\n";
            return 0;
          }};
}

Command addKeystone(CLI::App& app) {
  struct State {
    rtb::KeystoneRequest request;
    bool json = false;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand(
      "keystone",
      "Check where the projector lands the image, per keystone mode (docs/keystone.md)");
  cmd->add_option("--site", st->request.site, "Site file (TOML); default: the built-in one");
  cmd->add_option("--matrix", st->request.matrix,
                  "Your own keystone matrix to check: JSON {\"matrix\": [4 rows of 4]}");
  cmd->add_option("--out", st->request.outDir, "Output directory (default: out/keystone)");
  cmd->add_flag("--json", st->json, "Print keystone.json on standard output");
  return {cmd, [st] {
            const rtb::KeystoneResult r = rtb::runKeystone(st->request);
            std::cout << (st->json ? r.report.dump(2) : r.summary) << "\n";
            return r.ok ? 0 : kExitFailed;
          }};
}

Command addLod(CLI::App& app) {
  struct State {
    rtb::LodRequest request;
    bool json = false, noCalibration = false;
    std::string isa = "best";
    CLI::Option* fps = nullptr;
  };
  auto st = std::make_shared<State>();
  rtb::LodRequest& r = st->request;
  CLI::App* cmd = app.add_subcommand(
      "lod", "Adaptive detail measured: levels, texture re-projection, calibration, the level for "
             "a frame rate (docs/adaptive.md)");
  cmd->add_option("--site", r.frame.site, "Site file (TOML); default: the scene's, else built-in");
  cmd->add_option("--scene", r.frame.scene, "Scene file (TOML) with the phantom's linen");
  st->fps = cmd->add_option("--target-fps", r.targetFps,
                            "The frame rate to choose the level for (default 23, the paper's)")
                ->check(CLI::Range(0.0, scene::kMaxTargetFps));
  cmd->add_option("--isa", st->isa, "Our rasteriser's SIMD target for the timings")
      ->check(CLI::IsMember({"scalar", "sse4", "avx2", "avx512", "best"}, CLI::ignore_case));
  cmd->add_option("--threads", r.frame.threads, "Our rasteriser's threads (default 0: all)")
      ->check(CLI::Range(0, raster::kMaxThreads));
  cmd->add_option("--cameras", r.cameras,
                  "Camera file (TOML, as rtb phantom writes): re-project with it and start the "
                  "calibration from it");
  cmd->add_option("--out", r.outDir, "Output directory (default: out/lod)");
  cmd->add_flag("--json", st->json, "Print lod.json on standard output");
  cmd->add_flag("--no-calibration", st->noCalibration, "Leave out the camera calibration");
  return {cmd, [st] {
            rtb::LodRequest& req = st->request;
            if (st->fps->count() > 0 && !(req.targetFps > 0.0))
              throw UsageError(fmt::format("--target-fps {:g}: must be above 0 (frames per second)",
                                           req.targetFps));
            req.frame.isa = raster::parseIsa(lower(st->isa)).value();
            if (!raster::isaSupported(req.frame.isa))
              throw UsageError(fmt::format("--isa {}: this CPU does not support it",
                                           raster::toString(req.frame.isa)));
            req.calibrate = !st->noCalibration;
            const auto parallelism = allowThreads(req.frame.threads);
            const rtb::LodResult result = rtb::runLod(req);
            std::cout << (st->json ? result.report.dump(2) : result.summary) << "\n";
            return 0;
          }};
}

Command addTexture(CLI::App& app) {
  struct State {
    std::string out = "linen.png";
    int size = 256;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd =
      app.add_subcommand("texture", "Write the linen's woven texture as an image (OpenImageIO)");
  cmd->add_option("--out", st->out, "Image file (default: linen.png)");
  cmd->add_option("--size", st->size, "Width and height, a power of two (default 256)")
      ->check(CLI::IsMember({16, 32, 64, 128, 256, 512, 1024, 2048}));
  return {cmd, [st] {
            const int n = st->size;
            const std::vector<uint32_t> t = scene::wovenTexture(n);
            std::vector<uint8_t> rgba(t.size() * 4);
            for (size_t i = 0; i < t.size(); ++i) // rows bottom-up, as image_io takes them
              for (int k = 0; k < 4; ++k)
                rgba[i * 4 + k] = static_cast<uint8_t>(t[i] >> (8 * k));
            try {
              scene::writeRgba8(st->out, n, n, rgba);
            } catch (const std::exception& e) {
              throw UsageError(e.what());
            }
            std::cout << "rtb texture: wrote " << st->out << "\n";
            return 0;
          }};
}

Command addPhantom(CLI::App& app) {
  auto req = std::make_shared<rtb::PhantomRequest>();
  CLI::App* cmd = app.add_subcommand(
      "phantom", "Build the mummy from its CT scan (or a labelled volume) and write it out");
  cmd->add_option("--out", req->out, "Output directory (default: phantom)");
  cmd->add_option("--volume", req->volume,
                  "A labelled volume (NRRD with 3D Slicer's segment fields) to build from");
  cmd->add_option("--triangles", req->triangles, "Triangle budget (default: Table 1's 124355)")
      ->check(CLI::Range(scene::kMinPhantomTriangles, scene::kMaxPhantomTriangles));
  return {cmd, [req] {
            std::cout << rtb::runPhantom(*req).summary << "\n";
            return 0;
          }};
}

Command addTemplate(CLI::App& app) {
  auto req = std::make_shared<rtb::TemplateRequest>();
  CLI::App* cmd = app.add_subcommand(
      "template", "Draw the digitiser template to print and affix to the tablet (paper Fig. 8)");
  cmd->add_option("--template", req->templateFile,
                  "Template file (TOML); default: the built-in templates/gustavianum.toml");
  cmd->add_option("--site", req->site,
                  "Site file whose table the gallery map shows; default: the built-in site");
  cmd->add_option("--out", req->out,
                  "The sheet: .pdf, .svg or .png (default: template.pdf, none with --json alone)");
  cmd->add_option("--dpi", req->dpi, "Resolution of a PNG sheet (default 150)");
  cmd->add_flag("--json", req->json, "Print the icons as JSON (millimetres on the sheet)");
  return {cmd, [req] {
            if (req->out.empty() && !req->json)
              req->out = "template.pdf";
            std::cout << rtb::runTemplate(*req) << "\n";
            return 0;
          }};
}

Command addFigure(CLI::App& app) {
  auto req = std::make_shared<rtb::FigureRequest>();
  CLI::App* cmd = app.add_subcommand(
      "figure",
      "Figures of a site's set-up (overview, side view, pre-warp, depth) as SVG, PDF, PNG");
  cmd->add_option("--site", req->site,
                  "Site file (TOML); default: the built-in sites/gustavianum.toml");
  cmd->add_option("--set", req->set,
                  "TABLE.KEY=VALUE: a site field, as rtb explain --set takes it; repeatable")
      ->allow_extra_args(false);
  cmd->add_option("--out", req->out, "Output directory (default: out)");
  cmd->add_option("--row", req->row,
                  "Projector image row of the depth figure, 0 at the bottom (default: the middle)");
  cmd->add_option("--dpi", req->dpi, "Resolution of the PNGs (default 150)");
  return {cmd, [req] {
            std::cout << rtb::runFigure(*req);
            return 0;
          }};
}

Command addInstallation(CLI::App& app) {
  struct State {
    rtb::InstallationRequest request;
    std::string size, isa = "best", tracker, stereo;
    bool noOverlay = false;
  };
  auto st = std::make_shared<State>();
  installation::AppOptions& a = st->request.app;
  CLI::App* cmd = app.add_subcommand(
      "installation", "The live installation: the projector image and the template, in windows");
  cmd->add_option("--scene", a.live.sceneFile, "Scene file (TOML); default: the built-in scene");
  cmd->add_option("--site", a.live.siteFile,
                  "Site file (TOML); default: the scene's, else the built-in default");
  cmd->add_option("--template", a.live.templateFile,
                  "Template file (TOML); default: the built-in templates/gustavianum.toml");
  cmd->add_option("--target-fps", a.live.targetFps,
                  "Choose the linen's level at start-up for this frame rate (docs/adaptive.md)")
      ->check(CLI::Range(0.0, scene::kMaxTargetFps));
  cmd->add_option("--size", st->size, "Projector image WxH (default: the projector's)");
  cmd->add_option("--isa", st->isa, "Our rasteriser's SIMD target (default best)")
      ->check(CLI::IsMember({"scalar", "sse4", "avx2", "avx512", "best"}, CLI::ignore_case));
  cmd->add_option("--threads", a.live.raster.threads, "Our rasteriser's threads (0: all cores)")
      ->check(CLI::Range(0, raster::kMaxThreads));
  cmd->add_option("--script", st->request.script,
                  "Pen samples, JSON lines {\"t\", \"x_mm\", \"y_mm\", \"down\"}, fed as the "
                  "pointer's events");
  cmd->add_option("--soak", a.soak,
                  "Random strokes through every icon from this seed, fed as the pointer's events, "
                  "until --frames, --seconds or quit (a soak: docs/installation.md)")
      ->excludes("--script");
  cmd->add_option("--frames", a.frames, "Stop after this many frames");
  cmd->add_option("--seconds", a.seconds, "Stop after this many seconds")
      ->check(CLI::Range(0.0, 86400.0));
  cmd->add_option("--dump", st->request.dump,
                  "At the end write state.json, frame.png (the rasteriser's), projector.png and "
                  "template.png (the windows as shown) into this directory; with --stereo also "
                  "frame_left.png and frame_right.png (two-windows: projector_right.png)");
  cmd->add_flag("--fullscreen", a.fullscreen, "The projector window fullscreen");
  cmd->add_option("--display", a.display, "The projector's display (default 0)");
  cmd->add_flag("--no-overlay", st->noOverlay, "Start without the frame-time overlay");
  cmd->add_option("--screenshots", a.screenshots,
                  "Where the screenshot key writes (default: the current directory)");
  cmd->add_option("--seed", a.live.seed, "Seed of the particles (default 1)");
  cmd->add_option("--tracker", st->tracker,
                  "udp:PORT: the eye from a head tracker speaking OpenTrack's UDP protocol, "
                  "mapped by the site's [tracker] table");
  cmd->add_option("--stereo", st->stereo,
                  "side-by-side | top-bottom | anaglyph | two-windows: each eye's image "
                  "(viewer.eye_separation apart, through the same keystone) side by side, top "
                  "and bottom, red-cyan, or in two windows")
      ->check(CLI::IsMember({"side-by-side", "top-bottom", "anaglyph", "two-windows"}));
  cmd->footer("Keys:\n" + installation::keyHelp());
  return {cmd, [st] {
            installation::AppOptions& o = st->request.app;
            o.overlay = !st->noOverlay;
            o.live.raster.isa = raster::parseIsa(lower(st->isa)).value();
            if (!raster::isaSupported(o.live.raster.isa))
              throw UsageError(fmt::format("--isa {}: this CPU does not support it",
                                           raster::toString(o.live.raster.isa)));
            if (!st->size.empty())
              parseSize(st->size, o.live.width, o.live.height);
            if (!st->stereo.empty())
              o.stereo = installation::parseStereo(st->stereo).value();
            if (!st->tracker.empty()) {
              const std::string_view t = st->tracker;
              int port = 0;
              const char* end = t.data() + t.size();
              const auto [p, ec] =
                  t.rfind("udp:", 0) == 0
                      ? std::from_chars(t.data() + 4, end, port)
                      : std::from_chars_result{t.data(), std::errc::invalid_argument};
              if (ec != std::errc() || p != end || port < 1 || port > 65535)
                throw UsageError(fmt::format(
                    "--tracker {}: expected udp:PORT, the port an integer within [1, 65535]",
                    projection::quote(st->tracker)));
              o.trackerPort = port;
            }
            if (o.live.targetFps < 0.0 ||
                (o.live.targetFps == 0.0 && st->request.app.live.targetFps != 0.0))
              throw UsageError("--target-fps: must be above 0");
            const auto parallelism = allowThreads(o.live.raster.threads);
            std::cout << rtb::runInstallation(st->request) << "\n";
            return 0;
          }};
}

// Runs a command, turning what it throws into the exit codes of the header.
int runReporting(const Command& c) {
  try {
    return c.run();
  } catch (const projection::InputError& e) {
    report("rtb: ", e.what());
    return kExitBadInput;
  } catch (const UsageError& e) {
    report("rtb: ", e.what());
    return kExitBadInput;
  } catch (const std::runtime_error& e) {
    // Not the input: an oracle or the machine (no EGL device, Embree failing).
    report("rtb " + c.app->get_name() + ": ", e.what());
    return kExitFailed;
  }
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"rtb: software rasteriser research testbed", "rtb"};
  app.require_subcommand(1);
  const Command commands[] = {addExplain(app),  addRender(app),  addCrosscheck(app),  addBench(app),
                              addKeystone(app), addTexture(app), addPhantom(app),     addLod(app),
                              addTemplate(app), addFigure(app),  addInstallation(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    report("rtb: ", std::string(e.what()) + " (see rtb --help)");
    return kExitBadInput;
  }
  int code = 0;
  for (const Command& c : commands)
    if (c.app->parsed()) {
      code = runReporting(c);
      break;
    }
  figures::releaseStaticData(); // the font caches, so that leak checkers see nothing left
  return code;
}
