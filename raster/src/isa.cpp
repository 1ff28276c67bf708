#include <hwy/targets.h>

#include <raster/isa.h>

namespace raster {

std::string_view toString(Isa isa) {
  switch (isa) {
  case Isa::Scalar:
    return "scalar";
  case Isa::Sse4:
    return "sse4";
  case Isa::Avx2:
    return "avx2";
  case Isa::Avx512:
    return "avx512";
  }
  return "?";
}

std::optional<Isa> parseIsa(std::string_view name) {
  if (name == "best")
    return bestIsa();
  for (Isa isa : {Isa::Scalar, Isa::Sse4, Isa::Avx2, Isa::Avx512})
    if (name == toString(isa))
      return isa;
  return std::nullopt;
}

bool isaSupported(Isa isa) {
  const int64_t have = hwy::SupportedTargets();
  switch (isa) {
  case Isa::Scalar:
    return true;
  case Isa::Sse4:
    return (have & HWY_SSE4) != 0;
  case Isa::Avx2:
    return (have & HWY_AVX2) != 0;
  case Isa::Avx512:
    return (have & HWY_AVX3) != 0;
  }
  return false;
}

std::vector<Isa> supportedIsas() {
  std::vector<Isa> out;
  for (Isa isa : {Isa::Scalar, Isa::Sse4, Isa::Avx2, Isa::Avx512})
    if (isaSupported(isa))
      out.push_back(isa);
  return out;
}

Isa bestIsa() {
  return supportedIsas().back();
}

int isaLanes(Isa isa) {
  switch (isa) {
  case Isa::Scalar:
    return 1;
  case Isa::Sse4:
    return 4;
  case Isa::Avx2:
    return 8;
  case Isa::Avx512:
    return 16;
  }
  return 1;
}

} // namespace raster
