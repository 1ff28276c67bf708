// libFuzzer target for digitiser templates: every template the parser accepts has its
// icons on the sheet, and pen strokes through it (at every icon and at points taken from
// the input) keep the state within its ranges (peel and lateral in [0, 1], the turntable
// in (-180, 180], the eye finite); everything else is one printable InputError.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include <projection/errors.h>
#include <scene/interaction.h>

namespace {

void check(bool ok) {
  if (!ok)
    std::abort();
}

void checkState(const scene::InteractionState& s) {
  for (double p : s.pose.peel)
    check(p >= 0.0 && p <= 1.0);
  check(s.pose.lateral >= 0.0 && s.pose.lateral <= 1.0);
  check(s.pose.turntableDeg > -180.0 && s.pose.turntableDeg <= 180.0);
  check(std::isfinite(s.eye.x) && std::isfinite(s.eye.y) && std::isfinite(s.eye.z));
  check(s.pose.popupT >= 0.0 && s.pose.popupT <= 1.0);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const scene::DigitiserTemplate t = scene::parseTemplate(text, "fuzz.toml");
    check(!t.icons.empty());
    for (const scene::TemplateIcon& i : t.icons) {
      const glm::dvec2 lo = i.kind == scene::IconKind::Peel || i.kind == scene::IconKind::Lateral
                                ? glm::min(i.start, i.end)
                                : i.centre - i.radiusMm;
      const glm::dvec2 hi = i.kind == scene::IconKind::Peel || i.kind == scene::IconKind::Lateral
                                ? glm::max(i.start, i.end)
                                : i.centre + i.radiusMm;
      check(lo.x >= 0 && lo.y >= 0 && hi.x <= t.sizeMm.x && hi.y <= t.sizeMm.y);
    }
    scene::InteractionState s;
    double time = 0;
    for (const scene::TemplateIcon& i : t.icons) {
      const glm::dvec2 at = i.kind == scene::IconKind::Peel || i.kind == scene::IconKind::Lateral
                                ? i.start
                                : i.centre + glm::dvec2(0.5 * i.radiusMm, 0.0);
      scene::applyPen(t, s, {time += 0.02, at, true});
      scene::applyPen(t, s, {time += 0.02, at + glm::dvec2(3.0, -7.0), true});
      scene::applyPen(t, s, {time += 0.02, at, false});
      scene::advance(s, 0.02);
      checkState(s);
    }
    // Points from the input's bytes, the pen down on every other.
    for (size_t k = 0; k + 4 <= size && k < 4096; k += 4) {
      const glm::dvec2 p(data[k] * t.sizeMm.x / 255.0, data[k + 1] * t.sizeMm.y / 255.0);
      scene::applyPen(t, s, {time += 0.02, p, (data[k + 2] & 1) != 0});
      scene::advance(s, data[k + 3] / 100.0);
      checkState(s);
    }
  } catch (const projection::InputError& e) {
    for (const char* c = e.what(); *c; ++c)
      if (static_cast<unsigned char>(*c) < 0x20)
        std::abort();
  }
  return 0;
}
