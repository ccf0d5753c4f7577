#pragma once
// Internal to the scene generator: hashing, value noise and the material textures that colour
// the vertices. Pure functions of their inputs, so parallel loops stay deterministic.

#include <Eigen/Core>

#include <cstdint>

#include "algorithms/scene_models.hpp"

namespace sm::algo::scene {

inline std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
inline float hash01(std::uint64_t x) { return static_cast<float>(mix(x) >> 40) * 0x1.0p-24f; }

inline std::uint64_t lattice_key(std::uint64_t seed, int x, int y, int z) {
  return seed ^ (static_cast<std::uint64_t>(static_cast<std::int64_t>(x)) * 0x9e3779b97f4a7c15ull) ^
         (static_cast<std::uint64_t>(static_cast<std::int64_t>(y)) * 0xc2b2ae3d27d4eb4full) ^
         (static_cast<std::uint64_t>(static_cast<std::int64_t>(z)) * 0x165667b19e3779f9ull);
}

// Value noise in [0, 1]: hashed lattice values, smoothstep-weighted trilinear interpolation.
float value_noise(const Eigen::Vector3f& p, std::uint64_t seed);
// `octaves` of value noise, each at twice the frequency and half the weight, in [0, 1].
float fbm(const Eigen::Vector3f& p, std::uint64_t seed, int octaves);
// Albedo (sRGB in [0, 1]) of a material at texture coordinate tc (object frame, metres, plus a
// per-instance offset).
Eigen::Vector3f albedo(const Material& m, const Eigen::Vector3f& tc, std::uint64_t seed);

}  // namespace sm::algo::scene
