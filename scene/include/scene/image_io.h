// Writing images with OpenImageIO. Pixels are given top row first, as files store them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace scene {

// Each throws std::runtime_error naming the file when it cannot be written.
void writeRgba8(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba);
void writeFloat(const std::string& path, int width, int height, const std::vector<float>& values);
// One uint32 channel (EXR stores it exactly).
void writeUint32(const std::string& path, int width, int height,
                 const std::vector<uint32_t>& values);

} // namespace scene
