// Scripted pen input (rtb installation --script): JSON lines, one pen sample each, in
// template millimetres, fed to the same event path as the pointer.
//
//   {"t": 0.00, "x_mm": 32.0, "y_mm": 40.0, "down": true}
//   {"t": 0.05, "x_mm": 32.5, "y_mm": 60.0, "down": true}
//   {"t": 0.10, "x_mm": 32.5, "y_mm": 60.0, "down": false}
//
// t in seconds from the start, never decreasing; blank lines are skipped.
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <scene/interaction.h>

namespace installation {

// Bounds (docs/conventions.md): the file's size and its samples.
inline constexpr size_t kMaxScriptBytes = size_t(64) << 20;
inline constexpr size_t kMaxScriptSamples = size_t(1) << 20;
inline constexpr double kMaxScriptSeconds = 86400.0;

// Throws projection::InputError naming the file, the line and the field.
std::vector<scene::PenSample> parseScript(std::string_view text, const std::string& file);
std::vector<scene::PenSample> loadScript(const std::string& path);

// Random strokes through every icon of a template, without end, for a soak (rtb
// installation --soak SEED): each stroke 1 to 12 samples with the pen down and one lifting
// it, 4 to 24 ms apart, along (peel, lateral: within the capture distance) or around (the
// circles: within the radius) an icon drawn at random; a tenth of the samples anywhere on the
// sheet or up to 20 mm off it. The same seed gives the same strokes; memory stays flat.
class RandomStrokes {
public:
  RandomStrokes(const scene::DigitiserTemplate& sheet, uint64_t seed);
  // The next sample: t from 0, never decreasing.
  scene::PenSample next();

private:
  double unit(); // [0, 1)
  const scene::DigitiserTemplate* sheet_;
  std::mt19937_64 rng_;
  const scene::TemplateIcon* icon_ = nullptr;
  int left_ = 0; // samples with the pen down still to come in this stroke
  glm::dvec2 last_{0.0};
  double t_ = 0.0;
};

} // namespace installation
