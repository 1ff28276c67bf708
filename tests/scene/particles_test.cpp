// The particle bursts of a clip-plane change: the plane's cut through a mesh, particles born
// on it, their flight, fading and death, and their quads facing the eye.
#include <catch2/catch.hpp>

#include <scene/particles.h>

using namespace scene;

namespace {

// The unit cube [0, 1]^3, twelve triangles.
Mesh cube() {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces)
    for (uint32_t k : {0, 1, 2, 0, 2, 3})
      m.indices.push_back(f[k]);
  return m;
}

double distanceToCut(const std::vector<CutSegment>& cut, const glm::dvec3& p) {
  double best = 1e30;
  for (const CutSegment& s : cut) {
    const glm::dvec3 d = s[1] - s[0];
    const double t = std::clamp(glm::dot(p - s[0], d) / glm::dot(d, d), 0.0, 1.0);
    best = std::min(best, glm::length(p - (s[0] + t * d)));
  }
  return best;
}

} // namespace

TEST_CASE("a plane's cut through a mesh is the polygon where it crosses the surface",
          "[scene][particles]") {
  const Mesh m = cube();
  const std::vector<CutSegment> cut = planeCut(m, {0, 0, 1, -0.25}); // z = 0.25
  REQUIRE(cut.size() == 8); // two triangles on each of the four side faces
  double length = 0;
  for (const CutSegment& s : cut) {
    REQUIRE(s[0].z == Approx(0.25));
    REQUIRE(s[1].z == Approx(0.25));
    length += glm::length(s[1] - s[0]);
  }
  REQUIRE(length == Approx(4.0)); // the square's perimeter
  // Through a diagonal vertex plane: x + y = 1 crosses the cube in a rectangle 1 by sqrt 2.
  double diag = 0;
  for (const CutSegment& s : planeCut(m, {1, 1, 0, -1}))
    diag += glm::length(s[1] - s[0]);
  REQUIRE(diag == Approx(2.0 + 2.0 * std::sqrt(2.0)));
  REQUIRE(planeCut(m, {0, 0, 1, -2}).empty()); // beyond the mesh
}

TEST_CASE("a burst is born on the cut, flies under gravity, fades and dies", "[scene][particles]") {
  const std::vector<CutSegment> cut = planeCut(cube(), {0, 0, 1, -0.5});
  ParticleParams params;
  params.perBurst = 500;
  ParticleSystem ps(params, 7);
  const glm::dvec3 up(0, 0, 1), away(0, 0, 1);
  ps.burst(cut, away, up);
  REQUIRE(ps.size() == 500);
  for (const Particle& p : ps.particles()) {
    REQUIRE(distanceToCut(cut, p.position) < 1e-12);
    REQUIRE(p.lifetime >= 0.5 * params.lifetime);
    REQUIRE(p.lifetime <= 1.5 * params.lifetime);
  }
  // One step: v += g dt, then p += v dt.
  const std::vector<Particle> before = ps.particles();
  ps.step(0.01, up);
  for (size_t i = 0; i < ps.size(); ++i) {
    const glm::dvec3 v = before[i].velocity - 0.01 * params.gravity * up;
    REQUIRE(ps.particles()[i].velocity == v);
    REQUIRE(ps.particles()[i].position == before[i].position + 0.01 * v);
  }
  // Fading: alpha 1 at birth falls with age; all gone after 1.5 lifetimes.
  std::vector<glm::vec3> pos;
  std::vector<glm::vec4> col;
  std::vector<uint32_t> idx;
  ps.quads({3, -4, 5}, pos, col, idx);
  REQUIRE(pos.size() == 4 * ps.size());
  REQUIRE(idx.size() == 6 * ps.size());
  for (const glm::vec4& c : col)
    REQUIRE(c.a > 0.95f);
  for (int k = 0; k < 50; ++k)
    ps.step(0.02, up);
  ps.quads({3, -4, 5}, pos, col, idx);
  for (const glm::vec4& c : col)
    REQUIRE(c.a < 0.7f);
  for (int k = 0; k < 200 && ps.size() > 0; ++k)
    ps.step(0.02, up);
  REQUIRE(ps.size() == 0);
  // The same seed, the same particles; another, others.
  ParticleSystem a(params, 7), b(params, 7), c(params, 8);
  for (ParticleSystem* s : {&a, &b, &c})
    s->burst(cut, away, up);
  REQUIRE(a.particles()[17].position == b.particles()[17].position);
  REQUIRE(a.particles()[17].velocity == b.particles()[17].velocity);
  REQUIRE(a.particles()[17].position != c.particles()[17].position);
  // Bounded: the oldest go first.
  params.maxParticles = 700;
  ParticleSystem bounded(params, 1);
  bounded.burst(cut, away, up);
  const glm::dvec3 last = bounded.particles().back().position; // the 500th
  bounded.burst(cut, away, up);
  REQUIRE(bounded.size() == 700); // 1000 born, the first 300 gone
  REQUIRE(bounded.particles()[199].position == last);
}

TEST_CASE("particle quads face the eye and are centred on their particles", "[scene][particles]") {
  ParticleSystem ps({}, 3);
  ps.burst(planeCut(cube(), {1, 0, 0, -0.5}), {1, 0, 0}, {0, 0, 1});
  const glm::dvec3 eye(0.8, -2.5, 3.3);
  std::vector<glm::vec3> pos;
  std::vector<glm::vec4> col;
  std::vector<uint32_t> idx;
  ps.quads(eye, pos, col, idx);
  for (size_t q = 0; q < ps.size(); ++q) {
    const glm::dvec3 centre = 0.25 * (glm::dvec3(pos[4 * q]) + glm::dvec3(pos[4 * q + 1]) +
                                      glm::dvec3(pos[4 * q + 2]) + glm::dvec3(pos[4 * q + 3]));
    REQUIRE(glm::length(centre - ps.particles()[q].position) < 1e-6);
    for (size_t t = 0; t < 2; ++t) {
      const glm::dvec3 a(pos[idx[6 * q + 3 * t]]), b(pos[idx[6 * q + 3 * t + 1]]),
          c(pos[idx[6 * q + 3 * t + 2]]);
      const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
      REQUIRE(glm::dot(n, glm::normalize(eye - centre)) > 0.999); // counter-clockwise, facing
    }
    REQUIRE(glm::length(glm::dvec3(pos[4 * q + 2] - pos[4 * q])) ==
            Approx(2 * std::sqrt(2.0) * ps.params().size).epsilon(1e-5));
  }
}
