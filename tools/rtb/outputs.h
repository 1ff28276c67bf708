// Output files written all or nothing. Each file is written under a temporary name in the
// output directory first; commit() checks every final name (none may be a directory or
// anything but a regular file) before it renames any. Until then nothing of the run is
// visible: an Outputs that is destroyed uncommitted (an error) removes its temporary files
// and the directories it created, and so does SIGINT, SIGTERM or SIGHUP while it is alive
// (SIGKILL cannot be caught: its temporary files, ".rtb-tmp-*", stay).
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace rtb {

// Checks, before any work, that `dir` is or can be made an output directory: an existing
// directory, or a path whose nearest existing ancestor is a writable directory. Creates
// nothing. Throws projection::InputError naming it otherwise.
void checkOutputDirectory(const std::string& dir);

class Outputs {
public:
  // Checks the directory (checkOutputDirectory); creates it with the first file.
  explicit Outputs(std::filesystem::path dir);
  ~Outputs();
  Outputs(const Outputs&) = delete;
  Outputs& operator=(const Outputs&) = delete;

  // The temporary path to write the output `name` to.
  std::string temp(const std::string& name);
  // Renames every file to its final name; throws projection::InputError naming the first
  // final name that is taken by a directory (or another non-file), renaming none.
  void commit();

private:
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> created_; // directories made here, deepest last
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> files_;
};

} // namespace rtb
