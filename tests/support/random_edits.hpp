#pragma once
// A seeded generator of valid random edits covering every op kind, for property tests,
// fuzz corpora and benchmarks.

#include <random>
#include <string>

#include "ops/change_builder.hpp"

namespace sm::testing {

class RandomEditor {
 public:
  // Edits a segmented_grid document of `grid_width` × `grid_height` vertices.
  RandomEditor(std::uint64_t seed, std::uint32_t grid_width, std::uint32_t grid_height)
      : rng_(seed), width_(grid_width), height_(grid_height) {}

  // Adds one random valid edit to `b` (possibly several ops) and returns a title for it.
  // Every op kind of the catalogue is reachable.
  std::string edit(ops::ChangeBuilder& b);

  std::mt19937_64& rng() { return rng_; }

 private:
  std::size_t pick(std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }
  bool coin(double p = 0.5) { return std::bernoulli_distribution(p)(rng_); }
  model::RegionId random_region(const model::Document& doc);

  std::mt19937_64 rng_;
  std::uint32_t width_, height_;
  std::uint32_t counter_ = 0;
};

}  // namespace sm::testing
