// The synthetic CT scan of the child mummy: anatomy as signed distance functions in the
// body frame (metres), sampled at the voxel centres into labels and Hounsfield units.
//
// Each structure is a smooth union of a few primitives (ellipsoids, capsules, round
// cones), minus a few (the orbits, the nasal aperture); the skin is the body's outline
// (torso, head, face, neck, arms, legs, feet), the linen the body's "bundle" (the same
// shapes merged widely, so that legs and arms are wrapped together) grown by a thickness
// that counts the bands over each point: two criss-crossed spiral layers, and pads over
// the face and the feet. Rules that keep the surfaces apart (docs/scene.md):
//   - a bone or organ voxel closer than kBoneMargin to the outside of the skin is tissue
//     (the surfaces of skin and bones never meet);
//   - of two different bone or organ labels touching (26-neighbours), the later one in
//     Table 1's order gives way to tissue (no two objects share a surface).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include <scene/phantom.h>
#include <scene/volume.h>

#include "anatomy.h"

namespace scene {
namespace {

using glm::dvec2;
using glm::dvec3;

constexpr double kSkinLayer = 0.0035; // the dried skin, metres
constexpr double kBoneMargin = 0.006; // bones and organs stay this far inside the skin

double smin(double a, double b, double k) {
  if (k <= 0.0)
    return std::min(a, b);
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

// Primitives. Ellipsoid: the usual first-order bound (exact on the surface).
double sdEllipsoid(dvec3 p, dvec3 c, dvec3 r) {
  const dvec3 q = p - c;
  const double k0 = glm::length(q / r), k1 = glm::length(q / (r * r));
  return k1 > 0.0 ? k0 * (k0 - 1.0) / k1 : -std::min({r.x, r.y, r.z});
}

// A cone between spheres (a, ra) and (b, rb), capped by them.
double sdRoundCone(dvec3 p, dvec3 a, dvec3 b, double ra, double rb) {
  const dvec3 ba = b - a;
  const double l2 = glm::dot(ba, ba), rr = ra - rb, a2 = l2 - rr * rr, il2 = 1.0 / l2;
  const dvec3 pa = p - a;
  const double y = glm::dot(pa, ba), z = y - l2;
  const dvec3 xv = pa * l2 - ba * y;
  const double x2 = glm::dot(xv, xv), y2 = y * y * l2, z2 = z * z * l2;
  const double k = (rr > 0 ? 1.0 : rr < 0 ? -1.0 : 0.0) * rr * rr * x2;
  if ((z > 0 ? 1.0 : z < 0 ? -1.0 : 0.0) * a2 * z2 > k)
    return std::sqrt(x2 + z2) * il2 - rb;
  if ((y > 0 ? 1.0 : y < 0 ? -1.0 : 0.0) * a2 * y2 < k)
    return std::sqrt(x2 + y2) * il2 - ra;
  return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - ra;
}

struct Primitive {
  enum Kind { Ellipsoid, Cone } kind;
  dvec3 a, b; // Ellipsoid: centre, half-axes; Cone: the two ends
  double ra = 0, rb = 0;
  double eval(dvec3 p) const {
    return kind == Ellipsoid ? sdEllipsoid(p, a, b) : sdRoundCone(p, a, b, ra, rb);
  }
  void grow(dvec3& lo, dvec3& hi) const {
    if (kind == Ellipsoid) {
      lo = glm::min(lo, a - b), hi = glm::max(hi, a + b);
    } else {
      lo = glm::min(lo, glm::min(a - ra, b - rb)), hi = glm::max(hi, glm::max(a + ra, b + rb));
    }
  }
};
Primitive ell(dvec3 c, dvec3 r) {
  return {Primitive::Ellipsoid, c, r};
}
Primitive cone(dvec3 a, double ra, dvec3 b, double rb) {
  return {Primitive::Cone, a, b, ra, rb};
}
Primitive caps(dvec3 a, dvec3 b, double r) {
  return cone(a, r, b, r);
}

// A structure: the smooth union of `add` (blend k) minus `cut` (sharp); its label and
// whether it is bone (cortex and marrow densities) or an organ.
struct Structure {
  explicit Structure(uint8_t l) : label(l) {}
  uint8_t label = 0;
  std::vector<Primitive> add, cut;
  double k = 0.0;
  dvec3 lo{1e9}, hi{-1e9};
  double eval(dvec3 p) const {
    double d = 1e9;
    for (const Primitive& q : add)
      d = smin(d, q.eval(p), k);
    for (const Primitive& q : cut)
      d = std::max(d, -q.eval(p));
    return d;
  }
  void finish() {
    for (const Primitive& q : add)
      q.grow(lo, hi);
    lo -= dvec3(0.002), hi += dvec3(0.002);
  }
  bool near(dvec3 p) const {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
  }
};

uint8_t labelOf(PhantomObject o) {
  return static_cast<uint8_t>(static_cast<int>(o) + 1);
}

// The torso: elliptic cross-sections of half-width a(y) and half-depth b(y), resting on
// the back (centred at z = b), between y = -0.17 and 0.27, rounded at the ends.
struct TorsoPoint {
  double y, a, b;
};
constexpr TorsoPoint kTorso[] = {
    {-0.170, 0.098, 0.058}, {-0.110, 0.104, 0.060}, {-0.040, 0.094, 0.062}, {0.040, 0.098, 0.066},
    {0.140, 0.106, 0.070},  {0.220, 0.104, 0.068},  {0.270, 0.096, 0.062}};
double sdTorso(dvec3 p) {
  const size_t n = std::size(kTorso);
  const double y = std::clamp(p.y, kTorso[0].y, kTorso[n - 1].y);
  size_t i = 1;
  while (i + 1 < n && y > kTorso[i].y)
    ++i;
  const double l = (y - kTorso[i - 1].y) / (kTorso[i].y - kTorso[i - 1].y);
  const double f = 0.5 - 0.5 * std::cos(std::numbers::pi * l);
  const double a = kTorso[i - 1].a + f * (kTorso[i].a - kTorso[i - 1].a);
  const double b = kTorso[i - 1].b + f * (kTorso[i].b - kTorso[i - 1].b);
  const double d2 = (glm::length(dvec2(p.x / a, (p.z - b) / b)) - 1.0) * std::min(a, b);
  const double dy = std::max(kTorso[0].y - p.y, p.y - kTorso[n - 1].y);
  const dvec2 w(d2, dy);
  return glm::length(glm::max(w, 0.0)) + std::min(std::max(w.x, w.y), 0.0);
}

// The body's outline: torso, shoulders, neck, head, arms, legs, feet.
std::vector<Primitive> bodyParts() {
  std::vector<Primitive> v;
  v.push_back(caps({-0.095, 0.255, 0.062}, {0.095, 0.255, 0.062}, 0.046)); // shoulders
  v.push_back(cone({0, 0.285, 0.066}, 0.042, {0, 0.36, 0.082}, 0.040));    // neck
  v.push_back(ell({0, 0.42, 0.09}, {0.070, 0.085, 0.085}));                // cranium
  v.push_back(ell({0, 0.37, 0.10}, {0.062, 0.045, 0.070}));                // jaw and cheeks
  for (double s : {-1.0, 1.0}) {
    v.push_back(cone({s * 0.133, 0.252, 0.062}, 0.031, {s * 0.146, 0.072, 0.052}, 0.028));
    v.push_back(cone({s * 0.146, 0.072, 0.052}, 0.028, {s * 0.127, -0.098, 0.050}, 0.023));
    v.push_back(ell({s * 0.122, -0.148, 0.050}, {0.019, 0.046, 0.017})); // hand
    v.push_back(cone({s * 0.052, -0.110, 0.056}, 0.047, {s * 0.050, -0.300, 0.050}, 0.040));
    v.push_back(cone({s * 0.050, -0.300, 0.050}, 0.040, {s * 0.048, -0.465, 0.044}, 0.024));
    v.push_back(ell({s * 0.050, -0.492, 0.068}, {0.030, 0.021, 0.062})); // foot
  }
  return v;
}

// The face, added to the skin with a small blend: nose, brow, lips, chin, ears; the eyes
// set in.
std::vector<Primitive> faceParts() {
  return {cone({0, 0.418, 0.166}, 0.006, {0, 0.397, 0.186}, 0.010),    // nose
          caps({-0.034, 0.449, 0.163}, {0.034, 0.449, 0.163}, 0.008),  // brow
          caps({-0.016, 0.375, 0.168}, {0.016, 0.375, 0.168}, 0.0065), // upper lip
          caps({-0.014, 0.364, 0.166}, {0.014, 0.364, 0.166}, 0.0065), // lower lip
          ell({0, 0.347, 0.158}, {0.021, 0.014, 0.013}),               // chin
          ell({-0.072, 0.415, 0.09}, {0.009, 0.021, 0.013}),           // ears
          ell({0.072, 0.415, 0.09}, {0.009, 0.021, 0.013})};
}
const Primitive kEyes[] = {ell({-0.025, 0.428, 0.181}, {0.013, 0.010, 0.011}),
                           ell({0.025, 0.428, 0.181}, {0.013, 0.010, 0.011})};

} // namespace

LinenBands linenBands(glm::dvec3 p) {
  constexpr double kPitch = 0.046, kWidth = 0.056;
  const double phi = std::atan2(p.z - 0.07, p.x) / (2.0 * std::numbers::pi);
  LinenBands b;
  b.edge = 1.0;
  for (int l = 0; l < 2; ++l) {
    const double s = l == 0 ? p.y + kPitch * phi : p.y - kPitch * phi + 0.5 * kPitch;
    const double f = s - kPitch * std::floor(s / kPitch); // [0, pitch): a band starts at 0
    const int n = f < kWidth - kPitch ? 2 : 1;            // the previous band overlaps to here
    b.layers += n;
    // The outer layer's edges show: the nearer of the band's start and the overlap's end.
    if (l == 1)
      b.edge = std::min(f, std::abs(f - (kWidth - kPitch)));
    if (l == 1)
      b.along = s;
  }
  return b;
}

namespace {

struct Anatomy {
  std::vector<Primitive> body = bodyParts(), face = faceParts();
  std::vector<Structure> structures; // bones and organs, in Table 1's order

  // What of the outline can matter in the slice at y: the primitives within kReach of
  // it (further ones are more than the widest blend past a point within 5 cm of the
  // skin), and the slice's box in x and z beyond which every point is air.
  static constexpr double kReach = 0.16;
  struct Slice {
    std::vector<const Primitive*> body, face, eyes;
    bool torso = false;
    dvec2 lo{1e9}, hi{-1e9};
    bool outside(dvec3 p) const { return p.x < lo.x || p.x > hi.x || p.z < lo.y || p.z > hi.y; }
  };
  Slice slice(double y) const {
    Slice sl;
    auto take = [&](const Primitive& q, std::vector<const Primitive*>& into) {
      dvec3 lo(1e9), hi(-1e9);
      q.grow(lo, hi);
      if (y < lo.y - kReach || y > hi.y + kReach)
        return;
      into.push_back(&q);
      sl.lo = glm::min(sl.lo, dvec2(lo.x, lo.z)), sl.hi = glm::max(sl.hi, dvec2(hi.x, hi.z));
    };
    for (const Primitive& q : body)
      take(q, sl.body);
    for (const Primitive& q : face)
      take(q, sl.face);
    for (const Primitive& q : kEyes)
      take(q, sl.eyes);
    sl.torso = y > kTorso[0].y - kReach && y < std::end(kTorso)[-1].y + kReach;
    if (sl.torso)
      sl.lo = glm::min(sl.lo, dvec2(-0.11, 0.0)), sl.hi = glm::max(sl.hi, dvec2(0.11, 0.15));
    sl.lo -= dvec2(0.08), sl.hi += dvec2(0.08);
    return sl;
  }
  // The outline with the body's parts blended over `blend` metres, the face's over 6 mm,
  // the eyes set in or not.
  double outline(dvec3 p, const Slice& sl, double blend, bool eyes) const {
    double d = sl.torso ? sdTorso(p) : 1e9;
    for (const Primitive* q : sl.body)
      d = smin(d, q->eval(p), blend);
    for (const Primitive* q : sl.face)
      d = smin(d, q->eval(p), 0.006);
    if (eyes)
      for (const Primitive* q : sl.eyes)
        d = std::max(d, -q->eval(p) - 0.004);
    return d;
  }
  double skin(dvec3 p, const Slice& sl) const { return outline(p, sl, 0.022, true); }
  // The linen's inner surface: the body merged widely (legs, arms, neck filled in).
  double bundle(dvec3 p, const Slice& sl) const { return outline(p, sl, 0.045, false); }
  // Layers of bands over p (two spiral layers, each 2 where its bands overlap) and the
  // pads; the linen's thickness there.
  static int bandLayers(dvec3 p) { return linenBands(p).layers; }
  static double thickness(dvec3 p) {
    const double face = std::max(0.0, 1.0 - glm::length(p - dvec3(0, 0.40, 0.175)) / 0.07);
    const double feet = std::clamp((-0.43 - p.y) / 0.04, 0.0, 1.0);
    return 0.0055 + 0.0028 * bandLayers(p) + 0.007 * face * face * (3 - 2 * face) + 0.011 * feet;
  }
};

Structure skull() {
  Structure s{labelOf(PhantomObject::Skull)};
  s.k = 0.010;
  s.add = {ell({0, 0.43, 0.09}, {0.058, 0.066, 0.072}),                  // cranium
           ell({0, 0.382, 0.128}, {0.032, 0.022, 0.030}),                // maxilla
           caps({-0.040, 0.405, 0.140}, {-0.055, 0.410, 0.105}, 0.0065), // cheekbones
           caps({0.040, 0.405, 0.140}, {0.055, 0.410, 0.105}, 0.0065)};
  // The mandible: chin, body and rami.
  for (double x : {-1.0, 1.0}) {
    s.add.push_back(cone({0, 0.350, 0.148}, 0.008, {x * 0.038, 0.356, 0.120}, 0.0075));
    s.add.push_back(cone({x * 0.038, 0.356, 0.120}, 0.0075, {x * 0.042, 0.362, 0.090}, 0.0075));
    s.add.push_back(cone({x * 0.042, 0.362, 0.090}, 0.0075, {x * 0.045, 0.392, 0.084}, 0.006));
  }
  s.cut = {ell({-0.024, 0.426, 0.160}, {0.015, 0.014, 0.016}), // orbits
           ell({0.024, 0.426, 0.160}, {0.015, 0.014, 0.016}),
           ell({0, 0.398, 0.160}, {0.008, 0.012, 0.012})}; // nasal aperture
  return s;
}

std::vector<Structure> spine() {
  // 24 vertebrae from the atlas (y = 0.335) to the fifth lumbar (y = -0.07): body, arch,
  // spinous and transverse processes; then sacrum, hip bones and pubis.
  std::vector<Structure> v;
  const uint8_t label = labelOf(PhantomObject::Spine);
  for (int n = 0; n < 24; ++n) {
    const double y = 0.335 - n * (0.405 / 23.0);
    const double cervical = n < 7 ? 1.0 : 0.0, lumbar = n >= 19 ? 1.0 : 0.0;
    const double zc = 0.062 * cervical + 0.046 * (1 - cervical);
    const double w = 0.80 + 0.025 * n; // bodies grow towards the pelvis
    const double reach = cervical > 0 ? 0.55 : 1.0;
    Structure s{label};
    s.k = 0.004;
    s.add = {ell({0, y, zc}, {0.011 * w, 0.0062, 0.0095 * w}),
             caps({-0.007, y, zc - 0.009}, {0, y, zc - 0.020}, 0.0036),
             caps({0.007, y, zc - 0.009}, {0, y, zc - 0.020}, 0.0036),
             cone({0, y, zc - 0.020}, 0.0042, {0, y - 0.005, zc - 0.020 - 0.012 * reach}, 0.0036),
             caps({-0.008, y, zc - 0.013},
                  {-0.008 - (0.012 + 0.004 * lumbar) * reach, y, zc - 0.015}, 0.0036),
             caps({0.008, y, zc - 0.013}, {0.008 + (0.012 + 0.004 * lumbar) * reach, y, zc - 0.015},
                  0.0036)};
    v.push_back(s);
  }
  Structure pelvis{label};
  pelvis.k = 0.008;
  pelvis.add = {ell({0, -0.100, 0.038}, {0.028, 0.032, 0.011}), // sacrum
                ell({-0.052, -0.078, 0.048}, {0.034, 0.026, 0.009}),
                ell({0.052, -0.078, 0.048}, {0.034, 0.026, 0.009}), // iliac wings
                cone({-0.060, -0.098, 0.072}, 0.006, {0, -0.150, 0.098}, 0.0065),
                cone({0.060, -0.098, 0.072}, 0.006, {0, -0.150, 0.098}, 0.0065), // pubis
                caps({-0.045, -0.070, 0.045}, {-0.063, -0.100, 0.070}, 0.006),
                caps({0.045, -0.070, 0.045}, {0.063, -0.100, 0.070}, 0.006)};
  v.push_back(pelvis);
  return v;
}

std::vector<Structure> chest() {
  // 12 pairs of ribs from beside the vertebrae around to the front, falling towards it;
  // sternum; clavicles.
  std::vector<Structure> v;
  const uint8_t label = labelOf(PhantomObject::Chest);
  for (int i = 0; i < 12; ++i) {
    const double y0 = 0.245 - i * 0.0172;
    const double f = 0.62 + 0.38 * std::min(1.0, i / 4.0) - 0.08 * std::max(0.0, (i - 8) / 3.0);
    const double ax = 0.083 * f, az = 0.049, zc = 0.066;
    const double t0 = 0.45, t1 = i < 10 ? 2.75 : 2.0; // floating ribs end short
    for (double s : {-1.0, 1.0}) {
      Structure r{label};
      constexpr int kSegments = 8;
      for (int m = 0; m < kSegments; ++m) {
        auto at = [&](int q) {
          const double t = t0 + (t1 - t0) * q / kSegments;
          return dvec3(s * ax * std::sin(t), y0 - 0.038 * (t - t0) / (2.75 - t0),
                       zc - az * std::cos(t));
        };
        r.add.push_back(caps(at(m), at(m + 1), 0.0048));
      }
      v.push_back(r);
    }
  }
  Structure front{label};
  front.k = 0.006;
  front.add = {ell({0, 0.185, 0.118}, {0.010, 0.062, 0.005}), // sternum
               caps({-0.016, 0.252, 0.112}, {-0.098, 0.262, 0.082}, 0.0048),
               caps({0.016, 0.252, 0.112}, {0.098, 0.262, 0.082}, 0.0048)}; // clavicles
  v.push_back(front);
  return v;
}

std::vector<Structure> limbs() {
  std::vector<Structure> v;
  for (double s : {-1.0, 1.0}) {
    Structure arm{labelOf(PhantomObject::Arms)};
    arm.k = 0.006;
    arm.add = {ell({s * 0.130, 0.250, 0.062}, {0.013, 0.014, 0.013}), // humeral head
               cone({s * 0.133, 0.240, 0.061}, 0.0085, {s * 0.145, 0.082, 0.052}, 0.0075),
               ell({s * 0.145, 0.076, 0.052}, {0.013, 0.009, 0.009})}; // elbow
    v.push_back(arm);
    Structure fore{labelOf(PhantomObject::Arms)};
    fore.add = {caps({s * 0.150, 0.060, 0.059}, {s * 0.130, -0.092, 0.058}, 0.0052),  // radius
                caps({s * 0.140, 0.060, 0.043}, {s * 0.122, -0.092, 0.042}, 0.0050)}; // ulna
    fore.k = 0.006;
    v.push_back(fore);
    Structure hand{labelOf(PhantomObject::Arms)};
    hand.add = {ell({s * 0.122, -0.145, 0.050}, {0.012, 0.034, 0.0075})};
    v.push_back(hand);

    Structure femur{labelOf(PhantomObject::LegUpper)};
    femur.k = 0.008;
    femur.add = {ell({s * 0.066, -0.126, 0.055}, {0.013, 0.013, 0.013}),              // head
                 caps({s * 0.066, -0.126, 0.055}, {s * 0.078, -0.140, 0.053}, 0.008), // neck
                 cone({s * 0.074, -0.140, 0.054}, 0.0105, {s * 0.051, -0.278, 0.050}, 0.0085),
                 ell({s * 0.040, -0.287, 0.048}, {0.011, 0.012, 0.014}), // condyles
                 ell({s * 0.062, -0.287, 0.048}, {0.011, 0.012, 0.014})};
    v.push_back(femur);
    Structure patella{labelOf(PhantomObject::Knee)};
    patella.add = {ell({s * 0.051, -0.288, 0.074}, {0.012, 0.014, 0.006})};
    v.push_back(patella);
    Structure tibia{labelOf(PhantomObject::LegLower)};
    tibia.k = 0.008;
    tibia.add = {ell({s * 0.051, -0.314, 0.050}, {0.019, 0.008, 0.016}), // plateau
                 cone({s * 0.051, -0.314, 0.050}, 0.0095, {s * 0.048, -0.455, 0.047}, 0.0080),
                 ell({s * 0.048, -0.457, 0.047}, {0.011, 0.006, 0.010})};
    v.push_back(tibia);
    Structure fibula{labelOf(PhantomObject::LegLower)};
    fibula.add = {caps({s * 0.070, -0.325, 0.040}, {s * 0.066, -0.455, 0.040}, 0.0048)};
    v.push_back(fibula);
    Structure foot{labelOf(PhantomObject::LegLower)};
    foot.k = 0.008;
    foot.add = {ell({s * 0.050, -0.490, 0.074}, {0.017, 0.0095, 0.042}), // tarsals, metatarsals
                ell({s * 0.050, -0.486, 0.036}, {0.012, 0.012, 0.017})}; // heel
    v.push_back(foot);
  }
  return v;
}

std::vector<Structure> organs() {
  Structure liver{labelOf(PhantomObject::Liver)};
  liver.k = 0.02;
  liver.add = {ell({-0.030, 0.050, 0.070}, {0.044, 0.030, 0.034}),
               ell({0.012, 0.062, 0.080}, {0.030, 0.020, 0.022})};
  Structure heart{labelOf(PhantomObject::Heart)};
  heart.k = 0.01;
  heart.add = {ell({0.012, 0.165, 0.085}, {0.028, 0.034, 0.021}),
               cone({0.006, 0.185, 0.082}, 0.010, {0.0, 0.215, 0.078}, 0.007)}; // aorta root
  return {liver, heart};
}

bool boneLabel(uint8_t l) {
  return l >= 1 && l <= 7;
}
bool innerLabel(uint8_t l) {
  return l >= 1 && l <= 9;
}

// A deterministic noise in [-1, 1] per voxel.
double noise(uint32_t i, uint32_t j, uint32_t k, uint32_t seed) {
  uint32_t h = i * 0x9E3779B1u ^ (j + 0x7F4A7C15u) * 0x85EBCA77u ^ (k + seed) * 0xC2B2AE3Du;
  h ^= h >> 15, h *= 0x2C1B3C6Du, h ^= h >> 12, h *= 0x297A2D39u, h ^= h >> 15;
  return (h & 0xFFFF) / 32767.5 - 1.0;
}

} // namespace

Volume makeScan(const ScanParameters& sp) {
  const glm::ivec3 d = sp.dims;
  if (glm::any(glm::lessThan(d, glm::ivec3(16))) || glm::any(glm::greaterThan(d, glm::ivec3(1024))))
    throw std::invalid_argument("makeScan: the grid must have 16 to 1024 voxels a side");
  Volume vol;
  vol.dims = d;
  const double dx = sp.fieldOfViewM / d.x, dz = sp.fieldOfViewM / d.y, dy = sp.lengthM / d.z;
  // i -> +x, j -> -z, k -> +y; centred on x = 0, z = 0.10, y = -0.01.
  glm::dmat4 m(0.0);
  m[0] = {dx, 0, 0, 0};
  m[1] = {0, 0, -dz, 0};
  m[2] = {0, dy, 0, 0};
  m[3] = {-0.5 * sp.fieldOfViewM + 0.5 * dx, -0.01 - 0.5 * sp.lengthM + 0.5 * dy,
          0.10 + 0.5 * sp.fieldOfViewM - 0.5 * dz, 1.0};
  vol.bodyFromIndex = m;
  for (const PhantomObjectInfo& o : phantomObjects())
    vol.segments.push_back({std::string(o.name), labelOf(o.object), glm::vec3(o.material.color)});
  vol.segments.push_back({"tissue", kLabelTissue, {0.62f, 0.50f, 0.40f}});

  Anatomy an;
  an.structures.push_back(skull());
  for (std::vector<Structure> (*part)() : {&limbs, &chest, &spine, &organs})
    for (Structure& st : part())
      an.structures.push_back(std::move(st));
  for (Structure& st : an.structures)
    st.finish();
  std::stable_sort(an.structures.begin(), an.structures.end(),
                   [](const Structure& a, const Structure& b) { return a.label < b.label; });

  vol.labels.assign(vol.voxels(), kLabelAir);
  vol.hu.assign(vol.voxels(), -1000);
  tbb::parallel_for(0, d.z, [&](int k) {
    const double y = m[3].y + k * dy;
    const Anatomy::Slice outline = an.slice(y);
    std::vector<const Structure*> here; // structures this slice crosses
    for (const Structure& s : an.structures)
      if (y >= s.lo.y && y <= s.hi.y)
        here.push_back(&s);
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i) {
        const dvec3 p(m[3].x + i * dx, y, m[3].z - j * dz);
        const size_t at = vol.index(i, j, k);
        const double n = noise(i, j, k, sp.noiseSeed);
        const double s = outline.outside(p) ? 1.0 : an.skin(p, outline);
        if (s > 0.0) {
          if (s > 0.05 || an.bundle(p, outline) > Anatomy::thickness(p))
            vol.hu[at] = static_cast<int16_t>(-1000 + 4 * n);
          else {
            vol.labels[at] = labelOf(PhantomObject::Linen);
            vol.hu[at] = static_cast<int16_t>(-260 + 120 * Anatomy::bandLayers(p) + 25 * n);
          }
          continue;
        }
        if (s > -kSkinLayer) {
          vol.labels[at] = labelOf(PhantomObject::Skin);
          vol.hu[at] = static_cast<int16_t>(160 + 20 * n);
          continue;
        }
        uint8_t label = kLabelTissue;
        double inner = 0.0;
        if (s < -kBoneMargin)
          for (const Structure* st : here)
            if (st->near(p)) {
              const double e = st->eval(p);
              if (e <= 0.0) {
                label = st->label, inner = e;
                break;
              }
            }
        vol.labels[at] = label;
        double hu;
        if (boneLabel(label))
          hu = inner > -0.0025 ? 1250.0 : 420.0; // cortex, marrow
        else if (label == labelOf(PhantomObject::Liver))
          hu = 95.0;
        else if (label == labelOf(PhantomObject::Heart))
          hu = 70.0;
        else {
          // Dried tissue; the collapsed lungs inside the ribs are mostly air.
          const bool lungs =
              y > 0.09 && y < 0.245 && glm::length(dvec2(p.x / 0.075, (p.z - 0.066) / 0.042)) < 1.0;
          hu = lungs ? -720.0 : -140.0;
        }
        vol.hu[at] = static_cast<int16_t>(hu + 18 * n);
      }
  });

  // Different bones and organs never touch: the later label gives way.
  const std::vector<uint8_t> before = vol.labels;
  tbb::parallel_for(0, d.z, [&](int k) {
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i) {
        const uint8_t l = before[vol.index(i, j, k)];
        if (!innerLabel(l))
          continue;
        bool yield = false;
        for (int c = -1; c <= 1 && !yield; ++c)
          for (int b = -1; b <= 1 && !yield; ++b)
            for (int a = -1; a <= 1 && !yield; ++a) {
              const int x = i + a, yy = j + b, z = k + c;
              if (x < 0 || yy < 0 || z < 0 || x >= d.x || yy >= d.y || z >= d.z)
                continue;
              const uint8_t o = before[vol.index(x, yy, z)];
              yield = innerLabel(o) && o < l;
            }
        if (yield) {
          vol.labels[vol.index(i, j, k)] = kLabelTissue;
          vol.hu[vol.index(i, j, k)] = -140;
        }
      }
  });
  return vol;
}

} // namespace scene
