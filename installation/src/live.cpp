#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>

#include <installation/live.h>
#include <nlohmann/json.hpp>

#include <projection/errors.h>
#include <scene/instance.h>

namespace installation {

namespace {

scene::Scene loadSceneOf(const LiveOptions& o) {
  scene::Scene s = o.sceneFile.empty() ? scene::defaultScene() : scene::loadScene(o.sceneFile);
  if (o.targetFps > 0) {
    s.targetFps = o.targetFps;
    s.lodTriangles = 0;
  }
  return s;
}

projection::Site loadSiteOf(const LiveOptions& o, const scene::Scene& s) {
  const std::string file = !o.siteFile.empty() ? o.siteFile : s.resolve(s.site);
  return file.empty() ? projection::defaultSite() : projection::loadSite(file);
}

} // namespace

Live::Live(const LiveOptions& o)
    : options_(o), scene_(loadSceneOf(o)), site_(loadSiteOf(o, scene_)),
      sheet_(o.templateFile.empty() ? scene::defaultTemplate()
                                    : scene::loadTemplate(o.templateFile)),
      particles_(o.particles, o.seed), rasterizer_(o.raster),
      fb_(1, 1), eyeFb_{raster::Framebuffer(1, 1), raster::Framebuffer(1, 1)} {
  frame_ = scene::describeFrame(scene_, site_, o.width, o.height);
  if (scene_.targetFps > 0 && scene::outerLayerTriangles(frame_) > 0)
    scene::adaptOuterLayer(frame_, scene_.targetFps, o.raster);
  fb_ = raster::Framebuffer(frame_.width, frame_.height);
  initial_.pose = scene::poseOf(scene_);
  initial_.eye = site_.viewing.eye;
  initial_.popupWanted = initial_.pose.popup;
  state_ = initial_;
}

Live::~Live() = default;

bool Live::setEye(const glm::dvec3& eye) {
  projection::Site s = site_;
  s.viewing.eye = eye;
  try {
    frame_ = scene::withSite(frame_, s); // the projection for that eye, as rtb explain gives it
    state_.eye = eye;
    return true;
  } catch (const std::exception&) {
    ++eyesRefused_; // an eye the site cannot use (behind the window, ...): the old one stays
    state_.eye = frame_.site.viewing.VP;
    return false;
  }
}

bool Live::track(const glm::dvec3& eye) {
  return setEye(eye);
}

void Live::burst(scene::PhantomObject object, const glm::dvec4& plane, const glm::dvec3& awayBody,
                 double moved) {
  const scene::Phantom* ph = frame_.instance ? frame_.instance->phantom.get() : nullptr;
  if (!ph)
    return;
  const glm::dmat4 worldFromBody =
      scene::placePhantom(*ph, frame_.site.viewing, state_.pose.turntableDeg);
  std::vector<scene::CutSegment> cut = scene::planeCut((*ph)[object], plane);
  for (scene::CutSegment& s : cut)
    for (glm::dvec3& p : s)
      p = glm::dvec3(worldFromBody * glm::dvec4(p, 1.0));
  const glm::dvec3 away = glm::normalize(glm::dvec3(worldFromBody * glm::dvec4(awayBody, 0.0)));
  const int count = std::max(
      3, static_cast<int>(std::lround(std::min(1.0, moved) * options_.particles.perBurst)));
  particles_.burst(cut, away, frame_.site.viewing.n, count);
}

scene::PenEffect Live::pen(const scene::PenSample& sample) {
  const scene::PhantomPose before = state_.pose;
  const scene::PenEffect e = scene::applyPen(sheet_, state_, sample);
  if (e.changed == 0)
    return e;
  if (e.changed & scene::PenEffect::Eye)
    setEye(state_.eye);
  if (const scene::Phantom* ph = frame_.instance ? frame_.instance->phantom.get() : nullptr) {
    // The plane that moved alone, in the body frame (scene::peelPlanes of a pose that has
    // only it).
    if ((e.changed & scene::PenEffect::Peel) && e.peeled) {
      scene::PhantomPose only;
      const size_t k = static_cast<size_t>(*e.peeled);
      only.peel[k] = state_.pose.peel[k];
      for (const glm::dvec4& plane : scene::peelPlanes(*ph, *e.peeled, only))
        burst(*e.peeled, plane, {0, -1, 0}, std::abs(only.peel[k] - before.peel[k])); // feet end
    }
    if (e.changed & scene::PenEffect::Lateral) {
      scene::PhantomPose only;
      only.lateral = state_.pose.lateral;
      for (const glm::dvec4& plane : scene::peelPlanes(*ph, scene::PhantomObject::Linen, only))
        burst(scene::PhantomObject::Linen, plane, {-1, 0, 0},
              std::abs(state_.pose.lateral - before.lateral)); // peeled from the -x side
    }
  }
  scene::applyPose(frame_, scene_, state_.pose);
  return e;
}

void Live::advance(double dt) {
  if (scene::advance(state_, dt))
    scene::applyPose(frame_, scene_, state_.pose);
  particles_.step(dt, frame_.site.viewing.n);
}

void Live::reset() {
  state_ = initial_;
  particles_.clear();
  setEye(state_.eye);
  scene::applyPose(frame_, scene_, state_.pose);
}

raster::FrameStats Live::draw(const scene::FrameSpec& frame, raster::Framebuffer& fb) {
  std::vector<raster::DrawCall> draws = scene::drawCalls(frame);
  particles_.quads(frame.site.viewing.VP, quadPositions_, quadColours_, quadIndices_);
  if (!quadIndices_.empty()) {
    raster::DrawCall d;
    d.positions = quadPositions_;
    d.colors = quadColours_;
    d.indices = quadIndices_;
    d.clipFromObject = frame.site.clipFromWorld; // the particles live in the world frame
    d.eyeFromObject = frame.site.viewing.viewFromWorld;
    d.state.shading = raster::Shading::Gouraud;
    d.state.blend = options_.particles.blend;
    d.state.depthWrite = false;
    d.primitiveBase = frame.primitives();
    draws.push_back(d);
  }
  if (fb.width() != frame.width || fb.height() != frame.height)
    fb = raster::Framebuffer(frame.width, frame.height);
  return rasterizer_.draw(fb, draws, raster::ClearValues{});
}

const raster::Framebuffer& Live::render(raster::FrameStats* stats) {
  const raster::FrameStats s = draw(frame_, fb_);
  if (stats)
    *stats = s;
  return fb_;
}

const raster::Framebuffer& Live::renderEye(int eye, raster::FrameStats* stats) {
  if (eye != 0 && eye != 1)
    throw std::invalid_argument("installation::Live::renderEye: eye is 0 (left) or 1 (right)");
  projection::Site s = frame_.site.site; // with the current eye
  s.viewing.eye = projection::stereoEyes(s)[static_cast<size_t>(eye)];
  std::optional<scene::FrameSpec> eyeFrame;
  try {
    eyeFrame = scene::withSite(frame_, s);
  } catch (const std::exception&) {
    ++stereoEyesRefused_;
  }
  raster::Framebuffer& fb = eyeFb_[static_cast<size_t>(eye)];
  const raster::FrameStats st = draw(eyeFrame ? *eyeFrame : frame_, fb);
  if (stats)
    *stats = st;
  return fb;
}

std::string_view toString(Stereo s) {
  switch (s) {
  case Stereo::None:
    return "none";
  case Stereo::SideBySide:
    return "side-by-side";
  case Stereo::TopBottom:
    return "top-bottom";
  case Stereo::Anaglyph:
    return "anaglyph";
  case Stereo::TwoWindows:
    return "two-windows";
  }
  return "none";
}

std::optional<Stereo> parseStereo(std::string_view name) {
  for (Stereo s : {Stereo::SideBySide, Stereo::TopBottom, Stereo::Anaglyph, Stereo::TwoWindows})
    if (name == toString(s))
      return s;
  return std::nullopt;
}

std::array<int, 2> stereoSize(Stereo mode, int w, int h) {
  switch (mode) {
  case Stereo::SideBySide:
    return {2 * w, h};
  case Stereo::TopBottom:
    return {w, 2 * h};
  default:
    return {w, h};
  }
}

void composeStereo(Stereo mode, const std::vector<uint32_t>& left,
                   const std::vector<uint32_t>& right, int w, int h, std::vector<uint32_t>& out) {
  const size_t n = size_t(w) * size_t(h);
  if (left.size() != n || right.size() != n)
    throw std::invalid_argument("installation::composeStereo: an eye's image is not w x h");
  const auto [W, H] = stereoSize(mode, w, h);
  out.resize(size_t(W) * size_t(H));
  switch (mode) {
  case Stereo::SideBySide:
    for (int y = 0; y < h; ++y) {
      std::copy_n(&left[size_t(y) * w], w, &out[size_t(y) * W]);
      std::copy_n(&right[size_t(y) * w], w, &out[size_t(y) * W + w]);
    }
    break;
  case Stereo::TopBottom:
    std::copy(left.begin(), left.end(), out.begin());
    std::copy(right.begin(), right.end(), out.begin() + static_cast<std::ptrdiff_t>(n));
    break;
  case Stereo::Anaglyph: // RGBA8 packed little-endian: red the low byte
    for (size_t i = 0; i < n; ++i)
      out[i] = (left[i] & 0x000000FFu) | (right[i] & 0x00FFFF00u) | 0xFF000000u;
    break;
  default:
    std::copy(left.begin(), left.end(), out.begin());
    break;
  }
}

std::string stateJson(const Live& live, const RunCounts& counts) {
  nlohmann::ordered_json j;
  const scene::InteractionState& s = live.state();
  nlohmann::ordered_json peel;
  for (const scene::PhantomObjectInfo& o : scene::phantomObjects())
    peel[std::string(o.name)] = s.pose.peel[static_cast<size_t>(o.object)];
  j["peel"] = peel;
  j["lateral"] = s.pose.lateral;
  j["turntable_deg"] = s.pose.turntableDeg;
  j["eye"] = {s.eye.x, s.eye.y, s.eye.z};
  nlohmann::ordered_json popup;
  popup["object"] = s.pose.popup
                        ? nlohmann::ordered_json(std::string(
                              scene::phantomObjects()[static_cast<size_t>(*s.pose.popup)].name))
                        : nlohmann::ordered_json(nullptr);
  popup["t"] = s.pose.popupT;
  j["popup"] = popup;
  j["particles"] = live.particles().size();
  j["frames"] = counts.frames;
  j["ms_median"] = counts.msMedian;
  j["draw_ms_median"] = counts.drawMsMedian;
  j["ms_p99"] = counts.msP99;
  j["ms_max"] = counts.msMax;
  j["frames_over_3x_median"] = counts.over3xMedian;
  j["rss_kb_warm"] = counts.rssKbWarm;
  j["rss_kb_end"] = counts.rssKbEnd;
  j["eyes_refused"] = live.eyesRefused();
  if (counts.tracker)
    j["tracker"] = {{"received", counts.trackerReceived},
                    {"dropped", counts.trackerDropped},
                    {"latency_ms_median", counts.trackerLatencyMsMedian}};
  if (counts.stereo != Stereo::None)
    j["stereo"] = {{"mode", std::string(toString(counts.stereo))},
                   {"eye_separation", live.site().eyeSeparation},
                   {"eyes_refused", live.stereoEyesRefused()}};
  if (live.lod())
    j["linen_triangles"] = scene::outerLayerTriangles(live.frame());
  return j.dump(2) + "\n";
}

} // namespace installation
