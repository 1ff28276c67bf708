// rtb phantom: the mummy from its CT scan (or a user's labelled volume), written out.
#pragma once

#include <cstdint>
#include <string>

namespace rtb {

struct PhantomRequest {
  std::string out = "phantom"; // the output directory
  std::string volume;          // a labelled volume to build from; empty: the scan
  uint64_t triangles = 124355; // the budget (Table 1's total by default)
};

struct PhantomResult {
  std::string summary; // what was built, with counts and times
};

// Writes into req.out: volume.nrrd and labels.seg.nrrd (the scan; with req.volume, none),
// <name>.off per Table 1 object, photographs.png (the composite), photograph_<view>.png
// (each picture), cameras.toml, phantom.json (counts, times). Built from scratch (not
// the cache). All or nothing. Throws
// projection::InputError for a bad volume (naming the file) or output directory.
PhantomResult runPhantom(const PhantomRequest& req);

} // namespace rtb
