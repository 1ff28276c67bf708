// Writing images with OpenImageIO. Pixels are given as every buffer of the testbed holds
// them, rows bottom-up (GL window coordinates: the first row is the bottom of the
// picture); files store the top row first, and these writers flip, here and nowhere else.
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
