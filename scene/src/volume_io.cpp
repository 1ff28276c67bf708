// NRRD volumes through Teem's nrrd library.
//
// Body frame from the file's space: LPS millimetres (or RAS, turned to LPS) to body
// metres is x = L, y = S, z = -P (the body lies on its back, its front up).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <teem/nrrd.h>
#include <zlib.h>

#include <projection/errors.h>
#include <projection/input.h>
#include <scene/volume.h>

namespace scene {
namespace {

// Whether the gzip stream at the start of data decodes to at least `need` bytes, and on to its
// end (its check sum verified) or a while past them. Teem leaks its zlib state when a stream
// fails to decode (_nrrdGzOpen), so a gzip-encoded volume's data is decoded here first, and Teem
// reads only a stream that this accepts. The stream is decoded twice, here into a buffer of at
// most 1 MiB and then by Teem: keeping this decoding for Teem would hold a second copy of the
// voxels (up to 1 GiB), and a labelled volume is read once per phantom.
bool gzipDecodes(std::string_view data, size_t need) {
  if (data.size() > std::numeric_limits<uInt>::max())
    return false;
  z_stream z{};
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) // the gzip wrapper
    return false;
  const size_t most = need + (size_t(1) << 16); // past what Teem reads of a longer stream
  std::vector<unsigned char> out(std::min<size_t>(most, size_t(1) << 20));
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  size_t got = 0;
  int r = Z_OK;
  while (r == Z_OK && got < most) {
    z.next_out = out.data();
    z.avail_out = static_cast<uInt>(std::min(out.size(), most - got));
    const uInt before = z.avail_out;
    r = inflate(&z, Z_NO_FLUSH);
    got += before - z.avail_out;
  }
  inflateEnd(&z);
  return got >= need && (r == Z_OK || r == Z_STREAM_END);
}

std::string teemError() {
  char* e = biffGetDone(NRRD);
  std::string s = e ? e : "unknown error";
  std::free(e);
  // Teem's messages are several lines, the innermost last: keep that one.
  while (!s.empty() && s.back() == '\n')
    s.pop_back();
  const size_t nl = s.rfind('\n');
  if (nl != std::string::npos)
    s = s.substr(nl + 1);
  const size_t tag = s.find("] ");
  return tag != std::string::npos && s.front() == '[' ? s.substr(tag + 2) : s;
}

struct NrrdNix {
  void operator()(Nrrd* n) const { nrrdNix(n); } // the data is ours
};
struct NrrdNuke {
  void operator()(Nrrd* n) const { nrrdNuke(n); }
};
struct IoNix {
  void operator()(NrrdIoState* n) const { nrrdIoStateNix(n); }
};

// body <- LPS millimetres
glm::dmat4 bodyFromLps() {
  glm::dmat4 m(0.0);
  m[0] = {0.001, 0, 0, 0};  // L -> x
  m[1] = {0, 0, -0.001, 0}; // P -> -z
  m[2] = {0, 0.001, 0, 0};  // S -> y
  m[3] = {0, 0, 0, 1};
  return m;
}

template <class T>
void save(const std::filesystem::path& path, const Volume& v, const std::vector<T>& data, int type,
          bool segments) {
  std::unique_ptr<Nrrd, NrrdNix> n(nrrdNew());
  if (nrrdWrap_va(n.get(), const_cast<T*>(data.data()), type, 3, size_t(v.dims.x), size_t(v.dims.y),
                  size_t(v.dims.z)))
    throw std::runtime_error(fmt::format("{}: {}", path.string(), teemError()));
  nrrdSpaceSet(n.get(), nrrdSpaceLeftPosteriorSuperior);
  const glm::dmat4 lps = glm::inverse(bodyFromLps()) * v.bodyFromIndex;
  double dir[3][NRRD_SPACE_DIM_MAX] = {};
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c)
      dir[a][c] = lps[a][c];
  nrrdAxisInfoSet_va(n.get(), nrrdAxisInfoSpaceDirection, dir[0], dir[1], dir[2]);
  double origin[NRRD_SPACE_DIM_MAX] = {lps[3][0], lps[3][1], lps[3][2]};
  nrrdSpaceOriginSet(n.get(), origin);
  int kinds[3] = {nrrdKindDomain, nrrdKindDomain, nrrdKindDomain};
  nrrdAxisInfoSet_nva(n.get(), nrrdAxisInfoKind, kinds);
  if (segments) {
    nrrdKeyValueAdd(n.get(), "Segmentation_MasterRepresentation", "Binary labelmap");
    nrrdKeyValueAdd(n.get(), "Segmentation_ContainedRepresentationNames", "Binary labelmap|");
    for (size_t s = 0; s < v.segments.size(); ++s) {
      const Segment& g = v.segments[s];
      auto key = [&](const char* field) { return fmt::format("Segment{}_{}", s, field); };
      nrrdKeyValueAdd(n.get(), key("ID").c_str(), fmt::format("Segment_{}", g.label).c_str());
      nrrdKeyValueAdd(n.get(), key("Name").c_str(), g.name.c_str());
      nrrdKeyValueAdd(n.get(), key("LabelValue").c_str(), std::to_string(g.label).c_str());
      nrrdKeyValueAdd(n.get(), key("Layer").c_str(), "0");
      nrrdKeyValueAdd(n.get(), key("Color").c_str(),
                      fmt::format("{:.3f} {:.3f} {:.3f}", g.color.r, g.color.g, g.color.b).c_str());
    }
  } else {
    nrrdKeyValueAdd(n.get(), "unit", "Hounsfield");
  }
  std::unique_ptr<NrrdIoState, IoNix> io(nrrdIoStateNew());
  io->encoding = nrrdEncodingGzip;
  if (nrrdSave(path.c_str(), n.get(), io.get()))
    throw std::runtime_error(fmt::format("{}: {}", path.string(), teemError()));
}

} // namespace

void writeDensities(const Volume& v, const std::filesystem::path& path) {
  if (v.hu.size() != v.voxels())
    throw std::invalid_argument("writeDensities: the volume has no densities");
  save(path, v, v.hu, nrrdTypeShort, false);
}

void writeLabels(const Volume& v, const std::filesystem::path& path) {
  save(path, v, v.labels, nrrdTypeUChar, true);
}

Volume readLabelVolume(const std::string& path) {
  return parseLabelVolume(projection::readInputFile(path, "volume file", kMaxVolumeFileBytes),
                          path);
}

Volume parseLabelVolume(std::string bytes, const std::string& path) {
  auto fail = [&](const std::string& field, const std::string& why) {
    return projection::InputError(path, 0, field, why);
  };
  if (bytes.compare(0, 7, "NRRD000") != 0)
    throw fail("", "not a NRRD file (it must begin with \"NRRD000\")");
  // The header, line by line, before Teem sees it: Teem's parser copies some values into
  // fixed buffers (a long "type:" overflowed its stack under the fuzzer), so every line is
  // checked here against what a labelled volume needs. Only the fields below, each value
  // of at most kMaxValue printable characters; key/value pairs ("key:=value") with
  // printable keys and values of bounded length; comments. A detached data file is
  // refused: only what is in this file is read.
  constexpr size_t kMaxWord = 40, kMaxValue = 600, kMaxKeyValue = 4096;
  static const char* const kFields[] = {"type",
                                        "dimension",
                                        "sizes",
                                        "encoding",
                                        "endian",
                                        "space",
                                        "space dimension",
                                        "space directions",
                                        "space origin",
                                        "space units",
                                        "kinds",
                                        "spacings",
                                        "labels",
                                        "units",
                                        "content",
                                        "centers",
                                        "centerings",
                                        "thicknesses",
                                        "measurement frame",
                                        "axis mins",
                                        "axis maxs",
                                        "min",
                                        "max",
                                        "old min",
                                        "old max",
                                        "sample units"};
  const size_t headerEnd = bytes.find("\n\n");
  if (headerEnd == std::string::npos)
    throw fail("header", "the header does not end (no empty line before the data)");
  const std::string_view header = std::string_view(bytes).substr(0, headerEnd);
  for (size_t at = 0, line = 1; at < header.size(); ++line) {
    const size_t end = std::min(header.find('\n', at), header.size());
    const std::string_view l = header.substr(at, end - at);
    at = end + 1;
    auto bad = [&](const std::string& why) {
      return projection::InputError(path, int(line), "header", why);
    };
    for (char c : l)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
        throw bad("a control character in the header");
    if (line == 1 || l.empty() || l.front() == '#')
      continue;
    // A field: one of kFields, then ": " (whatever follows, ":=" included, is its value).
    const size_t colon = l.find(": ");
    const std::string_view name = colon == std::string_view::npos ? l : l.substr(0, colon);
    const bool field = colon != std::string_view::npos &&
                       std::find(std::begin(kFields), std::end(kFields), name) != std::end(kFields);
    if (!field) {
      if (name == "data file" || name == "datafile")
        throw projection::InputError(path, int(line), "data file",
                                     "a detached data file is not read (attach the data)");
      // Teem looks for the ":=" only before the first ": " (and names the key in its
      // message, through a fixed buffer, when it is not there).
      const size_t kv = l.find(":=");
      if (kv == std::string_view::npos || kv == 0 || kv > colon || l.size() > kMaxKeyValue)
        throw bad(fmt::format("neither a field of a labelled volume nor a key/value pair of at "
                              "most {} characters: {}",
                              kMaxKeyValue, projection::quote(l)));
      continue;
    }
    // Words (a type, an encoding, a space) are short; lists of numbers may be longer.
    const bool words = name == "type" || name == "encoding" || name == "endian" ||
                       name == "space" || name == "kinds" || name == "centers" ||
                       name == "centerings" || name == "space units" || name == "units";
    const size_t most = words ? kMaxWord : kMaxValue;
    if (l.size() - colon - 2 > most)
      throw bad(fmt::format("the value of {} is longer than {} characters", projection::quote(name),
                            most));
  }
  // The header first (Teem reads it without the data), so that its sizes are checked
  // before anything is allocated for them.
  auto open = [&] {
    FILE* f = fmemopen(bytes.data(), bytes.size(), "rb");
    if (!f)
      throw fail("", "cannot be read");
    return std::unique_ptr<FILE, int (*)(FILE*)>(f, &std::fclose);
  };
  std::unique_ptr<Nrrd, NrrdNuke> n(nrrdNew());
  bool gzip = false;
  {
    std::unique_ptr<NrrdIoState, IoNix> io(nrrdIoStateNew());
    io->skipData = AIR_TRUE;
    auto f = open();
    if (nrrdRead(n.get(), f.get(), io.get()))
      throw fail("header", teemError());
    gzip = io->encoding == nrrdEncodingGzip;
  }
  if (n->dim != 3)
    throw fail("dimension", fmt::format("a labelled volume has 3 dimensions, not {}", n->dim));
  size_t voxels = 1;
  for (unsigned a = 0; a < 3; ++a) {
    if (n->axis[a].size < 2)
      throw fail("sizes", "each axis needs 2 voxels at least");
    voxels *= n->axis[a].size;
    if (voxels > kMaxVolumeVoxels)
      throw fail("sizes", fmt::format("more than {} voxels", kMaxVolumeVoxels));
  }
  const int type = n->type;
  if (type != nrrdTypeUChar && type != nrrdTypeChar && type != nrrdTypeUShort &&
      type != nrrdTypeShort && type != nrrdTypeUInt && type != nrrdTypeInt)
    throw fail("type", "the labels must be integers");
  // Where the voxels are: space directions (and origin), or spacings.
  glm::dmat4 lps(1.0);
  if (n->space != nrrdSpaceUnknown) {
    if (n->space != nrrdSpaceLeftPosteriorSuperior && n->space != nrrdSpaceRightAnteriorSuperior)
      throw fail("space", "only left-posterior-superior and right-anterior-superior are read");
    if (n->spaceDim != 3)
      throw fail("space", "the space must have 3 dimensions");
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) {
        const double d = n->axis[a].spaceDirection[c];
        if (!std::isfinite(d))
          throw fail("space directions", "each axis needs a finite direction");
        lps[a][c] = d;
      }
    for (int c = 0; c < 3; ++c)
      lps[3][c] = std::isfinite(n->spaceOrigin[c]) ? n->spaceOrigin[c] : 0.0;
    if (n->space == nrrdSpaceRightAnteriorSuperior) {
      glm::dmat4 flip(1.0);
      flip[0][0] = flip[1][1] = -1.0;
      lps = flip * lps;
    }
  } else {
    for (int a = 0; a < 3; ++a) {
      const double s = n->axis[a].spacing;
      lps[a][a] = std::isfinite(s) && s > 0 ? s : 1.0;
    }
  }
  if (!(std::abs(glm::determinant(glm::dmat3(lps))) > 1e-12))
    throw fail("space directions", "the axes do not span space");

  Volume v;
  v.dims = {int(n->axis[0].size), int(n->axis[1].size), int(n->axis[2].size)};
  v.bodyFromIndex = bodyFromLps() * lps;
  // The segments: 3D Slicer's fields, Segment<N>_Name and Segment<N>_LabelValue.
  for (unsigned s = 0; s < 256; ++s) {
    auto get = [&](const char* field) {
      char* value = nrrdKeyValueGet(n.get(), fmt::format("Segment{}_{}", s, field).c_str());
      std::string out = value ? value : "";
      std::free(value);
      return std::pair(out, value != nullptr);
    };
    const auto [name, named] = get("Name");
    if (!named)
      break;
    const auto [label, labelled] = get("LabelValue");
    char* end = nullptr;
    const long l = labelled ? std::strtol(label.c_str(), &end, 10) : -1;
    if (!labelled || end == label.c_str() || *end != '\0' || l < 1 || l > 255)
      throw fail(fmt::format("Segment{}_LabelValue", s), "a label from 1 to 255 is needed");
    v.segments.push_back({name, static_cast<uint8_t>(l), glm::vec3(1.0f)});
  }
  if (v.segments.empty())
    throw fail("labels", "no labels are named (3D Slicer's Segment<N>_Name and "
                         "Segment<N>_LabelValue fields)");

  // Then the data, which follows the header's empty line.
  if (gzip &&
      !gzipDecodes(std::string_view(bytes).substr(headerEnd + 2), v.voxels() * nrrdTypeSize[type]))
    throw fail("data", "the gzip data does not decode to the volume's voxels");
  n.reset(nrrdNew());
  {
    auto f = open();
    if (nrrdRead(n.get(), f.get(), nullptr))
      throw fail("data", teemError());
  }
  bytes = {};
  v.labels.resize(v.voxels());
  for (size_t i = 0; i < v.voxels(); ++i) {
    const double value = nrrdDLookup[n->type](n->data, i);
    v.labels[i] = value >= 0 && value <= 255 ? static_cast<uint8_t>(value) : kLabelAir;
  }
  return v;
}

} // namespace scene
