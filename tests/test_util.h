// Shared by the tests that touch files or run the rtb program.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include <sys/wait.h>
#include <unistd.h>

#include <scene/mesh.h>

namespace testutil {

namespace fs = std::filesystem;

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// A scratch directory of the test's own, removed afterwards.
struct Scratch {
  fs::path dir;
  Scratch() {
    static int n = 0;
    dir = fs::temp_directory_path() /
          ("rtb_test_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  // Writes a file into the directory and returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name, std::ios::binary) << text;
    return (dir / name).string();
  }
};

struct Run {
  int exitCode = -1;
  std::string out, err;
};

// Runs the rtb program with the arguments (a shell command line), capturing its output;
// `env` (NAME=value ...) is set for it alone; `cwd`, when given, is where it runs.
inline Run rtb(const std::string& args, const std::string& env = "", const fs::path& cwd = {}) {
  Scratch s;
  const std::string cmd = (cwd.empty() ? "" : "cd \"" + cwd.string() + "\" && ") + env +
                          (env.empty() ? "" : " ") + "\"" + RTB_EXECUTABLE + "\" " + args + " >\"" +
                          (s.dir / "stdout").string() + "\" 2>\"" + (s.dir / "stderr").string() +
                          "\"";
  const int status = std::system(cmd.c_str());
  Run r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(s.dir / "stdout");
  r.err = slurp(s.dir / "stderr");
  return r;
}

// Each directed edge once and its reverse once: closed, manifold, consistently oriented.
inline bool closedAndOriented(const scene::Mesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (size_t t = 0; t < m.indices.size(); t += 3)
    for (int k = 0; k < 3; ++k)
      ++edges[{m.indices[t + k], m.indices[t + (k + 1) % 3]}];
  for (const auto& [e, n] : edges)
    if (n != 1 || !edges.count({e.second, e.first}))
      return false;
  return true;
}

} // namespace testutil
