#pragma once
// Where change ids come from: random in use, seeded in tests so runs repeat exactly.

#include <cstdint>
#include <random>

#include "model/ids.hpp"

namespace sm::ops {

class UuidGenerator {
 public:
  explicit UuidGenerator(std::uint64_t seed) : engine_(seed) {}
  explicit UuidGenerator(std::seed_seq& seed) : engine_(seed) {}
  // Seeded from the operating system's entropy.
  static UuidGenerator random();

  model::Uuid next() {
    const std::uint64_t hi = engine_(), lo = engine_();
    return model::Uuid::from_random_bits(hi, lo);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace sm::ops
