#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <system_error>
#include <thread>

#include <bench/harness.h>
#include <fmt/format.h>
#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <projection/site.h>
#include <raster/framebuffer.h>
#include <raster/pipeline.h>
#include <reference/embree.h>
#include <reference/gl.h>
#include <scene/frame.h>
#include <scene/mesh.h>
#include <scene/scene_file.h>

namespace bench {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

int cores() {
  return std::max(1u, std::thread::hardware_concurrency());
}

bool has(const std::string& features, const char* f) {
  return features.find(f) != std::string::npos;
}

// The frame of a group.
scene::FrameSpec frameOf(const Group& g, uint64_t maxTriangles) {
  const uint64_t budget = maxTriangles ? std::min(g.triangles, maxTriangles) : g.triangles;
  projection::Site site = projection::defaultSite();
  site.keystone = has(g.features, "keystone") ? projection::KeystoneMode::Exact
                                              : projection::KeystoneMode::None;
  scene::Scene sc = scene::defaultScene();
  if (g.scene == "phantom") {
    for (scene::SceneMesh& m : sc.meshes)
      m.peel = 0.0; // whole: the features add the planes
    sc.lateral = 0.0;
    sc.phantomTriangles = std::max<uint64_t>(budget, scene::kMinPhantomTriangles);
  } else if (g.scene == "sphere") {
    sc.meshes.clear();
  } else {
    sc = scene::meshScene(g.scene);
  }
  scene::FrameSpec f = scene::describeFrame(sc, site, g.width, g.height);
  if (g.scene == "sphere") {
    int s = 0; // 20 * 4^s triangles, the nearest to the budget in log scale
    while (s < 11 && std::abs(std::log(20.0 * std::pow(4.0, s + 1) / double(budget))) <
                         std::abs(std::log(20.0 * std::pow(4.0, s) / double(budget))))
      ++s;
    scene::addMesh(f, scene::icosphere(s), "sphere", glm::vec4(0.87f, 0.80f, 0.68f, 1.0f));
  }
  if (g.lod > 0)
    scene::setOuterLayer(
        f, std::max<uint64_t>(
               4, uint64_t(std::llround(g.lod * double(scene::outerLayerTriangles(f))))));
  if (has(g.features, "depth"))
    f.colorWrites = false;
  if (has(g.features, "textured"))
    scene::texturizeAll(f);
  else if (!has(g.features, "photo"))
    for (scene::FrameItem& it : f.items)
      if (it.shading == raster::Shading::Textured)
        it.shading = raster::Shading::Lambert;
  if (has(g.features, "cull")) // the meshes are closed: only the table top keeps its back
    for (scene::FrameItem& it : f.items)
      it.cullBackFaces = !it.background;
  if (has(g.features, "clip2"))
    for (scene::FrameItem& it : f.items) {
      if (it.background)
        continue;
      // Two planes in the object's frame: 30 % off one end, 25 % off one side.
      const scene::Bounds b = scene::boundsOf(*it.mesh);
      const glm::dvec3 e = b.hi - b.lo;
      it.planes.emplace_back(0.0, 1.0, 0.0, -(b.lo.y + 0.3 * e.y));
      it.planes.emplace_back(-1.0, 0.0, 0.0, b.lo.x + 0.75 * e.x);
    }
  return f;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Row rowOf(const Group& g, const scene::FrameSpec& f, const Backend& b, const std::string& phase,
          const std::vector<double>& ms) {
  Row r;
  r.backend = b.name;
  r.scene = g.scene;
  r.triangles = f.primitives();
  r.width = f.width, r.height = f.height;
  r.threads = b.threads;
  r.isa = b.name == "ours" ? std::string(raster::toString(b.isa)) : "-";
  r.features = g.features;
  r.phase = phase;
  r.msMedian = median(ms);
  r.msMin = *std::min_element(ms.begin(), ms.end());
  r.msMax = *std::max_element(ms.begin(), ms.end());
  r.mtriPerS = double(r.triangles) / (r.msMedian * 1e3);
  r.mpixPerS = double(r.width) * r.height / (r.msMedian * 1e3);
  r.samples = static_cast<int>(ms.size());
  r.group = g.id;
  return r;
}

// One backend configuration drawing the group's frame.
struct Runner {
  Backend backend;
  std::string phase = "frame";    // what `frame` times ("trace" for the ray caster)
  std::function<void()> frame;    // owns what it draws with
  std::function<void()> readback; // GL: the read-back, timed apart after the rounds
  std::vector<double> ms;
  std::vector<Row> extra; // rows measured apart (the BVH build, the read-back)
};

void progressBar(size_t done, size_t total, const std::string& what, bool enabled) {
  if (!enabled)
    return;
  const int width = 30;
  const int filled = total ? static_cast<int>(width * done / total) : width;
  std::fprintf(stderr, "\r[%s%s] %zu/%zu %-60.60s", std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), done, total, what.c_str());
  if (done == total)
    std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

std::vector<Group> numbered(std::vector<Group> groups) {
  for (size_t i = 0; i < groups.size(); ++i)
    groups[i].id = static_cast<int>(i);
  return groups;
}

} // namespace

std::vector<Group> headlineSweep() {
  Group g{"phantom", 124355, 1024, 768, "lambert+clip2+keystone", {}};
  g.backends = {{"ours", 1, raster::bestIsa()},
                {"ours", 2, raster::bestIsa()},
                {"llvmpipe", cores(), raster::Isa::Scalar},
                {"embree", 2, raster::Isa::Scalar}};
  return numbered({g});
}

std::vector<Group> adaptiveSweep() {
  std::vector<Group> s;
  const std::vector<uint64_t> ladder =
      scene::lodLadder(scene::phantomObjects()[size_t(scene::PhantomObject::Linen)].paperTriangles);
  for (size_t i = 0; i < ladder.size(); i += 3) // 100, 51, 26, 13, 6.9, 3.5 %
    for (const char* f : {"photo", "lambert"}) {
      Group g{"phantom", scene::kPaperTriangles, 1024, 768, f, {}};
      g.lod = double(ladder[i]) / double(ladder[0]);
      for (raster::Isa isa : raster::supportedIsas())
        g.backends.push_back({"ours", 2, isa});
      g.backends.push_back({"llvmpipe", cores(), raster::Isa::Scalar});
      s.push_back(g);
    }
  return numbered(std::move(s));
}

std::vector<Group> quickSweep() {
  std::vector<Group> s = headlineSweep();
  Group sphere{"sphere", 81920, 1024, 768, "lambert", {}};
  sphere.backends = {{"ours", 2, raster::bestIsa()}, {"llvmpipe", cores(), raster::Isa::Scalar}};
  s.push_back(sphere);
  Group small{"phantom", 4096, 640, 480, "lambert", {}};
  small.backends = {{"ours", 2, raster::bestIsa()},
                    {"llvmpipe", cores(), raster::Isa::Scalar},
                    {"softpipe", 1, raster::Isa::Scalar}};
  s.push_back(small);
  return numbered(std::move(s));
}

std::vector<Group> fullSweep() {
  const int n = cores();
  const raster::Isa best = raster::bestIsa();
  std::vector<Group> s = headlineSweep();
  auto peers = [&](uint64_t triangles) {
    std::vector<Backend> b = {{"ours", n, best},
                              {"llvmpipe", n, raster::Isa::Scalar},
                              {"embree", n, raster::Isa::Scalar}};
    if (triangles <= (1u << 14))
      b.push_back({"softpipe", 1, raster::Isa::Scalar});
    return b;
  };
  // Triangle count: the phantom at 2^10 .. 2^22, spheres of 1280 .. 5.2M (20 * 4^sub).
  auto sphereTriangles = [](int sub) { return 20 * (uint64_t(1) << (2 * sub)); };
  for (int k = 10; k <= 22; ++k)
    s.push_back({"phantom", uint64_t(1) << k, 1024, 768, "lambert", peers(uint64_t(1) << k)});
  for (int sub = 3; sub <= 9; ++sub)
    s.push_back(
        {"sphere", sphereTriangles(sub), 1024, 768, "lambert", peers(sphereTriangles(sub))});
  // The same counts with back faces culled (the meshes are closed: the same picture), ours
  // and llvmpipe (GL_CULL_FACE); the ray caster has nothing to cull.
  const std::vector<Backend> culling = {{"ours", n, best}, {"llvmpipe", n, raster::Isa::Scalar}};
  for (int k = 10; k <= 22; k += 2)
    s.push_back({"phantom", uint64_t(1) << k, 1024, 768, "lambert+cull", culling});
  for (int sub = 3; sub <= 9; ++sub)
    s.push_back({"sphere", sphereTriangles(sub), 1024, 768, "lambert+cull", culling});
  // Resolution.
  for (auto [w, h] : {std::pair{640, 480}, {1024, 768}, {1920, 1080}, {3840, 2160}})
    s.push_back({"phantom", 124355, w, h, "lambert", peers(124355)});
  // Features.
  for (const char* f : {"depth", "lambert", "textured", "lambert+clip2", "lambert+clip2+keystone"})
    s.push_back({"phantom", 124355, 1024, 768, f, peers(124355)});
  // Threads and ISA: ours alone.
  for (const char* sc : {"phantom", "sphere"}) {
    Group g{sc, sc == std::string("phantom") ? 124355u : 1310720u, 1024, 768, "lambert", {}};
    for (raster::Isa isa : raster::supportedIsas())
      for (int t = 1; t <= n; ++t)
        g.backends.push_back({"ours", t, isa});
    s.push_back(g);
  }
  // Real meshes (scripts/fetch-meshes.sh puts them in .cache/meshes).
  for (const char* m :
       {"bunny00.off", "head.off", "femur.off", "elephant.off", "cow.off", "fandisk.off"})
    s.push_back({std::string(".cache/meshes/") + m, 0, 1024, 768, "lambert", peers(1u << 16)});
  return numbered(std::move(s));
}

std::vector<Group> shard(const std::vector<Group>& groups, int index, int count) {
  std::vector<Group> out;
  for (size_t i = 0; i < groups.size(); ++i)
    if (static_cast<int>(i % static_cast<size_t>(count)) == index)
      out.push_back(groups[i]);
  return out;
}

namespace {

// No backend pays page faults for memory it frees and takes again every frame: glibc would
// otherwise give large blocks back to the system at once (mmap / trim) and fault them in
// again on the next frame. llvmpipe allocates its scene per frame; with glibc's defaults its
// frame on the paper's scene measured about 3 times slower.
void keepFreedMemory() {
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
}

// One configuration's frame of a round, timed. Every configuration starts from a quiet
// machine: the threads of the previous one (TBB's spinning workers, llvmpipe's rasteriser
// threads) have gone to sleep. Then the lead-in frames wake its own threads, and the timed
// frame follows at once, as in continuous rendering: after the pause alone, the second core
// took so long to join that ours drew the paper's scene at one thread's speed (7.8 ms, not
// 4.7).
template <class Frame>
double timedFrame(const Options& o, Frame&& frame) {
  std::this_thread::sleep_for(std::chrono::milliseconds(o.pauseMs));
  const auto l0 = Clock::now();
  for (int k = 0; k < o.leadIn || (o.leadIn > 0 && msSince(l0) < o.leadInMs); ++k)
    frame();
  const auto t0 = Clock::now();
  frame();
  return msSince(t0);
}

// The core counts the Amdahl projection is given for.
constexpr int kProjectedCores[] = {1, 2, 4, 8, 16, 32, 64};
constexpr int kMostCores = kProjectedCores[std::size(kProjectedCores) - 1];

} // namespace

std::vector<Row> run(const std::vector<Group>& groups, const Options& o,
                     const std::function<void(const Row&)>& onRow) {
  keepFreedMemory();
  std::vector<Row> rows;
  const bool bar = o.progress && ::isatty(2);
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const Group& g = groups[gi];
    const scene::FrameSpec f = frameOf(g, o.maxTriangles);
    progressBar(
        gi, groups.size(),
        fmt::format("{} {} {}x{} {}", g.scene, f.primitives(), f.width, f.height, g.features), bar);
    // Set up every configuration of the group, timing what is set up once.
    const auto draws = std::make_shared<const std::vector<raster::DrawCall>>(scene::drawCalls(f));
    std::vector<Runner> runners;
    for (const Backend& b : g.backends) {
      Runner r;
      r.backend = b;
      if (b.name == "ours") {
        auto fb = std::make_shared<raster::Framebuffer>(f.width, f.height);
        auto ras = std::make_shared<raster::Rasterizer>(
            raster::RasterOptions{.isa = b.isa, .threads = b.threads});
        r.frame = [fb, ras, draws] { ras->draw(*fb, *draws, raster::ClearValues{}); };
      } else if (b.name == "llvmpipe" || b.name == "softpipe") {
        auto gl = std::make_shared<reference::GlRenderer>(f, b.name == "llvmpipe"
                                                                 ? reference::GlDriver::Llvmpipe
                                                                 : reference::GlDriver::Softpipe);
        r.frame = [gl] { gl->draw(); };
        r.readback = [gl, img = std::make_shared<reference::Image>()] { gl->readColorDepth(*img); };
      } else if (b.name == "embree") {
        std::vector<double> build;
        std::shared_ptr<reference::EmbreeCaster> caster;
        for (int k = 0; k < (f.primitives() < 500000 ? 3 : 1); ++k) {
          caster.reset();
          const auto t0 = Clock::now();
          caster = std::make_shared<reference::EmbreeCaster>(f, b.threads);
          build.push_back(msSince(t0));
        }
        r.extra.push_back(rowOf(g, f, b, "build", build));
        r.phase = "trace";
        r.frame = [caster] { (void)caster->render(); };
      } else {
        throw std::invalid_argument("bench: unknown backend " + b.name);
      }
      runners.push_back(std::move(r));
    }
    // Rounds: every configuration one frame per round.
    for (int round = 0; round < o.warmup + o.frames; ++round)
      for (Runner& r : runners) {
        const double ms = timedFrame(o, r.frame);
        if (round >= o.warmup)
          r.ms.push_back(ms);
      }
    // GL read-back, apart.
    for (Runner& r : runners)
      if (r.readback) {
        std::vector<double> ms;
        for (int k = 0; k < 3; ++k) {
          const auto t0 = Clock::now();
          r.readback();
          ms.push_back(msSince(t0));
        }
        r.extra.push_back(rowOf(g, f, r.backend, "readback", ms));
      }
    for (const Runner& r : runners) {
      std::vector<Row> out = {rowOf(g, f, r.backend, r.phase, r.ms)};
      out.insert(out.end(), r.extra.begin(), r.extra.end());
      for (const Row& row : out) {
        rows.push_back(row);
        if (onRow)
          onRow(row);
      }
    }
  }
  progressBar(groups.size(), groups.size(), "done", bar);
  return rows;
}

std::string csvHeader() {
  return "backend,scene,triangles,width,height,threads,isa,features,ms_median,ms_min,ms_max,"
         "mtri_per_s,mpix_per_s,phase,samples,group";
}

std::string csvLine(const Row& r) {
  return fmt::format("{},{},{},{},{},{},{},{},{:.4f},{:.4f},{:.4f},{:.3f},{:.3f},{},{},{}",
                     r.backend, r.scene, r.triangles, r.width, r.height, r.threads, r.isa,
                     r.features, r.msMedian, r.msMin, r.msMax, r.mtriPerS, r.mpixPerS, r.phase,
                     r.samples, r.group);
}

std::optional<double> coreToCoreNs() {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0)
    return std::nullopt;
  int cpu[2] = {-1, -1};
  for (int c = 0, n = 0; c < CPU_SETSIZE && n < 2; ++c)
    if (CPU_ISSET(c, &allowed))
      cpu[n++] = c;
  if (cpu[1] < 0)
    return std::nullopt;
  // Two threads of their own, each pinned to one of the CPUs (the caller's CPUs stay as they are):
  // thread 0 makes the counter odd and times the batches of round trips, thread 1 makes it even.
  // Both give up at the deadline: on a busy machine a pinned thread may wait long for its CPU.
  constexpr int kBatches = 7, kRoundTrips = 1000;
  const auto deadline = Clock::now() + std::chrono::milliseconds(100);
  struct alignas(64) Line { // the counter alone on its cache line
    std::atomic<uint32_t> v{0};
  };
  const auto line = std::make_unique<Line>();
  std::atomic<int> pinned{0};
  std::atomic<bool> stop{false};
  std::vector<double> ns;
  ns.reserve(kBatches);
  auto body = [&](int k) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu[k], &one);
    if (pthread_setaffinity_np(pthread_self(), sizeof one, &one) != 0) {
      stop = true;
      return;
    }
    ++pinned;
    while (pinned < 2 && !stop)
      if (Clock::now() > deadline)
        stop = true;
    for (uint32_t i = 0; i < uint32_t(kBatches * kRoundTrips) && !stop;) {
      const auto t0 = Clock::now();
      for (const uint32_t end = i + kRoundTrips; i < end && !stop; ++i) {
        if (k == 0)
          line->v.store(2 * i + 1, std::memory_order_release);
        const uint32_t awaited = k == 0 ? 2 * i + 2 : 2 * i + 1;
        for (uint32_t spins = 0; line->v.load(std::memory_order_acquire) != awaited && !stop;)
          if (++spins % 4096 == 0 && Clock::now() > deadline)
            stop = true;
        if (k == 1)
          line->v.store(2 * i + 2, std::memory_order_release);
      }
      if (k == 0 && !stop) {
        ns.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() /
                     (2.0 * kRoundTrips));
        if (Clock::now() > deadline)
          stop = true;
      }
    }
  };
  std::thread first, second;
  try {
    first = std::thread(body, 0);
    second = std::thread(body, 1);
  } catch (const std::system_error&) { // no thread to be had
    stop = true;
  }
  for (std::thread* t : {&first, &second})
    if (t->joinable())
      t->join();
  if (ns.size() < 3)
    return std::nullopt;
  return median(ns);
}

nlohmann::ordered_json machine() {
  std::string model = "unknown";
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; std::getline(cpu, line);)
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  nlohmann::ordered_json isas = nlohmann::ordered_json::array();
  for (raster::Isa i : raster::supportedIsas())
    isas.push_back(std::string(raster::toString(i)));
  const reference::GlInfo gl = reference::glInfo(reference::GlDriver::Llvmpipe);
  const size_t mesa = gl.version.find("Mesa ");
  const std::optional<double> ns = coreToCoreNs();
  return {{"cpu_model", model},
          {"cores", cores()},
          {"isas", isas},
          {"best_isa", std::string(raster::toString(raster::bestIsa()))},
          {"gl_renderer", gl.renderer},
          {"gl_version", gl.version},
          {"mesa_version", mesa == std::string::npos ? "unknown" : gl.version.substr(mesa + 5)},
          {"embree_version", reference::embreeVersion()},
          {"core_to_core_ns", ns ? nlohmann::ordered_json(*ns) : nlohmann::ordered_json()}};
}

std::vector<Group> amdahlGroups() {
  std::vector<Group> g = headlineSweep();
  g.push_back({"phantom", uint64_t(1) << 20, 1024, 768, "lambert", {}});
  g.push_back({"phantom", uint64_t(1) << 20, 1024, 768, "lambert+cull", {}});
  return g;
}

namespace {

// T(p) over the stages, each stage's tasks' sum the one-thread one, or (twoThreadSums, for 2 cores
// or more) the one profiled on 2 threads.
double project(const std::vector<AmdahlStage>& stages, double cores, bool twoThreadSums) {
  double t = 0;
  for (const AmdahlStage& s : stages) {
    const double sum = twoThreadSums && cores >= 2 ? s.taskSum2Ms : s.taskSumMs;
    t += s.serialMs + std::max(sum / cores, s.taskMaxMs);
  }
  return t;
}

} // namespace

double Amdahl::projectMs(double cores) const {
  return project(stages, cores, false);
}

double Amdahl::projectSharedMs(double cores) const {
  return project(stages, cores, true);
}

double Amdahl::limitMs() const {
  double t = 0;
  for (const AmdahlStage& s : stages)
    t += s.serialMs + s.taskMaxMs;
  return t;
}

std::string Amdahl::text() const {
  std::string out = fmt::format(
      "{} ({} triangles, {}, {}x{}), ours on 1 thread ({}, {}-pixel tiles as for {} threads), "
      "profiled, median of {} frames (and on 2 threads, the tasks' sum there):\n"
      "  {:<16} {:>6} {:>10} {:>14} {:>13} {:>12} {:>16}\n",
      scene, triangles, features, width, height, isa, profiledTileSize, kMostCores, frames, "stage",
      "tasks", "serial ms", "tasks' sum ms", "largest ms", "sum/largest", "2 threads' sum");
  for (const AmdahlStage& s : stages)
    out += fmt::format("  {:<16} {:>6} {:>10.3f} {:>14.3f} {:>13.3f} {:>12.1f} {:>9.3f} ({:.2f})\n",
                       s.name, s.tasks, s.serialMs, s.taskSumMs, s.taskMaxMs,
                       s.taskMaxMs > 0 ? s.taskSumMs / s.taskMaxMs : 0.0, s.taskSum2Ms,
                       s.taskSumMs > 0 ? s.taskSum2Ms / s.taskSumMs : 0.0);
  out += "  projected ms:";
  for (int p : kProjectedCores)
    out += fmt::format("  {} {:.3f}", p, projectMs(p));
  out += fmt::format("  (limit {:.3f}: at most {:.1f} x one core)\n", limitMs(),
                     projectMs(1) / limitMs());
  out += "  with the 2 threads' sums:";
  for (int p : kProjectedCores)
    if (p >= 2)
      out += fmt::format("  {} {:.3f}", p, projectSharedMs(p));
  out += "\n";
  out +=
      fmt::format("  measured, unprofiled: 1 thread {:.3f} ms, 2 threads {:.3f} ms ({:.2f} x; "
                  "the model: {:.2f} x, with the 2 threads' sums {:.2f} x; {}- and {}-pixel "
                  "tiles)",
                  measured1Ms, measured2Ms, measured1Ms / measured2Ms, projectMs(1) / projectMs(2),
                  projectSharedMs(1) / projectSharedMs(2), tileSize1, tileSize2);
  return out;
}

nlohmann::ordered_json Amdahl::json() const {
  nlohmann::ordered_json st = nlohmann::ordered_json::array();
  for (const AmdahlStage& s : stages)
    st.push_back({{"stage", s.name},
                  {"tasks", s.tasks},
                  {"serial_ms", s.serialMs},
                  {"task_sum_ms", s.taskSumMs},
                  {"task_max_ms", s.taskMaxMs},
                  {"task_sum_2_threads_ms", s.taskSum2Ms}});
  nlohmann::ordered_json projected = nlohmann::ordered_json::object(),
                         shared = nlohmann::ordered_json::object();
  for (int p : kProjectedCores) {
    projected[std::to_string(p)] = projectMs(p);
    if (p >= 2)
      shared[std::to_string(p)] = projectSharedMs(p);
  }
  return {{"scene", scene},
          {"triangles", triangles},
          {"features", features},
          {"width", width},
          {"height", height},
          {"isa", isa},
          {"frames", frames},
          {"stages", st},
          {"projected_ms", projected},
          {"projected_shared_ms", shared},
          {"limit_ms", limitMs()},
          {"profiled_tile_size", profiledTileSize},
          {"tile_size_1_thread", tileSize1},
          {"tile_size_2_threads", tileSize2},
          {"measured_1_thread_ms", measured1Ms},
          {"measured_2_threads_ms", measured2Ms}};
}

Amdahl amdahl(const Group& g, const Options& o) {
  keepFreedMemory();
  const scene::FrameSpec f = frameOf(g, o.maxTriangles);
  const std::vector<raster::DrawCall> draws = scene::drawCalls(f);
  raster::Framebuffer fb(f.width, f.height);
  const raster::Isa isa = raster::bestIsa();
  raster::Rasterizer profiled({.isa = isa,
                               .threads = 1,
                               .tileSize = raster::autoTileSize(f.width, f.height, kMostCores),
                               .profile = true});
  raster::Rasterizer profiled2({.isa = isa,
                                .threads = 2,
                                .tileSize = raster::autoTileSize(f.width, f.height, kMostCores),
                                .profile = true});
  raster::Rasterizer one({.isa = isa, .threads = 1});
  raster::Rasterizer two({.isa = isa, .threads = 2});
  const char* names[] = {"vertex", "clip+setup+bin", "rasterise"};
  std::vector<double> serial[3], sum[3], largest[3], sum2[3], ms1, ms2;
  size_t tasks[3] = {};
  Amdahl a;
  // Rounds, as run(): each configuration one frame per round.
  for (int round = 0; round < o.warmup + o.frames; ++round) {
    const bool timed = round >= o.warmup;
    for (raster::Rasterizer* r : {&profiled, &profiled2, &one, &two}) {
      raster::FrameStats st; // the timed frame's, drawn last
      const double ms = timedFrame(o, [&] { st = r->draw(fb, draws, raster::ClearValues{}); });
      if (!timed)
        continue;
      if (r == &one) {
        ms1.push_back(ms);
        a.tileSize1 = st.tileSize;
      } else if (r == &two) {
        ms2.push_back(ms);
        a.tileSize2 = st.tileSize;
      } else if (r == &profiled2) {
        for (size_t k = 0; k < 3; ++k)
          sum2[k].push_back(st.profile[k].taskSumMs);
      } else {
        a.profiledTileSize = st.tileSize;
        for (size_t k = 0; k < 3; ++k) {
          serial[k].push_back(st.profile[k].serialMs);
          sum[k].push_back(st.profile[k].taskSumMs);
          largest[k].push_back(st.profile[k].taskMaxMs);
          tasks[k] = st.profile[k].tasks;
        }
      }
    }
  }
  a.scene = g.scene;
  a.features = g.features;
  a.triangles = f.primitives();
  a.width = f.width;
  a.height = f.height;
  a.frames = o.frames;
  a.isa = std::string(raster::toString(isa));
  for (size_t k = 0; k < 3; ++k)
    a.stages.push_back({names[k], tasks[k], median(serial[k]), median(sum[k]), median(largest[k]),
                        median(sum2[k])});
  a.measured1Ms = median(ms1);
  a.measured2Ms = median(ms2);
  return a;
}

Headline headline(const std::vector<Row>& rows) {
  Headline h;
  const Group g = headlineSweep().front();
  int group = -1;
  for (const Row& r : rows) {
    if (r.scene != g.scene || r.features != g.features || r.width != g.width ||
        r.height != g.height)
      continue;
    if (r.triangles < 100000)
      continue; // a capped (tiny) run is not the headline
    if (h.triangles == 0)
      group = r.group; // the first matching group: its rows were measured side by side
    if (r.group != group)
      continue;
    h.triangles = r.triangles;
    if (r.backend == "ours" && r.phase == "frame" && r.threads == 2)
      h.oursFps = 1000.0 / r.msMedian, h.oursMs = r.msMedian;
    if (r.backend == "ours" && r.phase == "frame" && r.threads == 1)
      h.ours1Fps = 1000.0 / r.msMedian;
    if (r.backend == "llvmpipe" && r.phase == "frame")
      h.llvmpipeFps = 1000.0 / r.msMedian;
    if (r.backend == "embree" && r.phase == "trace")
      h.embreeTraceMs = r.msMedian;
  }
  h.found = h.oursFps > 0 && h.ours1Fps > 0 && h.llvmpipeFps > 0 && h.embreeTraceMs > 0;
  return h;
}

std::string Headline::text() const {
  if (!found)
    return "headline: not in these rows";
  return fmt::format(
      "headline (the phantom, {} triangles, 1024x768, Lambert, depth, 2 clip planes, keystone "
      "exact):\n"
      "  ours {:.1f} fps (2 threads), llvmpipe {:.1f} fps: {:.2f} x llvmpipe\n"
      "  Embree trace {:.1f} ms: ours is {:.1f} x faster per frame\n"
      "  ours 1 -> 2 threads: {:.2f} x\n"
      "  the paper: 23 Hz for 104,741 polygons (Pentium III, GeForce2)",
      triangles, oursFps, llvmpipeFps, ratioLlvmpipe(), embreeTraceMs, ratioEmbree(),
      threadScaling());
}

} // namespace bench
