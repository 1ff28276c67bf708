#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <utility>

#include <SDL.h>
#include <cairo.h>
#include <figures/template_sheet.h>
#include <fmt/format.h>
#include <installation/app.h>
#include <installation/script.h>
#include <installation/tracker.h>
#include <unistd.h>

#include <projection/errors.h>
#include <projection/input.h>
#include <raster/resolve.h>
#include <scene/image_io.h>

namespace installation {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The frame statistics keep at most this many samples each (about 3 hours at 100 Hz, 8 MB):
// past it the oldest half goes, so that a run of days keeps its memory flat.
constexpr size_t kMaxSamples = size_t(1) << 20;

// Appends x; returns how many of the oldest samples it dropped to stay bounded.
size_t record(std::vector<double>& v, double x) {
  size_t dropped = 0;
  if (v.size() == kMaxSamples) {
    dropped = kMaxSamples / 2;
    v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(dropped));
  }
  v.push_back(x);
  return dropped;
}

double median(std::vector<double> v) {
  if (v.empty())
    return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

[[noreturn]] void sdlFail(const std::string& what) {
  throw std::runtime_error(fmt::format("SDL: {}: {}", what, SDL_GetError()));
}

struct Sdl {
  Sdl() {
    // The window surfaces in memory, no renderer behind them: SDL would otherwise give the
    // first window a GL context by re-creating it, and our rasteriser draws every pixel anyway.
    SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");
    if (SDL_Init(SDL_INIT_VIDEO) != 0)
      sdlFail("cannot start the video subsystem");
  }
  ~Sdl() { SDL_Quit(); }
  Sdl(const Sdl&) = delete;
  Sdl& operator=(const Sdl&) = delete;
};

struct Window {
  SDL_Window* w = nullptr;
  explicit Window(SDL_Window* window) : w(window) {}
  ~Window() {
    if (w)
      SDL_DestroyWindow(w);
  }
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;
  uint32_t id() const { return SDL_GetWindowID(w); }
};

// An image of `w` x `h` fitted into a window of `W` x `H`, aspect kept, centred.
SDL_Rect letterbox(int W, int H, int w, int h) {
  const double s = std::min(double(W) / w, double(H) / h);
  const int rw = std::max(1, int(std::lround(w * s))), rh = std::max(1, int(std::lround(h * s)));
  return {(W - rw) / 2, (H - rh) / 2, rw, rh};
}

// A window's surface, and a top-down RGBA8 image wrapped as a surface (freed by the caller).
std::pair<SDL_Surface*, SDL_Surface*> surfaces(SDL_Window* win, const std::vector<uint32_t>& pixels,
                                               int w, int h) {
  SDL_Surface* dst = SDL_GetWindowSurface(win);
  if (!dst)
    sdlFail("no window surface");
  SDL_Surface* src = SDL_CreateRGBSurfaceWithFormatFrom(const_cast<uint32_t*>(pixels.data()), w, h,
                                                        32, w * 4, SDL_PIXELFORMAT_RGBA32);
  if (!src)
    sdlFail("cannot wrap the image");
  return {dst, src};
}

// Shows a top-down RGBA8 image in the window, letterboxed; returns where it went.
SDL_Rect present(SDL_Window* win, const std::vector<uint32_t>& pixels, int w, int h) {
  const auto [dst, src] = surfaces(win, pixels, w, h);
  SDL_FillRect(dst, nullptr, SDL_MapRGB(dst->format, 0, 0, 0));
  SDL_Rect r = letterbox(dst->w, dst->h, w, h);
  if (r.w == w && r.h == h)
    SDL_BlitSurface(src, nullptr, dst, &r);
  else
    SDL_BlitScaled(src, nullptr, dst, &r);
  SDL_FreeSurface(src);
  SDL_UpdateWindowSurface(win);
  return r;
}

// Shows parts of a top-down RGBA8 image already shown 1:1 at `at` in the window: only those
// rectangles (image coordinates) are copied and updated.
void presentParts(SDL_Window* win, const std::vector<uint32_t>& pixels, int w, int h,
                  const SDL_Rect& at, std::vector<SDL_Rect> parts) {
  const auto [dst, src] = surfaces(win, pixels, w, h);
  for (SDL_Rect& r : parts) {
    SDL_Rect to{at.x + r.x, at.y + r.y, r.w, r.h};
    SDL_BlitSurface(src, &r, dst, &to);
    r = to;
  }
  SDL_FreeSurface(src);
  SDL_UpdateWindowSurfaceRects(win, parts.data(), static_cast<int>(parts.size()));
}

// The framebuffer's colour, rows top-down, packed RGBA8.
void topDown(const raster::Framebuffer& fb, std::vector<uint8_t>& bottomUp,
             std::vector<uint32_t>& out) {
  bottomUp = raster::resolveColor(fb);
  const int w = fb.width(), h = fb.height();
  out.resize(size_t(w) * h);
  for (int y = 0; y < h; ++y)
    std::memcpy(&out[size_t(h - 1 - y) * w], &bottomUp[size_t(y) * w * 4], size_t(w) * 4);
}

// Lines of text in a dark box at the top left of a top-down RGBA8 image, drawn with cairo
// and composited over it.
void overlay(std::vector<uint32_t>& image, int w, int h, const std::vector<std::string>& lines) {
  const double size = std::max(11.0, h / 48.0);
  const int boxH = std::min(h, int(std::ceil(size * 1.35 * double(lines.size()) + size * 0.8)));
  const int boxW = std::min(w, int(size * 46));
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, boxW, boxH);
  cairo_t* cr = cairo_create(s);
  cairo_set_source_rgba(cr, 0, 0, 0, 0.6);
  cairo_paint(cr);
  cairo_select_font_face(cr, "monospace", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_set_source_rgb(cr, 1, 1, 0.85);
  for (size_t i = 0; i < lines.size(); ++i) {
    cairo_move_to(cr, size * 0.5, size * (1.2 + 1.35 * double(i)));
    cairo_show_text(cr, lines[i].c_str());
  }
  cairo_destroy(cr);
  cairo_surface_flush(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < boxH; ++y)
    for (int x = 0; x < boxW; ++x) {
      const uint32_t p = reinterpret_cast<const uint32_t*>(data + size_t(y) * stride)[x];
      const uint32_t a = p >> 24; // premultiplied ARGB
      uint32_t& d = image[size_t(y) * w + x];
      auto mix = [&](uint32_t src, uint32_t dst) { return src + dst * (255 - a) / 255; };
      const uint32_t r = mix((p >> 16) & 0xFF, d & 0xFF), g = mix((p >> 8) & 0xFF, (d >> 8) & 0xFF),
                     b = mix(p & 0xFF, (d >> 16) & 0xFF);
      d = r | (g << 8) | (b << 16) | 0xFF000000u;
    }
  cairo_surface_destroy(s);
}

// A cross at the pen's place on the template picture: red while down. kMark pixels each side.
constexpr int kMark = 8;
void penMark(std::vector<uint32_t>& image, int w, int h, int x, int y, bool down) {
  const uint32_t c = down ? 0xFF2020E0u : 0xFF808080u; // RGBA8 packed: red or grey
  for (int k = -kMark; k <= kMark; ++k)
    for (int t = -1; t <= 1; ++t) {
      if (x + k >= 0 && x + k < w && y + t >= 0 && y + t < h)
        image[size_t(y + t) * w + x + k] = c;
      if (x + t >= 0 && x + t < w && y + k >= 0 && y + k < h)
        image[size_t(y + k) * w + x + t] = c;
    }
}

// Resident memory in kB (0 where /proc is not there).
uint64_t residentKb() {
  std::ifstream f("/proc/self/statm");
  uint64_t size = 0, resident = 0;
  if (!(f >> size >> resident))
    return 0;
  return resident * static_cast<uint64_t>(sysconf(_SC_PAGESIZE)) / 1024;
}

std::vector<uint8_t> bottomUpBytes(const std::vector<uint32_t>& topDownImage, int w, int h) {
  std::vector<uint8_t> out(size_t(w) * h * 4);
  for (int y = 0; y < h; ++y)
    std::memcpy(&out[size_t(h - 1 - y) * w * 4], &topDownImage[size_t(y) * w], size_t(w) * 4);
  return out;
}

} // namespace

std::string keyHelp() {
  return "Esc, q  quit\n"
         "r       reset (the scene's pose, the site's eye)\n"
         "o       overlay on or off\n"
         "s       screenshot of the projector window (PNG)\n"
         "f       projector window fullscreen or windowed\n"
         "h       these keys on the projector image\n";
}

AppResult runApp(const AppOptions& o) {
  Live live(o.live); // bad input fails before any window opens
  Sdl sdl;
  const int displays = SDL_GetNumVideoDisplays();
  if (o.display < 0 || o.display >= std::max(displays, 1))
    throw projection::InputError("<command line>", 0, "--display",
                                 fmt::format("{}: there {} {} display{} (0 to {})", o.display,
                                             displays == 1 ? "is" : "are", displays,
                                             displays == 1 ? "" : "s", displays - 1));
  std::optional<UdpTracker> tracker;
  if (o.trackerPort > 0) {
    if (!live.site().tracker)
      throw projection::InputError(live.site().file, 0, "tracker",
                                   "--tracker needs the site's [tracker] table (where the "
                                   "tracker's positions lie in the site frame)");
    tracker.emplace(o.trackerPort);
  }
  std::vector<double> latencies;
  std::optional<RandomStrokes> soak;
  scene::PenSample pendingSoak;
  if (o.soak) {
    soak.emplace(live.sheet(), *o.soak);
    pendingSoak = soak->next();
  }
  // Each eye's image is w x h; the projector window's picture W x H (stereo: composed).
  const bool stereo = o.stereo != Stereo::None, twoWindows = o.stereo == Stereo::TwoWindows;
  const int w = live.frame().width, h = live.frame().height;
  // Named ints, not a structured binding: the lambdas below use them, which clang before 16
  // rejects for bindings.
  const std::array<int, 2> size = stereoSize(o.stereo, w, h);
  const int W = size[0], H = size[1];
  const uint32_t projectorFlags = o.fullscreen ? uint32_t(SDL_WINDOW_FULLSCREEN_DESKTOP) : 0u;
  auto projectorWindow = [&](const char* title, int display) {
    SDL_Window* win = SDL_CreateWindow(title, int(SDL_WINDOWPOS_CENTERED_DISPLAY(display)),
                                       int(SDL_WINDOWPOS_CENTERED_DISPLAY(display)), W, H,
                                       projectorFlags | SDL_WINDOW_RESIZABLE);
    if (!win)
      sdlFail(fmt::format("cannot open the window {}", projection::quote(title)));
    return win;
  };
  Window projector(projectorWindow(twoWindows ? "rtb installation: projector, left eye"
                                              : "rtb installation: projector",
                                   o.display));
  // The right eye's projector on the next display where there is one (a dual-piped pair).
  std::optional<Window> rightProjector;
  if (twoWindows)
    rightProjector.emplace(projectorWindow("rtb installation: projector, right eye",
                                           o.display + 1 < displays ? o.display + 1 : o.display));
  // The template at its scale; the sheet's picture redrawn when the window's size changes.
  const glm::dvec2 sheetMm = live.sheet().sizeMm;
  const figures::TableOnMap table = figures::tableOf(live.site().viewing);
  Window tplWindow(SDL_CreateWindow(
      "rtb installation: template", 0, 0, int(std::lround(sheetMm.x * o.templatePxPerMm)),
      int(std::lround(sheetMm.y * o.templatePxPerMm)), SDL_WINDOW_RESIZABLE));
  if (!tplWindow.w)
    sdlFail("cannot open the template window");
  figures::SheetImage sheet;
  auto redrawSheet = [&] {
    int tw = 0, th = 0;
    SDL_GetWindowSize(tplWindow.w, &tw, &th);
    const double pxPerMm = std::max(0.5, std::min(tw / sheetMm.x, th / sheetMm.y));
    sheet = figures::templateImage(live.sheet(), 25.4 * pxPerMm, table);
  };
  redrawSheet();
  SDL_Rect sheetRect{0, 0, sheet.width, sheet.height};

  AppResult result;
  bool quit = false, showOverlay = o.overlay, showKeys = false;
  bool mouseDown = false;
  glm::dvec2 penMm(-1.0), shownPen(-1.0);
  bool tplDirty = true, shownDown = false;
  size_t next = 0;
  const double scriptEnd = o.script.empty() ? 0.0 : o.script.back().t + scene::kPopupSeconds + 0.3;
  std::vector<double> intervals, draws; // bounded (record)
  size_t intervalsDropped = 0;
  // Each eye's frame (mono: [0]): bottom-up as resolved, top-down, and with the overlay; the
  // projector window's picture (picture: what it showed last).
  std::array<std::vector<uint8_t>, 2> bottomUp;
  std::array<std::vector<uint32_t>, 2> raw, withOverlay;
  std::array<const std::vector<uint32_t>*, 2> shown{&raw[0], &raw[1]};
  std::vector<uint32_t> composed, tplPicture;
  const std::vector<uint32_t>* picture = &composed;
  const Clock::time_point start = Clock::now();
  double last = 0.0, lastFrame = 0.0;
  int shot = 0;
  auto toMm = [&](int x, int y) {
    return glm::dvec2((x - sheetRect.x + 0.5) / sheetRect.w * sheetMm.x,
                      (1.0 - (y - sheetRect.y + 0.5) / sheetRect.h) * sheetMm.y);
  };
  while (!quit) {
    const double now = secondsSince(start);
    SDL_Event e;
    while (SDL_PollEvent(&e)) {
      switch (e.type) {
      case SDL_QUIT:
        quit = true;
        break;
      case SDL_WINDOWEVENT:
        if (e.window.event == SDL_WINDOWEVENT_CLOSE)
          quit = true;
        if (e.window.event == SDL_WINDOWEVENT_SIZE_CHANGED && e.window.windowID == tplWindow.id())
          redrawSheet();
        if (e.window.windowID == tplWindow.id())
          tplDirty = true; // exposed, resized, ...
        break;
      case SDL_KEYDOWN:
        switch (e.key.keysym.sym) {
        case SDLK_ESCAPE:
        case SDLK_q:
          quit = true;
          break;
        case SDLK_r:
          live.reset();
          break;
        case SDLK_o:
          showOverlay = !showOverlay;
          break;
        case SDLK_h:
          showKeys = !showKeys;
          break;
        case SDLK_f: {
          const bool full = SDL_GetWindowFlags(projector.w) & SDL_WINDOW_FULLSCREEN_DESKTOP;
          SDL_SetWindowFullscreen(projector.w, full ? 0u : uint32_t(SDL_WINDOW_FULLSCREEN_DESKTOP));
          if (rightProjector)
            SDL_SetWindowFullscreen(rightProjector->w,
                                    full ? 0u : uint32_t(SDL_WINDOW_FULLSCREEN_DESKTOP));
          break;
        }
        case SDLK_s: {
          if (picture->empty())
            break; // no frame shown yet
          const std::string path = fmt::format("{}/installation-{:04d}.png", o.screenshots, ++shot);
          const std::string right =
              fmt::format("{}/installation-{:04d}-right.png", o.screenshots, shot);
          try {
            scene::writeRgba8(path, W, H, bottomUpBytes(*picture, W, H)); // as shown
            result.screenshots.push_back(path);
            if (twoWindows) {
              scene::writeRgba8(right, w, h, bottomUpBytes(*shown[1], w, h));
              result.screenshots.push_back(right);
            }
          } catch (const std::exception& err) {
            fmt::print(stderr, "rtb installation: screenshot: {}\n", err.what());
          }
          break;
        }
        default:
          break;
        }
        break;
      case SDL_MOUSEBUTTONDOWN:
      case SDL_MOUSEBUTTONUP:
        if (e.button.windowID == tplWindow.id() && e.button.button == SDL_BUTTON_LEFT) {
          mouseDown = e.type == SDL_MOUSEBUTTONDOWN;
          penMm = toMm(e.button.x, e.button.y);
          live.pen({now, penMm, mouseDown});
        }
        break;
      case SDL_MOUSEMOTION:
        if (e.motion.windowID == tplWindow.id()) {
          penMm = toMm(e.motion.x, e.motion.y);
          if (mouseDown)
            live.pen({now, penMm, true});
        }
        break;
      default:
        break;
      }
    }
    // The script's samples that are due, through the same path.
    while (next < o.script.size() && o.script[next].t <= now) {
      penMm = o.script[next].mm;
      mouseDown = o.script[next].down;
      live.pen(o.script[next++]);
    }
    // A soak's random strokes that are due, through the same path.
    while (soak && pendingSoak.t <= now) {
      penMm = pendingSoak.mm;
      mouseDown = pendingSoak.down;
      live.pen(pendingSoak);
      pendingSoak = soak->next();
    }
    // The tracker's newest position, if one came: the eye for this frame.
    std::optional<Clock::time_point> trackedAt;
    if (tracker)
      if (const auto latest = tracker->poll()) {
        live.track(live.site().tracker->toSite(latest->pose.position));
        trackedAt = latest->arrived;
      }
    live.advance(now - last);
    last = now;

    double drawMs = 0.0;
    for (int k = 0; k < (stereo ? 2 : 1); ++k) {
      const Clock::time_point t0 = Clock::now();
      const raster::Framebuffer& fb = stereo ? live.renderEye(k) : live.render();
      drawMs += secondsSince(t0) * 1e3;
      topDown(fb, bottomUp[size_t(k)], raw[size_t(k)]);
      shown[size_t(k)] = &raw[size_t(k)];
    }
    record(draws, drawMs);
    if (showOverlay || showKeys) {
      std::vector<std::string> lines;
      if (showOverlay) {
        const double ms = median(intervals.size() > 60
                                     ? std::vector<double>(intervals.end() - 60, intervals.end())
                                     : intervals);
        lines.push_back(fmt::format("frame {:.1f} ms ({:.0f} Hz), draw {:.1f} ms", ms,
                                    ms > 0 ? 1e3 / ms : 0.0, draws.back()));
        lines.push_back(fmt::format("linen {} triangles, {} particles",
                                    scene::outerLayerTriangles(live.frame()),
                                    live.particles().size()));
        const glm::dvec3 eye = live.state().eye;
        lines.push_back(fmt::format("eye ({:.2f}, {:.2f}, {:.2f}) m, keystone {}", eye.x, eye.y,
                                    eye.z, projection::toString(live.site().keystone)));
        if (stereo)
          lines.push_back(fmt::format("stereo {}, the eyes {:.0f} mm apart", toString(o.stereo),
                                      live.site().eyeSeparation * 1e3));
        lines.push_back("h: keys");
      }
      if (showKeys) {
        const std::string keys = keyHelp();
        for (size_t a = 0, b; a < keys.size(); a = b + 1) {
          b = keys.find('\n', a);
          lines.push_back(keys.substr(a, b - a));
        }
      }
      // On each eye's image alike, so that it fuses at the screen's depth.
      for (int k = 0; k < (stereo ? 2 : 1); ++k) {
        withOverlay[size_t(k)] = raw[size_t(k)];
        overlay(withOverlay[size_t(k)], w, h, lines);
        shown[size_t(k)] = &withOverlay[size_t(k)];
      }
    }
    if (stereo && !twoWindows) {
      composeStereo(o.stereo, *shown[0], *shown[1], w, h, composed);
      picture = &composed;
    } else {
      picture = shown[0];
    }
    present(projector.w, *picture, W, H);
    if (rightProjector)
      present(rightProjector->w, *shown[1], w, h);
    if (trackedAt) // from the datagram's arrival to the frame that shows it presented
      record(latencies,
             std::chrono::duration<double, std::milli>(Clock::now() - *trackedAt).count());
    // The template window only when the pen or the window changed (it is a still picture):
    // the whole of it after a window event, else the pen mark's old and new places alone.
    if (tplDirty || penMm != shownPen || mouseDown != shownDown) {
      auto markAt = [&](glm::dvec2 mm) {
        return glm::ivec2(int(mm.x / sheetMm.x * sheet.width),
                          int((1.0 - mm.y / sheetMm.y) * sheet.height));
      };
      auto markRect = [&](glm::dvec2 mm) {
        const glm::ivec2 c = markAt(mm);
        SDL_Rect r{c.x - kMark - 1, c.y - kMark - 1, 2 * kMark + 3, 2 * kMark + 3};
        SDL_Rect whole{0, 0, sheet.width, sheet.height}, clipped;
        return SDL_IntersectRect(&r, &whole, &clipped) ? clipped : SDL_Rect{0, 0, 0, 0};
      };
      const bool oneToOne = sheetRect.w == sheet.width && sheetRect.h == sheet.height;
      if (tplDirty || !oneToOne || tplPicture.size() != sheet.rgba.size()) {
        tplPicture = sheet.rgba;
        if (penMm.x >= 0)
          penMark(tplPicture, sheet.width, sheet.height, markAt(penMm).x, markAt(penMm).y,
                  mouseDown);
        sheetRect = present(tplWindow.w, tplPicture, sheet.width, sheet.height);
      } else {
        std::vector<SDL_Rect> parts;
        if (shownPen.x >= 0) { // the sheet again where the mark was
          const SDL_Rect old = markRect(shownPen);
          for (int y = old.y; y < old.y + old.h; ++y)
            std::memcpy(&tplPicture[size_t(y) * sheet.width + old.x],
                        &sheet.rgba[size_t(y) * sheet.width + old.x], size_t(old.w) * 4);
          parts.push_back(old);
        }
        if (penMm.x >= 0) {
          penMark(tplPicture, sheet.width, sheet.height, markAt(penMm).x, markAt(penMm).y,
                  mouseDown);
          parts.push_back(markRect(penMm));
        }
        std::erase_if(parts, [](const SDL_Rect& r) { return r.w <= 0 || r.h <= 0; });
        if (!parts.empty())
          presentParts(tplWindow.w, tplPicture, sheet.width, sheet.height, sheetRect, parts);
      }
      tplDirty = false;
      shownPen = penMm;
      shownDown = mouseDown;
    }

    const double end = secondsSince(start);
    if (result.counts.frames > 0)
      intervalsDropped += record(intervals, (end - lastFrame) * 1e3);
    lastFrame = end;
    if (++result.counts.frames >= kWarmUpFrames && end >= kWarmUpSeconds &&
        result.counts.rssKbWarm == 0)
      result.counts.rssKbWarm = residentKb();
    if ((o.frames > 0 && result.counts.frames >= o.frames) || (o.seconds > 0 && end >= o.seconds) ||
        (o.scripted && o.frames == 0 && o.seconds == 0 && next == o.script.size() &&
         end >= scriptEnd))
      quit = true;
  }
  result.counts.msMedian = median(intervals);
  result.counts.rssKbEnd = residentKb();
  if (tracker) {
    result.counts.tracker = true;
    result.counts.trackerReceived = tracker->received();
    result.counts.trackerDropped = tracker->dropped();
    result.counts.trackerLatencyMsMedian = median(latencies);
  }
  const size_t warmUp = kWarmUpFrames > intervalsDropped ? kWarmUpFrames - intervalsDropped : 0;
  if (intervals.size() > warmUp) {
    std::vector<double> warm(intervals.begin() + static_cast<std::ptrdiff_t>(warmUp),
                             intervals.end());
    std::sort(warm.begin(), warm.end());
    result.counts.msMax = warm.back();
    result.counts.msP99 = warm[std::min(warm.size() - 1, warm.size() * 99 / 100)];
    result.counts.over3xMedian = static_cast<uint64_t>(
        warm.end() - std::upper_bound(warm.begin(), warm.end(), 3.0 * result.counts.msMedian));
  }
  result.counts.drawMsMedian = median(draws);
  result.counts.stereo = o.stereo;
  result.stateJson = stateJson(live, result.counts);
  result.width = W;
  result.height = H;
  if (stereo && !twoWindows) { // the last frame, without the overlay
    std::vector<uint32_t> plain;
    composeStereo(o.stereo, raw[0], raw[1], w, h, plain);
    result.frameRgba = bottomUpBytes(plain, W, H);
  } else {
    result.frameRgba = bottomUp[0];
  }
  result.shownRgba = bottomUpBytes(*picture, W, H);
  if (stereo) {
    result.eyeWidth = w;
    result.eyeHeight = h;
    result.eyeRgba = bottomUp;
  }
  if (twoWindows)
    result.rightShownRgba = bottomUpBytes(*shown[1], w, h);
  result.templateWidth = sheet.width;
  result.templateHeight = sheet.height;
  result.templateRgba = bottomUpBytes(tplPicture, sheet.width, sheet.height);
  return result;
}

} // namespace installation
