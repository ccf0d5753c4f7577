#pragma once
// The outer layer of a .smk file (spec/format.md): a fixed header, a section table, then
// sections, each compressed with zstd and guarded by an xxHash checksum. Knows nothing of
// what the sections hold.

#include <cstdint>
#include <new>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "model/error.hpp"
#include "model/huge_allocator.hpp"

namespace sm::format {

inline constexpr std::uint32_t kFormatVersion = 1;

enum class SectionKind : std::uint32_t {
  mesh = 1,
  segmentations = 2,
  current = 3,
  history = 4,
  // A merge-in-progress document (FMT-100): its record, the three documents whole, the state so far.
  merge_record = 16,
  merge_ours = 17,
  merge_theirs = 18,
  merge_base = 19,
  merge_state = 20,
};
const char* section_name(std::uint32_t kind);

struct SectionInput {
  SectionKind kind;
  std::span<const std::byte> bytes;  // uncompressed
  // Or the section as a file stored it (one zstd frame of `bytes`' content), written as it is:
  // a mesh read from a file and saved again (FMT-22). `bytes` is then left empty.
  std::span<const std::byte> stored = {};
};

// Huge-page memory whose elements are left uninitialised: a decompression buffer's pages are
// touched only as zstd writes them, so a frame that claims more than it holds costs no more
// memory than it really decodes to (FMT-6).
template <typename T>
struct UninitializedAllocator : model::HugePageAllocator<T> {
  using value_type = T;
  template <typename U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <typename U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

// One entry of the section table (FMT-1), checked against the file (FMT-5).
struct SectionEntry {
  std::uint32_t kind = 0, compression = 0;
  std::uint64_t offset = 0, stored_size = 0, raw_size = 0;
};

struct SectionTable {
  std::uint32_t version = 0;
  std::vector<SectionEntry> entries;  // in table order; kinds unique
  const SectionEntry* find(SectionKind kind) const;
};

// A decompressed section: 8-byte aligned words, as Cap'n Proto reads them.
struct Section {
  std::uint32_t kind = 0;
  std::uint64_t file_offset = 0;  // where its stored bytes start, for error messages
  std::uint64_t stored_size = 0;  // how many bytes the file stores them in
  std::vector<std::uint64_t, UninitializedAllocator<std::uint64_t>> words;
  std::size_t size = 0;  // bytes of `words` that are data
};

struct ContainerOptions {
  int compression_level = 3;
  int threads = 2;  // zstd workers for large sections; 0 = single-threaded
};

// A file image as the pieces it is made of, in file order: header and table, then each section's
// stored bytes (compressed here, or a SectionInput's `stored` span as it is). Written piece by
// piece, a save never copies a 40 MB mesh section into a fresh image (FMT-82).
struct ContainerPieces {
  std::vector<std::byte> head;                   // header and section table
  std::vector<std::vector<std::byte>> compressed;  // the sections compressed here
  std::vector<std::span<const std::byte>> pieces;  // head, then every section's stored bytes
  std::size_t size = 0;                            // bytes in all
};
Result<ContainerPieces> container_pieces(std::span<const SectionInput> sections, const ContainerOptions& options);

// Serialises the sections into one file image.
Result<std::vector<std::byte>> write_container(std::span<const SectionInput> sections, const ContainerOptions& options);

// Parses and checks header, table, every section's checksum and the sizes (FMT-4, FMT-5,
// FMT-6), decompressing nothing. Any damage is an Error naming the section and the file offset.
Result<SectionTable> read_section_table(std::span<const std::byte> file);
// Decompresses one section of a table read_section_table accepted (FMT-6: only when needed).
Result<Section> read_section(std::span<const std::byte> file, const SectionEntry& entry);
// The table and every known section, decompressed (tools and fuzzers; documents use the two above).
Result<std::vector<Section>> read_container(std::span<const std::byte> file);

// The format version of a file read_container accepted.
std::uint32_t container_version(std::span<const std::byte> file);

}  // namespace sm::format
