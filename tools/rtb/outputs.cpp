#include <array>
#include <atomic>
#include <csignal>
#include <cstring>
#include <system_error>

#include <fmt/format.h>
#include <rtb/outputs.h>
#include <unistd.h>

#include <projection/errors.h>

namespace rtb {
namespace fs = std::filesystem;
namespace {

// What a signal handler removes: the temporary files and created directories of the live
// Outputs, in fixed storage (a handler may not allocate), published by a count.
constexpr size_t kMaxCleanup = 256;
std::array<std::array<char, 4096>, kMaxCleanup> gCleanup;
std::array<bool, kMaxCleanup> gIsDirectory;
std::atomic<size_t> gCleanupCount{0};

void onSignal(int sig) {
  // Files first, then directories, deepest first (they were registered outermost first).
  const size_t n = gCleanupCount.load();
  for (size_t i = 0; i < n; ++i)
    if (!gIsDirectory[i])
      ::unlink(gCleanup[i].data());
  for (size_t i = n; i-- > 0;)
    if (gIsDirectory[i])
      ::rmdir(gCleanup[i].data());
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void registerCleanup(const fs::path& p, bool directory) {
  static const bool installed = [] {
    for (int sig : {SIGINT, SIGTERM, SIGHUP})
      std::signal(sig, onSignal);
    return true;
  }();
  (void)installed;
  const std::string s = p.string();
  const size_t i = gCleanupCount.load();
  if (i == kMaxCleanup || s.size() >= gCleanup[i].size())
    return; // not removed on a signal; still removed on an error
  std::memcpy(gCleanup[i].data(), s.c_str(), s.size() + 1);
  gIsDirectory[i] = directory;
  gCleanupCount.store(i + 1);
}

void clearCleanup() {
  gCleanupCount.store(0);
}

projection::InputError bad(const fs::path& p, const std::string& why) {
  return projection::InputError(p.string(), 0, "", why);
}

} // namespace

void checkOutputDirectory(const std::string& dir) {
  std::error_code ec;
  fs::path p = dir.empty() ? fs::path(".") : fs::path(dir);
  const fs::file_status st = fs::status(p, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st))
      throw bad(p, "cannot use as the output directory: it exists and is not a directory");
    if (::access(p.c_str(), W_OK | X_OK) != 0)
      throw bad(p,
                fmt::format("cannot write into the output directory ({})", std::strerror(errno)));
    return;
  }
  // The nearest ancestor that exists must be a directory we may write into.
  fs::path parent = fs::absolute(p, ec).parent_path();
  while (!parent.empty() && !fs::exists(parent, ec) && parent != parent.root_path())
    parent = parent.parent_path();
  if (!fs::is_directory(parent, ec))
    throw bad(p, fmt::format("cannot create the output directory: {} is not a directory",
                             parent.string()));
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    throw bad(p, fmt::format("cannot create the output directory in {} ({})", parent.string(),
                             std::strerror(errno)));
}

Outputs::Outputs(fs::path dir) : dir_(std::move(dir)) {
  checkOutputDirectory(dir_.string());
}

Outputs::~Outputs() {
  std::error_code ec;
  for (const auto& [tmp, final] : files_)
    fs::remove(tmp, ec);
  for (auto it = created_.rbegin(); it != created_.rend(); ++it)
    fs::remove(*it, ec); // only if empty: never what was there before
  clearCleanup();
}

std::string Outputs::temp(const std::string& name) {
  if (files_.empty() && !fs::is_directory(dir_)) {
    std::vector<fs::path> missing;
    for (fs::path p = fs::absolute(dir_); !fs::exists(p) && p != p.root_path(); p = p.parent_path())
      missing.push_back(p);
    for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
      std::error_code ec;
      if (!fs::create_directory(*it, ec) && !fs::is_directory(*it))
        throw bad(dir_, fmt::format("cannot create the output directory ({})", ec.message()));
      created_.push_back(*it);
      registerCleanup(*it, true);
    }
  }
  const fs::path tmp = dir_ / (".rtb-tmp-" + name);
  files_.emplace_back(tmp, dir_ / name);
  registerCleanup(tmp, false);
  return tmp.string();
}

void Outputs::commit() {
  for (const auto& [tmp, final] : files_) {
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(final, ec);
    if (fs::exists(st) && !fs::is_regular_file(st))
      throw bad(final, "cannot write the output file: a directory or other non-file has its name");
    if (!fs::exists(tmp))
      throw bad(final, "cannot write the output file (its temporary file is missing)");
  }
  for (const auto& [tmp, final] : files_) {
    std::error_code ec;
    fs::rename(tmp, final, ec);
    if (ec)
      throw bad(final, fmt::format("cannot write the output file ({})", ec.message()));
  }
  files_.clear();
  created_.clear();
  clearCleanup();
}

} // namespace rtb
