#pragma once
// The outer layer of a .smk file (spec/format.md): a fixed header, a section table, then
// sections, each compressed with zstd and guarded by an xxHash checksum. Knows nothing of
// what the sections hold.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "model/error.hpp"
#include "model/huge_allocator.hpp"

namespace sm::format {

inline constexpr std::uint32_t kFormatVersion = 1;

enum class SectionKind : std::uint32_t { mesh = 1, segmentations = 2, current = 3, history = 4 };
const char* section_name(std::uint32_t kind);

struct SectionInput {
  SectionKind kind;
  std::span<const std::byte> bytes;  // uncompressed
  // Or the section as a file stored it (one zstd frame of `bytes`' content), written as it is:
  // a mesh read from a file and saved again (FMT-22). `bytes` is then left empty.
  std::span<const std::byte> stored = {};
};

// A decompressed section: 8-byte aligned words, as Cap'n Proto reads them.
struct Section {
  std::uint32_t kind = 0;
  std::uint64_t file_offset = 0;  // where its stored bytes start, for error messages
  std::uint64_t stored_size = 0;  // how many bytes the file stores them in
  model::HugeVector<std::uint64_t> words;
  std::size_t size = 0;  // bytes of `words` that are data
};

struct ContainerOptions {
  int compression_level = 3;
  int threads = 2;  // zstd workers for large sections; 0 = single-threaded
};

// Serialises the sections into one file image.
Result<std::vector<std::byte>> write_container(std::span<const SectionInput> sections, const ContainerOptions& options);

// Parses and checks header, table, checksums and sizes, and decompresses every known section.
// Any damage is an Error naming the section and the file offset; nothing is allocated beyond
// what the file's size justifies (FMT-4).
Result<std::vector<Section>> read_container(std::span<const std::byte> file);

// The format version of a file read_container accepted.
std::uint32_t container_version(std::span<const std::byte> file);

}  // namespace sm::format
