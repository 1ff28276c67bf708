// The benchmark harness: sweeps of scene size, resolution, threads, ISA and features,
// run with our rasteriser next to OpenGL on Mesa (llvmpipe, softpipe) and the Embree ray
// caster in the same process. See docs/benchmarks.md.
//
// A sweep is a list of groups; a group is one frame (scene, triangle budget, size,
// features) and the backend configurations drawn in it. Within a group every
// configuration draws one frame per round, warm-up rounds first, so that machine drift
// hits all alike; the median, min and max of the timed rounds are reported.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <raster/isa.h>

namespace bench {

// Scenes: "phantom" (the layered phantom at a triangle budget), "sphere" (an icosphere,
// 20 * 4^s triangles, s chosen for the budget), or a mesh file's path.
// Features: "depth" (depth only, no colour writes), "lambert", "textured" (every mesh
// woven-textured, planar coordinates where it has none), "lambert+clip2" (two user clip
// planes per mesh), "lambert+clip2+keystone" (and the site's exact keystone; every other
// feature draws without keystone), "photo" (the linen textured from the photographs as the
// scene draws it, the rest Lambert; with "lambert" the linen is Lambert too).
struct Backend {
  std::string name; // "ours", "llvmpipe", "softpipe", "embree"
  int threads = 1;
  raster::Isa isa = raster::Isa::Scalar; // ours only
};

struct Group {
  std::string scene;
  uint64_t triangles = 0; // the budget asked for
  int width = 1024, height = 768;
  std::string features = "lambert";
  std::vector<Backend> backends;
  double lod = 0.0; // the phantom's linen at this fraction of its triangles (scene/lod.h); 0: full
  int id = 0;       // the group's place in its sweep (kept by shard: rows of shards stay apart)
};

struct Row {
  std::string backend, scene;
  uint64_t triangles = 0; // drawn
  int width = 0, height = 0, threads = 0;
  std::string isa, features;
  std::string phase; // "frame" (clear + draw, GL: + glFinish), "readback", "build", "trace"
  double msMedian = 0, msMin = 0, msMax = 0;
  double mtriPerS = 0, mpixPerS = 0; // triangles and image pixels per second at the median
  int samples = 0;
  int group = 0; // Group::id: rows measured side by side, in the same rounds
};

struct Options {
  int frames = 7, warmup = 2;
  int pauseMs = 20; // before each configuration's lead-in and timed frame, untimed
  // Untimed frames drawn right before each timed one, back to back with it: the timed
  // frame is then one of continuous rendering, its backend's threads awake (0: every
  // timed frame starts after the pause, its threads asleep).
  int leadIn = 1;
  // And lead-in frames go on until this many milliseconds of them have been drawn (with leadIn
  // > 0; 0: the frame count alone). One frame of 3 ms did not bring every backend to its steady
  // speed here: llvmpipe drew the paper's scene in 24 ms after one lead-in frame and in 19 ms
  // after five or more (docs/benchmarks.md, "How it measures").
  int leadInMs = 100;
  uint64_t maxTriangles = 0; // > 0: caps every budget (tiny runs in tests)
  int shardIndex = 0, shardCount = 1;
  bool progress = true; // a progress bar on standard error when it is a terminal
};

std::vector<Group> quickSweep();    // under a minute: the headline and 1024x768 ours/llvmpipe
std::vector<Group> fullSweep();     // the study of docs/benchmarks.md
std::vector<Group> headlineSweep(); // the paper's scene: ours 1 and 2 threads, llvmpipe, embree
// Adaptive detail (docs/adaptive.md): the default scene with the linen at levels from 100 %
// to 2 %, textured from the photographs and untextured, every ISA of ours and llvmpipe.
std::vector<Group> adaptiveSweep();

// The groups of shard i of n (every n-th group from the i-th).
std::vector<Group> shard(const std::vector<Group>& groups, int index, int count);

// Runs the groups; `onRow` sees each row as it is measured.
std::vector<Row> run(const std::vector<Group>& groups, const Options& options,
                     const std::function<void(const Row&)>& onRow = {});

std::string csvHeader();
std::string csvLine(const Row& row);

// Where more cores would stop helping ours (docs/benchmarks.md, "More cores"): a group's
// frame drawn by ours on one thread with RasterOptions::profile, each stage split into its
// serial part and its parallel loop's tasks (medians over the timed frames), and the frame
// time projected to p cores by
//     T(p) = sum over the stages of  serial + max(task sum / p, largest task)
// (Amdahl's law with each loop's granularity: no loop ends before its largest task). The
// model is checked against the same frame drawn, unprofiled, on 1 and on 2 threads. The frame is
// also profiled on 2 threads: each stage's tasks then take longer in all than on one, for the data
// the threads hand each other through the cores' caches (coreToCoreNs), and projectSharedMs takes
// that cost into the projection.
struct AmdahlStage {
  std::string name;
  size_t tasks = 0;
  double serialMs = 0, taskSumMs = 0, taskMaxMs = 0;
  double taskSum2Ms = 0; // the tasks' sum profiled on 2 threads
};
struct Amdahl {
  std::string scene, features;
  uint64_t triangles = 0;
  int width = 0, height = 0, frames = 0;
  std::string isa;
  std::vector<AmdahlStage> stages;
  // The profile's tile size: the one the rasteriser chooses for the most cores projected (64), so
  // that the rasterise stage has the tasks it would have there; the unprofiled frames' are the
  // ones it chooses for 1 and 2 threads (raster::autoTileSize).
  int profiledTileSize = 0, tileSize1 = 0, tileSize2 = 0;
  double measured1Ms = 0, measured2Ms = 0; // unprofiled medians
  double projectMs(double cores) const;
  // As projectMs, with each stage's tasks' sum as on 2 threads, for 2 cores or more.
  double projectSharedMs(double cores) const;
  double limitMs() const; // T(infinity): every stage's serial part and largest task
  std::string text() const;
  nlohmann::ordered_json json() const;
};
// Measures `group`'s frame (its budget capped by options.maxTriangles) with options.warmup
// and options.frames rounds.
Amdahl amdahl(const Group& group, const Options& options);
// The groups --amdahl measures: the headline (the paper's scene) and the phantom at a million
// triangles, Lambert, 1024x768, with every face drawn and with back faces culled.
std::vector<Group> amdahlGroups();

// The machine: CPU model, cores, ISAs, Mesa (GL_RENDERER, GL_VERSION) and Embree versions, and
// core_to_core_ns (coreToCoreNs; null where it cannot be measured).
nlohmann::ordered_json machine();

// The one-way time, in nanoseconds, of handing a cache line from one core to another: two threads
// of its own, pinned to the first two CPUs the calling thread may run on, pass a counter back and
// forth in up to seven batches of 1,000 round trips; the median batch, per hand-over. It keeps
// both CPUs busy for a few milliseconds and gives up after 100 ms; the caller's own CPUs are left
// as they are. nullopt with one CPU, where a thread cannot be started or pinned, or when fewer
// than three batches were timed by then (a busy machine). Cores that share a last-level cache hand
// lines over in tens of nanoseconds; cores that do not, in one to two hundred: then every line one
// stage writes on one core and the next reads on the other costs that (docs/benchmarks.md, "More
// cores"). Two hardware threads of one core (SMT) would measure less still.
std::optional<double> coreToCoreNs();

// The headline figures from rows of headlineSweep() (or any rows holding its groups):
// frames per second of ours and llvmpipe and their ratio, Embree's trace, thread scaling.
struct Headline {
  bool found = false;
  uint64_t triangles = 0;
  double oursFps = 0, ours1Fps = 0, llvmpipeFps = 0, embreeTraceMs = 0, oursMs = 0;
  double ratioLlvmpipe() const { return oursFps / llvmpipeFps; }
  double ratioEmbree() const { return embreeTraceMs / oursMs; }
  double threadScaling() const { return oursFps / ours1Fps; }
  std::string text() const;
};
Headline headline(const std::vector<Row>& rows);

} // namespace bench
