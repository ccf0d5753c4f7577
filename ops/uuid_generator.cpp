#include "ops/uuid_generator.hpp"

namespace sm::ops {

UuidGenerator UuidGenerator::random() {
  std::random_device device;
  const std::uint64_t seed = (std::uint64_t{device()} << 32) ^ device();
  return UuidGenerator(seed);
}

}  // namespace sm::ops
