#include "ops/uuid_generator.hpp"

namespace sm::ops {

UuidGenerator UuidGenerator::random() {
  // Seed the whole engine state, not 64 bits of it: change ids must not collide across annotators.
  std::random_device device;
  std::seed_seq seed{device(), device(), device(), device(), device(), device(), device(), device()};
  return UuidGenerator(seed);
}

}  // namespace sm::ops
