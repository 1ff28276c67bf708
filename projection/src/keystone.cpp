#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include <projection/errors.h>
#include <projection/keystone.h>

namespace projection {
namespace {

constexpr std::array<dvec2, 4> kViewportCorners = {dvec2(-1.0, -1.0), dvec2(1.0, -1.0),
                                                   dvec2(1.0, 1.0), dvec2(-1.0, 1.0)};

// The x, y, w part of a 4x4 acting on clip coordinates, as a 3x3 on (x, y, w).
dmat3 xywPart(const dmat4& K) {
  constexpr int idx[3] = {0, 1, 3};
  dmat3 m(0.0);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      m[c][r] = K[idx[c]][idx[r]];
  return m;
}

// Embeds a homography M on (x, y, w) into a 4x4 with the given z row.
dmat4 embed(const dmat3& M, const dvec4& zRow) {
  const dvec3 r0 = row(M, 0), r1 = row(M, 1), r2 = row(M, 2);
  return mat4FromRows(dvec4(r0.x, r0.y, 0.0, r0.z), dvec4(r1.x, r1.y, 0.0, r1.z), zRow,
                      dvec4(r2.x, r2.y, 0.0, r2.z));
}

// Eye-space depth (along -n) whose NDC z is `z`, for glFrustum near n, far f.
double distanceAtNdcZ(double z, double n, double f) {
  const double denom = (f + n) - z * (f - n);
  if (!(denom > 0.0))
    return std::numeric_limits<double>::infinity();
  return 2.0 * f * n / denom;
}

// The projector's height above the window plane, (position - C) . n: > 0 in front (the
// viewer's side), < 0 behind it (rear projection, as on a CAVE wall); not in the plane.
double projectorHeight(const Viewing& v, const ProjectorModel& p) {
  const double height = glm::dot(p.parameters().position - v.C, v.n);
  if (!(std::abs(height) > 1e-9))
    throw SetupError("projector.position",
                     fmt::format("must not lie in the window plane ((position - window.centre) "
                                 ". normal = {:.6g} m)",
                                 height));
  return height;
}

// The paper's matrix (eq. 14) is made for a projector on the viewer's side.
void requireViewerSide(const Viewing& v, const ProjectorModel& p) {
  const double height = projectorHeight(v, p);
  if (!(height > 0.0))
    throw SetupError("projector.position",
                     fmt::format("must be on the viewer's side of the window plane for the "
                                 "paper's matrix ((position - window.centre) . normal = {:.6g} m); "
                                 "a rear projector needs keystone = \"exact\"",
                                 height));
}

} // namespace

dmat4 withZRow(dmat4 K, ZRow zRow, const Viewing& v, const std::string& field) {
  setRow(K, 2, dvec4(0.0, 0.0, 1.0, 0.0)); // the paper's row, to measure g first
  const double c = analyseKeystone(K, v, field).gMin;
  if (zRow == ZRow::Normalised)
    setRow(K, 2, dvec4(0.0, 0.0, c, 0.0));
  else if (zRow == ZRow::NearExact)
    setRow(K, 2, c * dvec4(0.0, 0.0, 1.0, 1.0) - row(K, 3)); // z' = c (z + w) - w'
  return K;
}

std::optional<DepthAt> depthAt(const dmat4& K, const Viewing& v, const dvec2& projectorNdc) {
  const dmat3 G = glm::inverse(xywPart(K)); // projector NDC -> window NDC, homogeneous
  const dvec3 qh = G * dvec3(projectorNdc, 1.0);
  if (!(qh.z > 0.0))
    return std::nullopt;
  const dvec4 kz = row(K, 2);
  const dvec2 q = dvec2(qh) / qh.z;
  DepthAt a;
  a.g = 1.0 / qh.z; // M (q, 1) = (p, 1) / qh.z
  auto ndcZ = [&](double z) { return (kz.x * q.x + kz.y * q.y + kz.z * z + kz.w) / a.g; };
  auto sourceZ = [&](double target) { // the NDC z before K that lands at `target`
    return (target * a.g - kz.x * q.x - kz.y * q.y - kz.w) / kz.z;
  };
  a.nearNdc = ndcZ(-1.0);
  a.farNdc = ndcZ(1.0);
  a.rangeUsed = 0.5 * (a.farNdc - a.nearNdc);
  a.effectiveNear = distanceAtNdcZ(sourceZ(-1.0), v.near, v.far);
  a.effectiveFar = distanceAtNdcZ(sourceZ(1.0), v.near, v.far);
  constexpr double kSlack = 1e-12;
  a.clipsKept = a.nearNdc < -1.0 - kSlack || a.farNdc > 1.0 + kSlack;
  return a;
}

std::string_view toString(KeystoneMode m) {
  switch (m) {
  case KeystoneMode::None:
    return "none";
  case KeystoneMode::PaperPrinted:
    return "paper-printed";
  case KeystoneMode::Paper:
    return "paper";
  case KeystoneMode::Exact:
    return "exact";
  }
  return "?";
}

std::string_view toString(ZRow z) {
  switch (z) {
  case ZRow::Paper:
    return "paper";
  case ZRow::Normalised:
    return "normalised";
  case ZRow::NearExact:
    return "near-exact";
  }
  return "?";
}

std::optional<KeystoneMode> parseKeystoneMode(std::string_view s) {
  for (KeystoneMode m :
       {KeystoneMode::None, KeystoneMode::PaperPrinted, KeystoneMode::Paper, KeystoneMode::Exact})
    if (s == toString(m))
      return m;
  return std::nullopt;
}

std::optional<ZRow> parseZRow(std::string_view s) {
  for (ZRow z : {ZRow::Paper, ZRow::Normalised, ZRow::NearExact})
    if (s == toString(z))
      return z;
  return std::nullopt;
}

ZRow defaultZRow(KeystoneMode m) {
  return m == KeystoneMode::Exact ? ZRow::NearExact : ZRow::Paper;
}

dmat4 paperPrintedMatrix(double D, double alpha) {
  const double s = std::sin(alpha), c = std::cos(alpha);
  return mat4FromRows(dvec4(D, 0.0, 0.0, 0.0), dvec4(0.0, D * c, 0.0, s), dvec4(0.0, 0.0, 1.0, 0.0),
                      dvec4(0.0, 0.0, 0.0, D));
}

dmat4 paperCorrectedMatrix(double D, double alpha) {
  const double s = std::sin(alpha), c = std::cos(alpha);
  return mat4FromRows(dvec4(D, 0.0, 0.0, 0.0), dvec4(0.0, D * c, 0.0, 0.0),
                      dvec4(0.0, 0.0, 1.0, 0.0), dvec4(0.0, s, 0.0, D));
}

namespace {

// diag(s_x, s_y, 1, 1): lengths on the projector's image plane at distance D, in units of the
// window's (width/2, height/2), to the projector's NDC.
dmat4 toProjectorImage(const PaperParameters& pp) {
  return mat4FromRows(dvec4(pp.scaleX, 0, 0, 0), dvec4(0, pp.scaleY, 0, 0), dvec4(0, 0, 1, 0),
                      dvec4(0, 0, 0, 1));
}

} // namespace

dmat4 paperPrintedScaled(const PaperParameters& pp) {
  return toProjectorImage(pp) * paperPrintedMatrix(pp.Dn, pp.alpha);
}

dmat4 paperCorrectedUnscaled(const PaperParameters& pp) {
  return paperCorrectedMatrix(pp.D, pp.alpha);
}

PaperParameters paperParameters(const Viewing& v, const ProjectorModel& p) {
  requireViewerSide(v, p);
  const dvec3& a = p.axis();
  const double towards = -glm::dot(a, v.n);
  if (!(towards > 0.0))
    throw SetupError("projector.look_at", "the optical axis must point towards the window plane");
  PaperParameters pp;
  const dvec3 position = p.parameters().position;
  pp.D = glm::dot(position - v.C, v.n) / towards; // distance along the axis to the plane
  pp.axisHit = position + pp.D * a;
  pp.axisHitNdc = v.windowNdc(pp.axisHit);
  pp.sinAlpha = glm::dot(v.u, a); // a point y metres along u lies D + sin(a) y along the axis
  pp.cosAlpha = std::sqrt(std::max(0.0, 1.0 - pp.sinAlpha * pp.sinAlpha));
  pp.alpha = std::asin(pp.sinAlpha);
  pp.horizontalTilt = glm::dot(v.h, a);
  pp.roll = std::atan2(glm::dot(glm::cross(v.h, p.right()), a), glm::dot(v.h, p.right()));
  pp.lensShift = p.parameters().lensShift;
  pp.Dn = 2.0 * pp.D / v.height;
  const double throwRatio = p.parameters().throwRatio;
  pp.scaleX = v.width * throwRatio / pp.D;
  pp.scaleY = v.height * throwRatio / (pp.D * p.aspect());
  return pp;
}

dmat3 windowNdcFromProjectorNdc(const Viewing& v, const ProjectorModel& p) {
  const double height = projectorHeight(v, p); // either side: rear projection is mirrored
  const Projector& pr = p.parameters();
  // dir(x, y) = A (x, y, 1): the projector's lens model (projector.h).
  const double k = p.aspect() / pr.throwRatio;
  const dmat3 A(p.right() * (0.5 / pr.throwRatio), p.up() * (0.5 * k),
                p.axis() + p.right() * (pr.lensShift.x / pr.throwRatio) +
                    p.up() * (pr.lensShift.y * k));
  // The ray position + t dir meets the plane at Q with (Q - C) (n . dir) = e (n . dir) - e_n dir,
  // e = position - C, e_n = e . n: homogeneous in dir, with weight n . dir.
  const dvec3 e = pr.position - v.C;
  const double en = glm::dot(e, v.n);
  const dmat3 R =
      mat3FromRows(glm::dot(e, v.h) * v.n - en * v.h, glm::dot(e, v.u) * v.n - en * v.u, v.n);
  const dmat3 S = mat3FromRows(dvec3(2.0 / v.width, 0.0, 0.0), dvec3(0.0, 2.0 / v.height, 0.0),
                               dvec3(0.0, 0.0, 1.0));
  dmat3 G = S * R * A;
  // n . dir(0, 0): towards the plane it is negative from the front, positive from behind.
  const double centreWeight = row(G, 2).z;
  if (!(centreWeight * height < 0.0))
    throw SetupError("projector.look_at",
                     "the projector looks away from the window plane: the centre of its image "
                     "never reaches it");
  G /= centreWeight;
  for (const dvec2& corner : kViewportCorners) {
    if (!(glm::dot(row(G, 2), dvec3(corner, 1.0)) > 0.0))
      throw SetupError("projector.look_at",
                       fmt::format("the corner ({:+g}, {:+g}) of the projector's image never "
                                   "reaches the window plane, so w' would change sign over the "
                                   "viewport; aim the projector lower or use a longer throw",
                                   corner.x, corner.y));
  }
  return G;
}

DepthEffect analyseKeystone(const dmat4& K, const Viewing& v, const std::string& field) {
  double scale = 0.0;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(K[c][r]))
        throw SetupError(field, "the keystone matrix must be finite");
      scale = std::max(scale, std::abs(K[c][r]));
    }
  for (int r : {0, 1, 3})
    if (std::abs(K[2][r]) > 1e-12 * scale)
      throw SetupError(field, fmt::format("the keystone matrix must not feed z into row {} (its "
                                          "column 3 must be zero outside the z row)",
                                          r + 1));
  const dmat3 M = xywPart(K);
  const double det = glm::determinant(M);
  if (!std::isfinite(det) || std::abs(det) <= 1e-300)
    throw SetupError(field, "the keystone matrix is singular on (x, y, w)");
  const dvec4 kz = row(K, 2);
  if (!(kz.z > 0.0))
    throw SetupError(field,
                     "the keystone's z row must keep depth ordering (its z entry must be > 0)");

  DepthEffect e;
  e.gMin = e.nearNdcMin = e.farNdcMin = e.rangeUsedMin = std::numeric_limits<double>::infinity();
  e.effectiveNearMin = e.effectiveFarMin = std::numeric_limits<double>::infinity();
  e.gMax = e.nearNdcMax = e.farNdcMax = e.rangeUsedMax = -std::numeric_limits<double>::infinity();
  e.effectiveNearMax = e.effectiveFarMax = -std::numeric_limits<double>::infinity();
  auto widen = [](double& lo, double& hi, double x) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  };
  for (const dvec2& corner : kViewportCorners) {
    const std::optional<DepthAt> a = depthAt(K, v, corner);
    if (!a)
      throw SetupError(field, fmt::format("w' must stay > 0 over the whole viewport, but it does "
                                          "not at the projector corner ({:+g}, {:+g})",
                                          corner.x, corner.y));
    widen(e.gMin, e.gMax, a->g);
    widen(e.nearNdcMin, e.nearNdcMax, a->nearNdc);
    widen(e.farNdcMin, e.farNdcMax, a->farNdc);
    widen(e.rangeUsedMin, e.rangeUsedMax, a->rangeUsed);
    widen(e.effectiveNearMin, e.effectiveNearMax, a->effectiveNear);
    widen(e.effectiveFarMin, e.effectiveFarMax, a->effectiveFar);
    e.clipsKeptGeometry = e.clipsKeptGeometry || a->clipsKept;
  }
  e.orderingKept = true; // kz.z > 0 and g > 0 were checked above
  return e;
}

Keystone computeKeystone(KeystoneMode mode, std::optional<ZRow> zRow, const Viewing& v,
                         const ProjectorModel* projector) {
  Keystone k;
  k.mode = mode;
  k.zRow = zRow.value_or(defaultZRow(mode));
  const std::string field = "projector.keystone";
  if (mode == KeystoneMode::None) {
    k.matrix = dmat4(1.0);
    k.depth = analyseKeystone(k.matrix, v, field);
    return k;
  }
  if (projector == nullptr)
    throw SetupError(field, fmt::format("mode \"{}\" needs a [projector]", toString(mode)));
  if (mode == KeystoneMode::PaperPrinted && k.zRow != ZRow::Paper)
    throw SetupError("projector.z_row",
                     "paper-printed is eq. 14 exactly as printed; its z row cannot be changed");

  switch (mode) {
  case KeystoneMode::PaperPrinted: {
    k.paper = paperParameters(v, *projector);
    k.matrix = paperPrintedMatrix(k.paper->D, k.paper->alpha);
    break;
  }
  case KeystoneMode::Paper: {
    k.paper = paperParameters(v, *projector);
    const PaperParameters& pp = *k.paper;
    k.matrix =
        withZRow(toProjectorImage(pp) * paperCorrectedMatrix(pp.Dn, pp.alpha), k.zRow, v, field);
    break;
  }
  case KeystoneMode::Exact: {
    const dmat3 M = glm::inverse(windowNdcFromProjectorNdc(v, *projector));
    k.matrix = withZRow(embed(M, dvec4(0.0, 0.0, 1.0, 0.0)), k.zRow, v, field);
    break;
  }
  case KeystoneMode::None:
    break;
  }
  k.depth = analyseKeystone(k.matrix, v, field);
  return k;
}

} // namespace projection
