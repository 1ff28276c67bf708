// rtb installation: the live installation in SDL2 windows — the projector image (our
// rasteriser, pre-warped by the site's keystone, every frame) and the template, where the
// mouse or a tablet's pen acts as the digitiser. Runs under X11 (Xvfb too) and SDL's
// offscreen driver (SDL_VIDEODRIVER=offscreen).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <installation/live.h>

#include <scene/interaction.h>

namespace installation {

struct AppOptions {
  LiveOptions live;
  std::vector<scene::PenSample> script; // fed by its times, as the pointer's events
  bool scripted = false;
  std::optional<uint64_t> soak; // the seed of RandomStrokes fed as the pointer's events
  uint64_t frames = 0;          // > 0: stop after this many frames
  double seconds = 0;           // > 0: stop after this long
  bool fullscreen = false;
  int display = 0; // the projector's display (fullscreen)
  bool overlay = true;
  double templatePxPerMm = 3.0;  // the template window's size
  std::string screenshots = "."; // where the screenshot key writes
  int trackerPort = 0;           // > 0: head tracking from OpenTrack datagrams on this UDP port
  // Stereo: each eye's image side by side, top and bottom or as an anaglyph in the projector
  // window, or the right eye's in a second window (on the display after --display, if any).
  Stereo stereo = Stereo::None;
};

struct AppResult {
  RunCounts counts;
  std::string stateJson;
  int width = 0, height = 0;
  std::vector<uint8_t> frameRgba; // the last projector frame, rows bottom-up (stereo: composed)
  std::vector<uint8_t> shownRgba; // ... as the window showed it (the overlay on it)
  // Stereo: each eye's last frame (left, right; eyeWidth x eyeHeight, rows bottom-up), and
  // with two windows the right window's picture as shown.
  int eyeWidth = 0, eyeHeight = 0;
  std::array<std::vector<uint8_t>, 2> eyeRgba;
  std::vector<uint8_t> rightShownRgba;
  int templateWidth = 0, templateHeight = 0;
  std::vector<uint8_t> templateRgba; // the template window's last picture, rows bottom-up
  std::vector<std::string> screenshots;
};

// The keys a presenter needs, one per line ("Esc  quit", ...): what --help and the
// overlay list.
std::string keyHelp();

// Runs the windows until quit (Esc, q, the window closed), the frames or seconds, or the
// script's end (its last sample plus the pop-up's time). Throws std::runtime_error when
// SDL cannot open its windows.
AppResult runApp(const AppOptions& options);

} // namespace installation
