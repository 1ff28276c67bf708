// The particle bursts that accompany every change of a clip plane (paper section 3.3 and
// Fig. 9): particles born along the plane's cut through the surface, with velocity,
// gravity, lifetime and a colour that fades; drawn by the rasteriser as quads facing the
// eye, blended (raster::Blend). Deterministic: the same seed and the same calls give the
// same particles, bit for bit.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include <glm/glm.hpp>

#include <raster/draw.h>
#include <scene/mesh.h>

namespace scene {

using CutSegment = std::array<glm::dvec3, 2>;

// Where the plane (dot(plane, (p, 1)) = 0) crosses the mesh: one segment per triangle it
// cuts (a triangle lying in the plane gives none), in the mesh's frame.
std::vector<CutSegment> planeCut(const Mesh& mesh, const glm::dvec4& plane);

struct ParticleParams {
  int perBurst = 300;          // particles born by one burst
  double speed = 0.35;         // m/s, the mean launch speed
  double gravity = 0.9;        // m/s^2, along `down`
  double lifetime = 1.1;       // s, the mean (each particle 0.5 to 1.5 times it)
  double size = 0.006;         // m, half the side of a particle's quad
  size_t maxParticles = 20000; // the oldest go first beyond it
  raster::Blend blend = raster::Blend::Additive;
};

struct Particle {
  glm::dvec3 position{0.0}, velocity{0.0}; // world frame
  double age = 0, lifetime = 1;
  glm::vec3 hot{1.0f}, cold{1.0f}; // the colour at birth and at death
};

class ParticleSystem {
public:
  explicit ParticleSystem(ParticleParams params = {}, uint64_t seed = 1);

  // `count` particles (-1: perBurst) at points along the segments (world frame), spread in
  // proportion to their lengths, launched along `away` (unit: the side the plane took away, where
  // nothing hides them) and `up`, with random spread. Nothing when the segments have no length.
  void burst(const std::vector<CutSegment>& segments, const glm::dvec3& away, const glm::dvec3& up,
             int count = -1);
  // Moves every particle on by dt seconds (gravity along -up), ages it, removes the dead.
  void step(double dt, const glm::dvec3& up);
  void clear() { particles_.clear(); }

  size_t size() const { return particles_.size(); }
  const std::vector<Particle>& particles() const { return particles_; }
  const ParticleParams& params() const { return params_; }

  // The particles as quads facing `eye` (world frame), two triangles each, with per-vertex
  // colours: hot to cold over the life, alpha from 1 to 0.
  void quads(const glm::dvec3& eye, std::vector<glm::vec3>& positions,
             std::vector<glm::vec4>& colours, std::vector<uint32_t>& indices) const;

private:
  ParticleParams params_;
  std::mt19937_64 rng_;
  std::vector<Particle> particles_;
};

} // namespace scene
