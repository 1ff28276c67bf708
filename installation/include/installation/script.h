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

} // namespace installation
