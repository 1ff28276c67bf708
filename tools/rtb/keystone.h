// rtb keystone: the closed-loop check of a keystone matrix (docs/keystone.md). For each
// mode (none, paper-printed, paper, exact, and a user's matrix) it measures where the
// projector lands every point of the window, draws a dot pattern with our rasteriser,
// throws it onto the table with the projector model and finds the dots again.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace rtb {

struct KeystoneRequest {
  std::string site;   // empty: the built-in default
  std::string matrix; // optional JSON file: {"matrix": [[4 numbers] x 4 rows]}
  std::string outDir = "out/keystone";
};

struct KeystoneResult {
  bool ok = false;               // the checked matrix lands within the bound everywhere
  std::string checked;           // its name: the site's mode, or "matrix" with --matrix
  nlohmann::ordered_json report; // what keystone.json holds
  std::string summary;           // lines for the terminal
};

// Throws projection::InputError for bad input (a site without [projector], a malformed
// or unusable matrix file, an output directory that cannot be made); nothing is written
// then.
KeystoneResult runKeystone(const KeystoneRequest& request);

} // namespace rtb
