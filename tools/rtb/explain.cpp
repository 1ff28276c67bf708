#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <rtb/explain.h>
#include <rtb/json.h>

#include <projection/errors.h>
#include <projection/landing.h>

namespace rtb {
namespace {

using namespace projection;
using nlohmann::ordered_json;

std::string vec(const dvec3& v) {
  return fmt::format("({:10.6f}, {:10.6f}, {:10.6f})", v.x, v.y, v.z);
}
std::string vec(const dvec2& v) {
  return fmt::format("({:10.6f}, {:10.6f})", v.x, v.y);
}

ordered_json json(const dvec3& v) {
  return rtb::jsonVec(v);
}
ordered_json json(const dvec2& v) {
  return rtb::jsonVec(v);
}
ordered_json json(const dmat4& m) {
  return rtb::jsonRows(m);
}
// Infinity is not JSON; an unbounded distance is written as null.
ordered_json jsonDistance(double d) {
  return rtb::jsonNumber(d);
}

// One worksheet line: "  name = equation ........ value".
void line(std::string& out, std::string_view lhs, std::string_view value) {
  fmt::format_to(std::back_inserter(out), "  {:<44} = {}\n", lhs, value);
}

std::string distance(double d) {
  return std::isfinite(d) ? fmt::format("{:.6f} m", d) : "unbounded";
}

// The share of the projector's pixels where nothing is clipped as far (rtb keystone's depth
// sweep counts the same pixels); none without a projector.
std::optional<double> farUnboundedShare(const SiteProjection& sp) {
  if (!sp.projector)
    return std::nullopt;
  return farUnboundedFraction(sp.keystone.matrix, sp.viewing, *sp.projector);
}

// Whether K keeps depths the undistorted frustum clips: its effective near nearer than the
// frustum's near somewhere, or its effective far farther than the frustum's far.
bool keepsClipped(const DepthEffect& e, const Viewing& v) {
  constexpr double kSlack = 1e-9;
  return e.effectiveNearMin < v.near * (1.0 - kSlack) || e.effectiveFarMax > v.far * (1.0 + kSlack);
}

void matrix3(std::string& out, const dmat3& m) {
  for (int r = 0; r < 3; ++r)
    fmt::format_to(std::back_inserter(out), "      [ {:13.6f} {:13.6f} {:13.6f} ]\n", m[0][r],
                   m[1][r], m[2][r]);
}

void matrix4(std::string& out, const dmat4& m) {
  for (int r = 0; r < 4; ++r) {
    const dvec4 x = row(m, r);
    fmt::format_to(std::back_inserter(out), "      [ {:13.6f} {:13.6f} {:13.6f} {:13.6f} ]\n", x.x,
                   x.y, x.z, x.w);
  }
}

void matrix(std::string& out, std::string_view title, std::string_view note, const dmat4& m) {
  auto o = std::back_inserter(out);
  fmt::format_to(o, "\n  {}\n", title);
  if (!note.empty())
    fmt::format_to(o, "  {}\n", note);
  fmt::format_to(o, "    mathematics (rows; p' = M p with column vectors):\n");
  matrix4(out, m);
  fmt::format_to(o, "    GL column-major array (glLoadMatrixd / glMultMatrixd):\n      {{");
  const auto a = glColumnMajor(m);
  for (size_t i = 0; i < a.size(); ++i)
    fmt::format_to(o, "{}{:.10g}{}", i % 4 == 0 && i ? "\n        " : " ", a[i],
                   i + 1 < a.size() ? "," : " }\n");
  fmt::format_to(o, "    row-vector convention (p' = p M^T; the rows of M^T):\n");
  matrix4(out, glm::transpose(m));
}

std::string_view modeEquation(KeystoneMode m) {
  switch (m) {
  case KeystoneMode::None:
    return "K = I: the framebuffer is the eye's image of the window, undistorted";
  case KeystoneMode::PaperPrinted:
    return "eq. 14 exactly as printed, read with column vectors: y' = D cos(alpha) y + "
           "sin(alpha) w, w' = D w, D in metres (violates eq. 13)";
  case KeystoneMode::Paper:
    return "eq. 14 corrected: x' = Dn x, y' = Dn cos(alpha) y, w' = sin(alpha) y + Dn w, Dn = "
           "2 D / height, then scaled to the projector's image at distance D";
  case KeystoneMode::Exact:
    return "the homography from window NDC to projector NDC, from the projector's pose, throw "
           "ratio, lens shift and resolution";
  }
  return "";
}

std::string_view zRowEquation(ZRow z) {
  switch (z) {
  case ZRow::Paper:
    return "[0 0 1 0]: NDC z divided by g = w'/w per pixel";
  case ZRow::Normalised:
    return "[0 0 c 0], c = min g: nothing the frustum keeps is clipped";
  case ZRow::NearExact:
    return "c [0 0 1 1] - (w' row), c = min g: the near plane stays at NDC z = -1";
  }
  return "";
}

// The window's corners and centre pushed through the matrices, and back through the
// projector model: the closed loop in numbers.
struct Probe {
  std::string name;
  dvec3 world;
  dvec3 eyeNdc;             // (frustum T) world, divided
  dvec2 projectorNdc;       // K applied
  std::optional<dvec3> lit; // where the projector puts that pixel on the window plane
};

std::vector<Probe> probes(const SiteProjection& sp) {
  const Viewing& v = sp.viewing;
  std::vector<Probe> out;
  const std::pair<const char*, dvec3> points[] = {
      {"C1", v.C1}, {"C2", v.C2}, {"C3", v.C3}, {"C4", v.C2 + v.C3 - v.C1}, {"C", v.C}};
  for (auto& [name, p] : points) {
    Probe pr{name, p, transformPoint(v.clipFromView * v.viewFromWorld, p), dvec2(0.0),
             std::nullopt};
    pr.projectorNdc = dvec2(transformPoint(sp.clipFromWorld, p));
    if (sp.projector)
      pr.lit = sp.projector->litPoint(pr.projectorNdc, Plane{v.C, v.n});
    out.push_back(pr);
  }
  return out;
}

// The keystone as a student computes it (docs/projection.md, 3.1 to 3.3): D, alpha, Dn, s,
// K_paper = diag(s) K14(Dn, alpha), K_exact = K_paper / Dn where the paper's assumptions
// hold, and the exact homography G with M = G^-1.
struct ByHand {
  PaperParameters pp;
  dvec3 fromAxisHit{0.0}; // PS - H
  dmat4 paper{1.0}, paperOverDn{1.0};
  dmat3 G{1.0}, M{1.0};
  double paperVsExact = 0.0; // max |K_paper / Dn - K_exact| over the x, y, w rows
};

std::optional<ByHand> byHand(const SiteProjection& sp) {
  if (!sp.projector)
    return std::nullopt;
  ByHand b;
  try {
    b.pp = paperParameters(sp.viewing, *sp.projector);
    b.G = windowNdcFromProjectorNdc(sp.viewing, *sp.projector);
    b.paper = computeKeystone(KeystoneMode::Paper, ZRow::Paper, sp.viewing, &*sp.projector).matrix;
  } catch (const SetupError&) {
    return std::nullopt; // a set-up the paper's matrix cannot be made for
  }
  b.fromAxisHit = sp.projector->parameters().position - b.pp.axisHit;
  b.paperOverDn = b.paper / b.pp.Dn;
  b.M = glm::inverse(b.G);
  for (int c = 0; c < 3; ++c) // M's columns and rows are K's 0, 1 and 3
    for (int r = 0; r < 3; ++r)
      b.paperVsExact = std::max(
          b.paperVsExact, std::abs(b.paperOverDn[c == 2 ? 3 : c][r == 2 ? 3 : r] - b.M[c][r]));
  return b;
}

void keystoneByHand(std::string& out, const SiteProjection& sp) {
  const std::optional<ByHand> b = byHand(sp);
  if (!b)
    return;
  auto o = std::back_inserter(out);
  const PaperParameters& pp = b->pp;
  const Projector& p = sp.projector->parameters();
  const dvec3 e = b->fromAxisHit;
  fmt::format_to(o, "  the keystone by hand (H: where the optical axis meets the window plane):\n");
  line(out, "H = PS + D o", vec(pp.axisHit));
  line(out, "D = |PS - H| = sqrt(dx^2 + dy^2 + dz^2)",
       fmt::format("sqrt({:.6f} + {:.6f} + {:.6f}) = {:.6f} m", e.x * e.x, e.y * e.y, e.z * e.z,
                   pp.D));
  line(out, "sin alpha = u . o", fmt::format("{:.6f}", pp.sinAlpha));
  line(out, "cos alpha = sqrt(1 - sin^2 alpha)", fmt::format("{:.6f}", pp.cosAlpha));
  line(out, "Dn = 2 D / height (D in half-heights)", fmt::format("{:.6f}", pp.Dn));
  line(out, "rho = res_y / res_x", fmt::format("{:.6f}", double(p.resolution.y) / p.resolution.x));
  line(out, "s = (width tau / D, height tau / (rho D))",
       fmt::format("({:.6f}, {:.6f})", pp.scaleX, pp.scaleY));
  fmt::format_to(o, "  K_paper = diag(s_x, s_y, 1, 1) K14(Dn, alpha), eq. (14) corrected, the "
                    "paper's z row:\n");
  matrix4(out, b->paper);
  fmt::format_to(o,
                 "  K_exact = K_paper / Dn where the paper's assumptions hold (x, y, w rows):\n");
  matrix4(out, b->paperOverDn);
  line(out, "  max |K_paper / Dn - M| (x, y, w rows)", fmt::format("{:.3g}", b->paperVsExact));
  fmt::format_to(o, "  G = window NDC from projector NDC (3.3; last row 1 at the image centre):\n");
  matrix3(out, b->G);
  fmt::format_to(o, "  M = G^-1, the homography K applies to (x, y, w):\n");
  matrix3(out, b->M);
}

} // namespace

std::string explainText(const SiteProjection& sp, Convention convention) {
  const Viewing& v = sp.viewing;
  const Keystone& k = sp.keystone;
  std::string out;
  auto o = std::back_inserter(out);
  fmt::format_to(o, "Projection worksheet for {}\n", sp.site.file);
  fmt::format_to(o, "Seipel & Lindkvist (2002), section 3.1. Metres; world frame right-handed, "
                    "z up; column vectors.\n");

  fmt::format_to(o, "\n1. The window and the eye (input)\n");
  line(out, "C       window centre", vec(v.C));
  line(out, "n       window normal, normalised", vec(v.n));
  line(out, "u       window up, normalised", vec(v.u));
  line(out, "width, height", fmt::format("{:.6f} m, {:.6f} m", v.width, v.height));
  line(out, "VP      eye (centre of projection)", vec(v.VP));

  fmt::format_to(o, "\n2. The viewing metaphor\n");
  line(out, "h = u x n", vec(v.h));
  line(out, "d = (VP - C) . n", fmt::format("{:.6f} m", v.d));
  line(out, "P = VP - d n", vec(v.P));
  line(out, "C1 = C - width/2 h - height/2 u", vec(v.C1));
  line(out, "C2 = C + width/2 h - height/2 u", vec(v.C2));
  line(out, "C3 = C - width/2 h + height/2 u", vec(v.C3));
  line(out, "left   = (C1 - P) . h", fmt::format("{:.6f} m", v.left));
  line(out, "right  = (C2 - P) . h", fmt::format("{:.6f} m", v.right));
  line(out, "bottom = (C1 - P) . u", fmt::format("{:.6f} m", v.bottom));
  line(out, "top    = (C3 - P) . u", fmt::format("{:.6f} m", v.top));
  // By hand: the eye frame before the inverse, and the corners in it.
  fmt::format_to(o, "  [h u n VP; 0 0 0 1] (the eye frame's axes and origin; T is its inverse)\n");
  matrix4(out, glm::inverse(v.viewFromWorld));
  for (const auto& [name, c] : {std::pair{"C1 in the eye frame = (left, bottom, -d)", v.C1},
                                {"C2 in the eye frame = (right, bottom, -d)", v.C2},
                                {"C3 in the eye frame = (left, top, -d)", v.C3}})
    line(out, name, vec(dvec3(v.viewFromWorld * dvec4(c, 1.0))));
  if (v.explicitNear) {
    line(out, "near   (explicit, frustum.near)", fmt::format("{:.6f} m", v.near));
    line(out, "borders at near = (left..top) near / d",
         fmt::format("{:.6f}, {:.6f}, {:.6f}, {:.6f}", v.nearLeft, v.nearRight, v.nearBottom,
                     v.nearTop));
  } else {
    line(out, "near   = d (the window plane)", fmt::format("{:.6f} m", v.near));
  }
  line(out, "far    = d + frustum.far", fmt::format("{:.6f} m", v.far));
  fmt::format_to(o, "  glFrustum({:.6f}, {:.6f}, {:.6f}, {:.6f}, {:.6f}, {:.6f})\n", v.nearLeft,
                 v.nearRight, v.nearBottom, v.nearTop, v.near, v.far);

  fmt::format_to(o, "\n3. The projector\n");
  if (!sp.projector) {
    fmt::format_to(o, "  none in this site: the keystone is the identity\n");
  } else {
    const ProjectorModel& pm = *sp.projector;
    const Projector& p = pm.parameters();
    const FieldOfView f = pm.fieldOfView();
    line(out, "PS      position", vec(p.position));
    line(out, "o       optical axis, towards look_at", vec(pm.axis()));
    line(out, "i = o x up_hint (normalised)  image right", vec(pm.right()));
    line(out, "j = i x o                     image up", vec(pm.up()));
    line(out, "throw ratio, lens shift",
         fmt::format("{:.6f}, ({:.6f}, {:.6f})", p.throwRatio, p.lensShift.x, p.lensShift.y));
    line(out, "resolution", fmt::format("{} x {} pixels", p.resolution.x, p.resolution.y));
    line(out, "field of view (horizontal x vertical)",
         fmt::format("{:.4f} x {:.4f} degrees", f.horizontal, f.vertical));
    line(out, "  edges from the axis (l, r, b, t)",
         fmt::format("{:.4f}, {:.4f}, {:.4f}, {:.4f} degrees", f.left, f.right, f.bottom, f.top));
  }

  fmt::format_to(o, "\n4. Keystone: mode {}, z row {}\n", toString(k.mode), toString(k.zRow));
  fmt::format_to(o, "  {}\n", modeEquation(k.mode));
  if (k.paper) {
    const PaperParameters& pp = *k.paper;
    line(out, "D       projector to axis hit, along the axis", fmt::format("{:.6f} m", pp.D));
    constexpr double kDeg = 180.0 / 3.14159265358979323846;
    line(out, "alpha   vertical tilt, sin alpha = u . o",
         fmt::format("{:.6f} degrees (o: the optical axis)", pp.alpha * kDeg));
    fmt::format_to(o,
                   "  the paper's assumptions (the paper modes are exact only where all hold):\n");
    line(out, "  axis hit, window NDC (assumed 0)", vec(pp.axisHitNdc));
    line(out, "  h . o, horizontal tilt (assumed 0)", fmt::format("{:.6f}", pp.horizontalTilt));
    line(out, "  roll about the axis (assumed 0)", fmt::format("{:.6f} degrees", pp.roll * kDeg));
    line(out, "  lens shift (assumed 0)",
         fmt::format("({:.6f}, {:.6f})", pp.lensShift.x, pp.lensShift.y));
    if (k.mode == KeystoneMode::Paper) {
      line(out, "Dn = 2 D / height", fmt::format("{:.6f}", pp.Dn));
      line(out, "image scale: width tau/D, height tau/(rho D)",
           fmt::format("{:.6f}, {:.6f}", pp.scaleX, pp.scaleY));
    }
  }
  if (sp.projector)
    keystoneByHand(out, sp);
  fmt::format_to(o, "  z row: {}\n", zRowEquation(k.zRow));
  const DepthEffect& e = k.depth;
  line(out, "g = w'/w over the viewport", fmt::format("[{:.6f}, {:.6f}]", e.gMin, e.gMax));
  line(out, "near plane lands at NDC z",
       fmt::format("[{:.6f}, {:.6f}]", e.nearNdcMin, e.nearNdcMax));
  line(out, "far plane lands at NDC z", fmt::format("[{:.6f}, {:.6f}]", e.farNdcMin, e.farNdcMax));
  line(out, "share of the depth range used",
       fmt::format("[{:.2f} %, {:.2f} %]", 100.0 * e.rangeUsedMin, 100.0 * e.rangeUsedMax));
  line(out, "effective near distance",
       fmt::format("[{}, {}]", distance(e.effectiveNearMin), distance(e.effectiveNearMax)));
  const std::optional<double> unbounded = farUnboundedShare(sp);
  line(out, "effective far distance",
       fmt::format("[{}, {}]{}", distance(e.effectiveFarMin), distance(e.effectiveFarMax),
                   unbounded && *unbounded > 0.0
                       ? fmt::format(", unbounded at {:.2f} % of the projector's pixels",
                                     100.0 * *unbounded)
                       : ""));
  line(out, "depth order per pixel kept", e.orderingKept ? "yes" : "no");
  line(out, "clips what the undistorted frustum keeps", e.clipsKeptGeometry ? "YES" : "no");
  line(out, "keeps what the undistorted frustum clips", keepsClipped(e, v) ? "yes" : "no");

  fmt::format_to(o, "\n5. Matrices\n");
  matrix(out, "T = viewFromWorld = [h u n VP; 0 0 0 1]^-1 (GL_MODELVIEW, glMultMatrix)", "",
         v.viewFromWorld);
  matrix(
      out,
      fmt::format("frustum = clipFromView = glFrustum(l, r, b, t, {:.6f}, {:.6f})", v.near, v.far),
      "", v.clipFromView);
  matrix(out, "K = keystone (loaded first on GL_PROJECTION)", "", k.matrix);
  matrix(out, "clipFromWorld = K frustum T", "", sp.clipFromWorld);
  if (convention != Convention::GL) {
    const ConventionMatrices m = inConvention(sp, convention);
    fmt::format_to(o,
                   "\n  In the {} convention: NDC z {:g} at near, {:g} at far, y {}; the frustum's "
                   "depth remapped, K's z row made for that range (docs/projection.md):\n",
                   toString(convention), m.nearNdc, m.farNdc, m.yDown ? "down" : "up");
    matrix(out, fmt::format("frustum ({})", toString(convention)), "", m.frustum);
    matrix(out, fmt::format("K ({})", toString(convention)), "", m.keystone);
    matrix(out, fmt::format("clipFromWorld ({}) = K frustum T", toString(convention)), "",
           m.clipFromWorld);
  }

  fmt::format_to(o, "\n6. Check: the window's corners through the matrices\n");
  fmt::format_to(o, "  {:<4} {:<36} {:<24} {:<24} {}\n", "", "world", "eye NDC (x, y)",
                 "projector NDC (x, y)", "lands off by");
  for (const Probe& pr : probes(sp)) {
    std::string off = "-";
    if (sp.projector)
      off = pr.lit ? fmt::format("{:.3g} m", glm::length(*pr.lit - pr.world)) : "not on the plane";
    fmt::format_to(o, "  {:<4} {:<36} {:<24} {:<24} {}\n", pr.name, vec(pr.world),
                   vec(dvec2(pr.eyeNdc)), vec(pr.projectorNdc), off);
  }
  if (sp.projector)
    fmt::format_to(o, "  (\"lands off by\": distance from the corner to where the projector "
                      "actually puts it, through the projector model)\n");
  return out;
}

ordered_json explainJson(const SiteProjection& sp, Convention convention) {
  const Viewing& v = sp.viewing;
  const Keystone& k = sp.keystone;
  ordered_json j;
  j["site"] = sp.site.file;
  j["C"] = json(v.C);
  j["width"] = v.width;
  j["height"] = v.height;
  j["h"] = json(v.h);
  j["u"] = json(v.u);
  j["n"] = json(v.n);
  j["VP"] = json(v.VP);
  j["d"] = v.d;
  j["P"] = json(v.P);
  j["C1"] = json(v.C1);
  j["C2"] = json(v.C2);
  j["C3"] = json(v.C3);
  j["left"] = v.left;
  j["right"] = v.right;
  j["bottom"] = v.bottom;
  j["top"] = v.top;
  j["near"] = v.near;
  j["far"] = v.far;
  j["near_explicit"] = v.explicitNear;
  j["glfrustum"] = {{"left", v.nearLeft}, {"right", v.nearRight}, {"bottom", v.nearBottom},
                    {"top", v.nearTop},   {"near", v.near},       {"far", v.far}};
  j["T"] = json(v.viewFromWorld);
  j["frustum"] = json(v.clipFromView);
  j["keystone"] = json(k.matrix);
  const ConventionMatrices conv = inConvention(sp, convention);
  j["convention"] = {{"name", std::string(toString(convention))},
                     {"near_ndc", conv.nearNdc},
                     {"far_ndc", conv.farNdc},
                     {"y_down", conv.yDown}};
  j["clip_from_world"] = json(conv.clipFromWorld);
  if (convention != Convention::GL) {
    j["frustum_in_convention"] = json(conv.frustum);
    j["keystone_in_convention"] = json(conv.keystone);
  }
  // The arrays glLoadMatrixd takes: m[4 c + r] = row r, column c.
  auto gl = [](const dmat4& m) {
    const auto a = glColumnMajor(m);
    return ordered_json(std::vector<double>(a.begin(), a.end()));
  };
  j["gl_column_major"] = {{"T", gl(v.viewFromWorld)},
                          {"frustum", gl(v.clipFromView)},
                          {"keystone", gl(k.matrix)},
                          {"clip_from_world", gl(conv.clipFromWorld)}};
  j["keystone_mode"] = std::string(toString(k.mode));
  j["z_row"] = std::string(toString(k.zRow));
  if (k.paper) {
    const PaperParameters& pp = *k.paper;
    j["paper"] = {{"D", pp.D},
                  {"alpha_deg", pp.alpha * 180.0 / 3.14159265358979323846},
                  {"Dn", pp.Dn},
                  {"scale", json(dvec2(pp.scaleX, pp.scaleY))},
                  {"axis_hit", json(pp.axisHit)},
                  {"axis_hit_ndc", json(pp.axisHitNdc)},
                  {"horizontal_tilt", pp.horizontalTilt},
                  {"roll_deg", pp.roll * 180.0 / 3.14159265358979323846},
                  {"lens_shift", json(pp.lensShift)}};
  }
  if (const std::optional<ByHand> b = byHand(sp)) {
    j["by_hand"] = {{"axis_hit", json(b->pp.axisHit)},
                    {"D", b->pp.D},
                    {"sin_alpha", b->pp.sinAlpha},
                    {"cos_alpha", b->pp.cosAlpha},
                    {"Dn", b->pp.Dn},
                    {"s", json(dvec2(b->pp.scaleX, b->pp.scaleY))},
                    {"K_paper", json(b->paper)},
                    {"K_paper_over_Dn", json(b->paperOverDn)},
                    {"paper_vs_exact", b->paperVsExact},
                    {"G", rtb::jsonRows(b->G)},
                    {"M", rtb::jsonRows(b->M)}};
  }
  {
    const dmat4 eyeFrame = glm::inverse(v.viewFromWorld);
    j["eye_frame"] = json(eyeFrame);
    j["corners_eye"] = {{"C1", json(dvec3(v.viewFromWorld * dvec4(v.C1, 1.0)))},
                        {"C2", json(dvec3(v.viewFromWorld * dvec4(v.C2, 1.0)))},
                        {"C3", json(dvec3(v.viewFromWorld * dvec4(v.C3, 1.0)))}};
  }
  const DepthEffect& e = k.depth;
  j["keystone_depth"] = {
      {"g", {e.gMin, e.gMax}},
      {"near_ndc", {e.nearNdcMin, e.nearNdcMax}},
      {"far_ndc", {e.farNdcMin, e.farNdcMax}},
      {"range_used", {e.rangeUsedMin, e.rangeUsedMax}},
      {"effective_near", {jsonDistance(e.effectiveNearMin), jsonDistance(e.effectiveNearMax)}},
      {"effective_far", {jsonDistance(e.effectiveFarMin), jsonDistance(e.effectiveFarMax)}},
      {"effective_far_unbounded_fraction", farUnboundedShare(sp).value_or(0.0)},
      {"ordering_kept", e.orderingKept},
      {"clips_kept_geometry", e.clipsKeptGeometry},
      {"keeps_clipped_geometry", keepsClipped(e, v)}};
  if (sp.projector) {
    const ProjectorModel& pm = *sp.projector;
    const Projector& p = pm.parameters();
    const FieldOfView f = pm.fieldOfView();
    ordered_json corners = ordered_json::object();
    for (const Probe& pr : probes(sp))
      corners[pr.name] = {{"projector_ndc", json(pr.projectorNdc)},
                          {"projector_pixel", json(pm.ndcToPixel(pr.projectorNdc))},
                          {"landing_error_m", pr.lit ? ordered_json(glm::length(*pr.lit - pr.world))
                                                     : ordered_json()}};
    j["projector"] = {{"resolution", {p.resolution.x, p.resolution.y}},
                      {"fov_deg",
                       {{"horizontal", f.horizontal},
                        {"vertical", f.vertical},
                        {"left", f.left},
                        {"right", f.right},
                        {"bottom", f.bottom},
                        {"top", f.top}}},
                      {"throw_ratio", p.throwRatio},
                      {"lens_shift", json(p.lensShift)},
                      {"position", json(p.position)},
                      {"look_at", json(p.lookAt)},
                      {"axis", json(pm.axis())},
                      {"right", json(pm.right())},
                      {"up", json(pm.up())},
                      {"window_corners", corners}};
  } else {
    j["projector"] = nullptr;
  }
  return j;
}

} // namespace rtb
