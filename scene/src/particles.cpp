#include <algorithm>
#include <cmath>

#include <scene/particles.h>

namespace scene {
namespace {

// Uniform in [0, 1) from 53 bits: the same on every platform (std's distributions are not).
double uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// A colourful palette: pairs of (hot, cold) colours a burst picks from.
constexpr glm::vec3 kHot[] = {
    {1.0f, 0.95f, 0.4f}, {0.5f, 1.0f, 0.9f}, {1.0f, 0.6f, 0.9f}, {0.7f, 1.0f, 0.4f}};
constexpr glm::vec3 kCold[] = {
    {1.0f, 0.25f, 0.05f}, {0.1f, 0.3f, 1.0f}, {0.6f, 0.1f, 0.8f}, {0.1f, 0.6f, 0.2f}};

} // namespace

std::vector<CutSegment> planeCut(const Mesh& mesh, const glm::dvec4& plane) {
  std::vector<CutSegment> out;
  const glm::dvec3 n(plane);
  auto dist = [&](uint32_t i) { return glm::dot(n, glm::dvec3(mesh.positions[i])) + plane.w; };
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const uint32_t idx[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
    const double d[3] = {dist(idx[0]), dist(idx[1]), dist(idx[2])};
    glm::dvec3 pts[2];
    int found = 0;
    for (int e = 0; e < 3 && found < 2; ++e) {
      const int a = e, b = (e + 1) % 3;
      // The edge crosses where the sides differ, a vertex on the plane counting as on the
      // positive side: an edge in the plane is found from the triangle on the negative side.
      if ((d[a] < 0) != (d[b] < 0)) {
        const double s = d[a] / (d[a] - d[b]);
        const glm::dvec3 pa(mesh.positions[idx[a]]), pb(mesh.positions[idx[b]]);
        pts[found++] = pa + s * (pb - pa);
      }
    }
    if (found == 2 && pts[0] != pts[1])
      out.push_back({pts[0], pts[1]});
  }
  return out;
}

ParticleSystem::ParticleSystem(ParticleParams params, uint64_t seed)
    : params_(params), rng_(seed) {}

void ParticleSystem::burst(const std::vector<CutSegment>& segments, const glm::dvec3& away,
                           const glm::dvec3& up, int count) {
  if (count < 0)
    count = params_.perBurst;
  std::vector<double> cumulative;
  double total = 0;
  for (const CutSegment& s : segments)
    cumulative.push_back(total += glm::length(s[1] - s[0]));
  if (!(total > 0) || count <= 0)
    return;
  const size_t palette = static_cast<size_t>(uniform(rng_) * std::size(kHot)) % std::size(kHot);
  for (int i = 0; i < count; ++i) {
    const double at = uniform(rng_) * total;
    const size_t k = static_cast<size_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), at) - cumulative.begin());
    const CutSegment& s = segments[std::min(k, segments.size() - 1)];
    const double before = k == 0 ? 0.0 : cumulative[k - 1];
    const double len = glm::length(s[1] - s[0]);
    const double f = len > 0 ? std::clamp((at - before) / len, 0.0, 1.0) : 0.0;
    Particle p;
    p.position = s[0] + f * (s[1] - s[0]);
    const glm::dvec3 jitter(uniform(rng_) - 0.5, uniform(rng_) - 0.5, uniform(rng_) - 0.5);
    const double speed = params_.speed * (0.5 + uniform(rng_));
    p.velocity = speed * (0.8 * away + 0.6 * up + 0.9 * jitter);
    p.lifetime = params_.lifetime * (0.5 + uniform(rng_));
    p.hot = kHot[palette];
    p.cold = kCold[palette];
    particles_.push_back(p);
  }
  if (particles_.size() > params_.maxParticles) // the oldest (born first) go
    particles_.erase(particles_.begin(),
                     particles_.begin() +
                         static_cast<std::ptrdiff_t>(particles_.size() - params_.maxParticles));
}

void ParticleSystem::step(double dt, const glm::dvec3& up) {
  if (!(dt > 0))
    return;
  const glm::dvec3 g = -params_.gravity * up;
  for (Particle& p : particles_) {
    p.velocity += dt * g;
    p.position += dt * p.velocity;
    p.age += dt;
  }
  std::erase_if(particles_, [](const Particle& p) { return p.age >= p.lifetime; });
}

void ParticleSystem::quads(const glm::dvec3& eye, std::vector<glm::vec3>& positions,
                           std::vector<glm::vec4>& colours, std::vector<uint32_t>& indices) const {
  positions.clear();
  colours.clear();
  indices.clear();
  for (const Particle& p : particles_) {
    const glm::dvec3 toEye = eye - p.position;
    const double dist = glm::length(toEye);
    if (!(dist > 0))
      continue;
    const glm::dvec3 v = toEye / dist;
    // Any axis not along v, then two unit axes across it.
    const glm::dvec3 helper = std::abs(v.z) < 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0);
    const glm::dvec3 r = glm::normalize(glm::cross(helper, v)), u = glm::cross(v, r);
    const double life = std::clamp(p.age / p.lifetime, 0.0, 1.0);
    const glm::vec3 c = glm::mix(p.hot, p.cold, static_cast<float>(life));
    const glm::vec4 rgba(c, static_cast<float>(1.0 - life));
    const double h = params_.size;
    const uint32_t base = static_cast<uint32_t>(positions.size());
    for (const glm::dvec2 k :
         {glm::dvec2(-1, -1), glm::dvec2(1, -1), glm::dvec2(1, 1), glm::dvec2(-1, 1)}) {
      positions.emplace_back(p.position + h * (k.x * r + k.y * u));
      colours.push_back(rgba);
    }
    for (uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u})
      indices.push_back(base + k);
  }
}

} // namespace scene
