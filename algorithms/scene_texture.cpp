#include "algorithms/scene_texture.hpp"

#include <cmath>

namespace sm::algo::scene {

namespace {

float fract(float x) { return x - std::floor(x); }

}  // namespace

float value_noise(const Eigen::Vector3f& p, std::uint64_t seed) {
  const float fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy), iz = static_cast<int>(fz);
  auto s = [](float t) { return t * t * (3 - 2 * t); };
  const float tx = s(p.x() - fx), ty = s(p.y() - fy), tz = s(p.z() - fz);
  float c[2][2][2];
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) c[dz][dy][dx] = hash01(lattice_key(seed, ix + dx, iy + dy, iz + dz));
  auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
  const float y0 = lerp(lerp(c[0][0][0], c[0][0][1], tx), lerp(c[0][1][0], c[0][1][1], tx), ty);
  const float y1 = lerp(lerp(c[1][0][0], c[1][0][1], tx), lerp(c[1][1][0], c[1][1][1], tx), ty);
  return lerp(y0, y1, tz);
}

float fbm(const Eigen::Vector3f& p, std::uint64_t seed, int octaves) {
  float sum = 0, amp = 1, norm = 0;
  Eigen::Vector3f q = p;
  for (int i = 0; i < octaves; ++i) {
    sum += amp * value_noise(q, seed + static_cast<std::uint64_t>(i));
    norm += amp;
    amp *= 0.5f;
    q *= 2.03f;
  }
  return sum / norm;
}

Eigen::Vector3f albedo(const Material& m, const Eigen::Vector3f& tc, std::uint64_t seed) {
  Eigen::Vector3f a = m.albedo;
  const float g = m.grain;
  auto signed_noise = [&](const Eigen::Vector3f& p, std::uint64_t s) { return 2.0f * value_noise(p, s) - 1.0f; };
  switch (m.pattern) {
    case Pattern::plain:
      a *= 1.0f + g * signed_noise(tc / m.scale, seed);
      break;
    case Pattern::paint:
      a *= 1.0f + g * (2.0f * fbm(tc / m.scale, seed, 2) - 1.0f);
      break;
    case Pattern::wood: {
      const float streak = signed_noise(Eigen::Vector3f(tc.x() / 0.25f, tc.y() / m.scale, tc.z() / m.scale), seed);
      a *= 1.0f + g * streak + 0.04f * signed_noise(tc / 0.08f, seed + 3);
      break;
    }
    case Pattern::planks: {
      const float board = std::floor(tc.y() / 0.16f);
      const float offset = 1.3f * hash01(static_cast<std::uint64_t>(static_cast<std::int64_t>(board)) ^ seed);
      const float along = (tc.x() + offset) / 1.3f;
      const auto piece = lattice_key(seed, static_cast<int>(board), static_cast<int>(std::floor(along)), 0);
      a *= 0.92f + 0.16f * hash01(piece);
      const float streak = signed_noise(Eigen::Vector3f(tc.x() / 0.3f, tc.y() / m.scale, 0.0f), seed + 1);
      a *= 1.0f + g * streak;
      if (fract(tc.y() / 0.16f) < 0.025f || fract(along) < 0.004f) a *= 0.72f;
      break;
    }
    case Pattern::tiles: {
      const float u = fract(tc.x() / 0.4f), v = fract(tc.y() / 0.4f);
      const auto tile = lattice_key(seed, static_cast<int>(std::floor(tc.x() / 0.4f)), static_cast<int>(std::floor(tc.y() / 0.4f)), 1);
      a *= 0.96f + 0.08f * hash01(tile) + g * signed_noise(tc / m.scale, seed);
      if (u < 0.012f || v < 0.012f) a = 0.8f * a + Eigen::Vector3f::Constant(0.07f);
      break;
    }
    case Pattern::carpet:
      a *= 1.0f + g * signed_noise(tc / m.scale, seed) + 0.04f * signed_noise(tc / 0.4f, seed + 5);
      break;
    case Pattern::fabric:
      a *= 1.0f + g * signed_noise(tc / m.scale, seed) + 0.03f * signed_noise(tc / 0.002f, seed + 9);
      break;
    case Pattern::foliage: {
      const float n = value_noise(tc / m.scale, seed), k = value_noise(tc / (0.4f * m.scale), seed + 2);
      a = a.cwiseProduct(Eigen::Vector3f(0.7f + 0.7f * n, 0.75f + 0.5f * n, 0.7f + 0.3f * n)) * (0.75f + 0.5f * k);
      break;
    }
    case Pattern::screen:
      a += Eigen::Vector3f::Constant(0.04f * value_noise(tc / 0.3f, seed));
      break;
    case Pattern::keys: {
      const float u = fract(tc.x() / m.scale), v = fract(tc.y() / m.scale);
      const bool key = u > 0.12f && u < 0.88f && v > 0.12f && v < 0.88f;
      a *= key ? 1.15f : 0.7f;
      break;
    }
    case Pattern::painting: {
      const float n1 = fbm(tc / m.scale, seed, 3), n2 = fbm(tc / (0.5f * m.scale), seed + 11, 2);
      const Eigen::Vector3f other(1.0f - a.x() * 0.6f, 0.4f + 0.5f * a.z(), 0.3f + 0.4f * a.y());
      a = (1.0f - n1) * a + n1 * other;
      a *= 0.7f + 0.6f * n2;
      break;
    }
  }
  return a.cwiseMax(0.0f).cwiseMin(1.0f);
}

}  // namespace sm::algo::scene
