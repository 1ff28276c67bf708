// The live model of the installation, without a window: the scene in its site, the
// template, the interaction state, the particles, and the frame our rasteriser draws every
// frame (pre-warped by the site's keystone). The SDL windows (app.h) and the tests drive it
// alike: pen samples in, time passing, frames out.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <projection/site.h>
#include <raster/framebuffer.h>
#include <raster/pipeline.h>
#include <scene/frame.h>
#include <scene/interaction.h>
#include <scene/particles.h>
#include <scene/scene_file.h>

namespace installation {

// The installation's stereo output (docs/installation.md): none, or each eye's image
// (projection::stereoEyes) side by side (the left eye left, 2W x H), top and bottom (the left
// eye on top, W x 2H), as a red-cyan anaglyph (red from the left eye, green and blue from the
// right, W x H), or in two windows of W x H.
enum class Stereo { None, SideBySide, TopBottom, Anaglyph, TwoWindows };
std::string_view toString(Stereo s);
// "side-by-side", "top-bottom", "anaglyph", "two-windows"; nullopt for anything else.
std::optional<Stereo> parseStereo(std::string_view name);

// The size of the stereo picture of two eyes' images of w x h (two-windows: one window's).
std::array<int, 2> stereoSize(Stereo mode, int w, int h);
// The two eyes' images (packed RGBA8, rows top-down, w x h each) as one picture of
// stereoSize (two-windows, none: the left).
void composeStereo(Stereo mode, const std::vector<uint32_t>& left,
                   const std::vector<uint32_t>& right, int w, int h, std::vector<uint32_t>& out);

struct LiveOptions {
  std::string sceneFile;     // empty: the built-in default scene
  std::string siteFile;      // empty: the scene's site, else the built-in default
  std::string templateFile;  // empty: the built-in templates/gustavianum.toml
  int width = 0, height = 0; // the projector image; 0: the projector's resolution
  double targetFps = 0;      // > 0: the linen's level chosen for it at start-up
  raster::RasterOptions raster;
  uint64_t seed = 1; // of the particles
  // A burst's particles: perBurst for a plane moved across its object's whole extent, in
  // proportion for less (at least 3).
  scene::ParticleParams particles = {.perBurst = 600};
};

class Live {
public:
  // Loads the scene, site and template; throws projection::InputError for bad input.
  explicit Live(const LiveOptions& options);
  ~Live();
  Live(const Live&) = delete;
  Live& operator=(const Live&) = delete;

  const scene::DigitiserTemplate& sheet() const { return sheet_; }
  const scene::InteractionState& state() const { return state_; }
  const scene::FrameSpec& frame() const { return frame_; }
  const projection::Site& site() const { return site_; }
  const scene::ParticleSystem& particles() const { return particles_; }
  // Gallery hits whose eye the site could not project for (kept the eye before).
  int eyesRefused() const { return eyesRefused_; }
  // The scene's linen level chosen at start-up for the target frame rate, if one was asked.
  const std::optional<scene::LodChoice>& lod() const { return frame_.lod; }

  // One pen sample: interpreted (scene::applyPen), a particle burst along each clip plane it
  // moved, the eye and the pose taken into the frame.
  scene::PenEffect pen(const scene::PenSample& sample);
  // The viewer from a head tracker (site frame): the frame re-projected for it, as a gallery
  // hit does; false (the eye before kept, counted in eyesRefused) where the site cannot use it.
  bool track(const glm::dvec3& eye);
  // dt seconds pass: the pop-up animation and the particles move on.
  void advance(double dt);
  // Back to the scene's own pose and the site's eye, no particles.
  void reset();

  // Draws the frame into the framebuffer (the projector image, pre-warped) and returns it.
  const raster::Framebuffer& render(raster::FrameStats* stats = nullptr);
  // Draws one eye of the stereo pair (0 left, 1 right) into that eye's framebuffer: the
  // current eye moved by projection::stereoEyes, its frustum through the same projector's
  // keystone, the particles facing that eye. An eye the site cannot project for (the current
  // one at the window's edge) is drawn from the current eye and counted (stereoEyesRefused).
  const raster::Framebuffer& renderEye(int eye, raster::FrameStats* stats = nullptr);
  int stereoEyesRefused() const { return stereoEyesRefused_; }

private:
  void burst(scene::PhantomObject object, const glm::dvec4& plane, const glm::dvec3& awayBody,
             double moved);
  bool setEye(const glm::dvec3& eye);
  raster::FrameStats draw(const scene::FrameSpec& frame, raster::Framebuffer& fb);

  LiveOptions options_;
  scene::Scene scene_;
  projection::Site site_;
  scene::DigitiserTemplate sheet_;
  scene::FrameSpec frame_;
  scene::InteractionState state_;
  scene::InteractionState initial_;
  scene::ParticleSystem particles_;
  raster::Rasterizer rasterizer_;
  raster::Framebuffer fb_;
  std::array<raster::Framebuffer, 2> eyeFb_;
  std::vector<glm::vec3> quadPositions_;
  std::vector<glm::vec4> quadColours_;
  std::vector<uint32_t> quadIndices_;
  int eyesRefused_ = 0;
  int stereoEyesRefused_ = 0;
};

// The state as state.json gives it (docs/installation.md), with the run's counts.
struct RunCounts {
  uint64_t frames = 0;
  double msMedian = 0, drawMsMedian = 0; // frame to frame, and our rasteriser's draw
  double msMax = 0, msP99 = 0;           // frame to frame, after the first kWarmUpFrames
  uint64_t over3xMedian = 0;             // ... those frames over 3 x msMedian
  // Resident memory (kB, /proc/self/statm) after the warm-up (kWarmUpFrames and
  // kWarmUpSeconds, the particles' longest life: their buffers have grown) and at the end.
  uint64_t rssKbWarm = 0, rssKbEnd = 0;
  // Head tracking (--tracker): datagrams read, malformed ones dropped, and the median time
  // from a datagram's arrival to the frame that showed it presented.
  bool tracker = false;
  uint64_t trackerReceived = 0, trackerDropped = 0;
  double trackerLatencyMsMedian = 0;
  Stereo stereo = Stereo::None;
};
inline constexpr uint64_t kWarmUpFrames = 100;
inline constexpr double kWarmUpSeconds = 2.0;
std::string stateJson(const Live& live, const RunCounts& counts);

} // namespace installation
