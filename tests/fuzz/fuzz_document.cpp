// libFuzzer target: decode_document on an arbitrary file image (FMT-4: any damage is an error,
// never a crash, an abort or an allocation the file's size does not justify).
//
// Every section of a .smk file is zstd-compressed and guarded by an xxHash checksum, so byte
// mutations of a file almost never get past read_container. The custom mutator below therefore
// mostly mutates the *decompressed* Cap'n Proto message of one section and writes the container
// again (valid checksums, valid zstd), so that the section decoders see the mutations; the rest of
// the time it mutates the raw file, which exercises the header, table and checksum checks.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <span>
#include <vector>

#include "format/container.hpp"
#include "format/document_file.hpp"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace {

std::span<const std::byte> as_bytes(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const std::byte*>(data), size};
}

[[noreturn]] void fail(const char* what) {
  // A finding: abort so that libFuzzer saves the input.
  std::fprintf(stderr, "fuzz_document: %s\n", what);
  __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto history = sm::format::decode_document(as_bytes(data, size));
  if (!history) {
    if (history.error().message.empty()) fail("an error without a message");
    return 0;
  }
  // Whatever the reader accepts, the writer can write, and reading that back gives the same
  // document (FMT-1 on the reader's image of hostile input).
  auto image = sm::format::encode_document(*history, {1, 0});
  if (!image) fail("a decoded document does not encode");
  auto again = sm::format::decode_document(*image);
  if (!again) fail("a re-encoded document does not decode");
  if (again->current().content_hash() != history->current().content_hash() ||
      again->base().content_hash() != history->base().content_hash() ||
      again->changes().size() != history->changes().size())
    fail("a re-encoded document decodes to a different document");
  return 0;
}

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
  std::minstd_rand rng(seed);
  if (rng() % 8 != 0) {
    auto sections = sm::format::read_container(as_bytes(data, size));
    if (sections && !sections->empty()) {
      auto& target = (*sections)[rng() % sections->size()];
      std::vector<uint8_t> message(target.size + 256);
      if (target.size > 0) std::memcpy(message.data(), target.words.data(), target.size);
      size_t n = LLVMFuzzerMutate(message.data(), target.size, message.size());
      if (rng() % 8 != 0) n &= ~size_t{7};  // mostly whole words, as a Cap'n Proto message is
      message.resize(n);

      std::vector<sm::format::SectionInput> inputs;
      for (const auto& s : *sections) {
        const bool mutated = &s == &target;
        inputs.push_back({static_cast<sm::format::SectionKind>(s.kind),
                          mutated ? std::as_bytes(std::span(message))
                                  : std::span(reinterpret_cast<const std::byte*>(s.words.data()), s.size)});
      }
      auto image = sm::format::write_container(inputs, {1, 0});
      if (image && image->size() <= max_size) {
        std::memcpy(data, image->data(), image->size());
        return image->size();
      }
    }
  }
  return LLVMFuzzerMutate(data, size, max_size);
}
