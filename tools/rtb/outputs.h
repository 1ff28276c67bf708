// Output files written all or nothing: each under a temporary name first, all renamed at
// the end, so that a failure leaves nothing behind.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <projection/errors.h>

namespace rtb {

class Outputs {
public:
  explicit Outputs(std::filesystem::path dir) : dir_(std::move(dir)) {}
  ~Outputs() {
    std::error_code ec;
    for (const auto& [tmp, final] : files_)
      std::filesystem::remove(tmp, ec);
  }
  std::string temp(const std::string& name) {
    const std::filesystem::path tmp = dir_ / (".rtb-tmp-" + name);
    files_.emplace_back(tmp, dir_ / name);
    return tmp.string();
  }
  void commit() {
    for (const auto& [tmp, final] : files_)
      std::filesystem::rename(tmp, final);
    files_.clear();
  }

private:
  std::filesystem::path dir_;
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> files_;
};

// Creates the output directory; throws projection::InputError naming it when it cannot.
inline void makeOutputDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw projection::InputError(dir, 0, "", "cannot create the output directory");
}

} // namespace rtb
