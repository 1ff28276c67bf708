#include <memory>
#include <stdexcept>

#include <OpenImageIO/imageio.h>

#include <scene/image_io.h>

namespace scene {
namespace {

void write(const std::string& path, int width, int height, int channels, OIIO::TypeDesc type,
           const void* pixels) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out)
    throw std::runtime_error(path + ": cannot create image writer (" + OIIO::geterror() + ")");
  OIIO::ImageSpec spec(width, height, channels, type);
  // Rows bottom-up in memory, top-down in the file: from the last row, a negative stride.
  const auto rowBytes =
      static_cast<OIIO::stride_t>(width) * channels * static_cast<OIIO::stride_t>(type.size());
  const char* top = static_cast<const char*>(pixels) + (height - 1) * rowBytes;
  if (!out->open(path, spec) ||
      !out->write_image(type, top, OIIO::AutoStride, -rowBytes, OIIO::AutoStride) || !out->close())
    throw std::runtime_error(path + ": cannot write image (" + out->geterror() + ")");
}

} // namespace

void writeRgba8(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba) {
  write(path, width, height, 4, OIIO::TypeDesc::UINT8, rgba.data());
}

void writeFloat(const std::string& path, int width, int height, const std::vector<float>& values) {
  write(path, width, height, 1, OIIO::TypeDesc::FLOAT, values.data());
}

void writeUint32(const std::string& path, int width, int height,
                 const std::vector<uint32_t>& values) {
  write(path, width, height, 1, OIIO::TypeDesc::UINT32, values.data());
}

} // namespace scene
