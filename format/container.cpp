#include "format/container.hpp"
#include "format/fixed_fields.hpp"
#include "format/zstd_context.hpp"

#include <xxhash.h>

#include <cstring>
#include <string_view>

namespace sm::format {

namespace {

constexpr std::byte kMagic[8] = {std::byte{0x89}, std::byte{'S'},  std::byte{'M'},  std::byte{'K'},
                                 std::byte{'\r'}, std::byte{'\n'}, std::byte{0x1a}, std::byte{'\n'}};
constexpr std::size_t kHeaderSize = 40;
constexpr std::size_t kEntrySize = 48;
constexpr std::uint32_t kMaxSections = 64;
constexpr std::uint32_t kCompressionZstd = 1;
// zstd's best case on real data is far below this; a larger claimed ratio is a hostile file.
constexpr std::uint64_t kMaxExpansion = 1 << 14;

Error damaged(const std::string& what, std::uint64_t offset, const std::string& section = "header") {
  return Error(ErrorCode::corrupt_data, what, "section " + section + " at offset " + std::to_string(offset));
}

}  // namespace

const char* section_name(std::uint32_t kind) {
  switch (static_cast<SectionKind>(kind)) {
    case SectionKind::mesh: return "mesh";
    case SectionKind::segmentations: return "segmentations";
    case SectionKind::current: return "current";
    case SectionKind::history: return "history";
    case SectionKind::merge_record: return "merge record";
    case SectionKind::merge_ours: return "merge ours";
    case SectionKind::merge_theirs: return "merge theirs";
    case SectionKind::merge_base: return "merge base";
    case SectionKind::merge_state: return "merge state";
  }
  return "unknown";
}

Result<ContainerPieces> container_pieces(std::span<const SectionInput> sections, const ContainerOptions& options) {
  const std::size_t table_size = sections.size() * kEntrySize;
  ContainerPieces out;
  out.head.resize(kHeaderSize + table_size);
  out.compressed.reserve(sections.size());
  out.pieces.reserve(sections.size() + 1);
  out.pieces.emplace_back(out.head);
  const ZstdCContext cctx = make_zstd_compressor();
  ZSTD_CCtx_setParameter(cctx.get(), ZSTD_c_compressionLevel, options.compression_level);
  ZSTD_CCtx_setParameter(cctx.get(), ZSTD_c_checksumFlag, 0);  // our xxHash guards the stored bytes
  std::size_t offset = out.head.size();
  for (std::size_t i = 0; i < sections.size(); ++i) {
    const auto& s = sections[i];
    std::span<const std::byte> stored;
    std::size_t raw_size = s.bytes.size();
    if (!s.stored.empty()) {  // already a frame: its content size is in its header (FMT-3)
      const unsigned long long framed = ZSTD_getFrameContentSize(s.stored.data(), s.stored.size());
      if (framed == ZSTD_CONTENTSIZE_UNKNOWN || framed == ZSTD_CONTENTSIZE_ERROR)
        return Error(ErrorCode::invalid_argument, std::string("the stored section ") + section_name(std::uint32_t(s.kind)) +
                                                      " is not a zstd frame with its size");
      stored = s.stored;
      raw_size = static_cast<std::size_t>(framed);
    } else {
      // Worker threads pay off only on large inputs; small sections compress inline.
      ZSTD_CCtx_setParameter(cctx.get(), ZSTD_c_nbWorkers, s.bytes.size() > (std::size_t{4} << 20) ? options.threads : 0);
      auto& buffer = out.compressed.emplace_back(ZSTD_compressBound(s.bytes.size()));
      const std::size_t n = ZSTD_compress2(cctx.get(), buffer.data(), buffer.size(), s.bytes.data(), s.bytes.size());
      if (ZSTD_isError(n))
        return Error(ErrorCode::io, std::string("zstd failed on section ") + section_name(std::uint32_t(s.kind)) + ": " +
                                        ZSTD_getErrorName(n));
      buffer.resize(n);
      stored = buffer;
    }
    out.pieces.push_back(stored);
    const std::size_t e = kHeaderSize + i * kEntrySize;
    put_field<std::uint32_t>(out.head, e, static_cast<std::uint32_t>(s.kind));
    put_field<std::uint32_t>(out.head, e + 4, kCompressionZstd);
    put_field<std::uint64_t>(out.head, e + 8, offset);
    put_field<std::uint64_t>(out.head, e + 16, stored.size());
    put_field<std::uint64_t>(out.head, e + 24, raw_size);
    put_field<std::uint64_t>(out.head, e + 32, XXH3_64bits(stored.data(), stored.size()));
    put_field<std::uint64_t>(out.head, e + 40, 0);
    offset += stored.size();
  }
  std::memcpy(out.head.data(), kMagic, 8);
  put_field<std::uint32_t>(out.head, 8, kFormatVersion);
  put_field<std::uint32_t>(out.head, 12, 0);
  put_field<std::uint32_t>(out.head, 16, static_cast<std::uint32_t>(sections.size()));
  put_field<std::uint32_t>(out.head, 20, 0);
  put_field<std::uint64_t>(out.head, 24, XXH3_64bits(out.head.data() + kHeaderSize, table_size));
  put_field<std::uint64_t>(out.head, 32, XXH3_64bits(out.head.data(), 32));
  out.size = offset;
  return out;
}

Result<std::vector<std::byte>> write_container(std::span<const SectionInput> sections, const ContainerOptions& options) {
  auto pieces = container_pieces(sections, options);
  if (!pieces) return pieces.error();
  std::vector<std::byte> out;
  out.reserve(pieces->size);
  for (const auto& p : pieces->pieces) out.insert(out.end(), p.begin(), p.end());
  return out;
}

const SectionEntry* SectionTable::find(SectionKind kind) const {
  for (const auto& e : entries)
    if (e.kind == static_cast<std::uint32_t>(kind)) return &e;
  return nullptr;
}

Result<SectionTable> read_section_table(std::span<const std::byte> file) {
  if (file.size() < kHeaderSize) return damaged("file is " + std::to_string(file.size()) + " bytes, shorter than the header", 0);
  if (std::memcmp(file.data(), kMagic, 8) != 0) return damaged("not a scenemark document (bad magic)", 0);
  if (get_field<std::uint64_t>(file, 32) != XXH3_64bits(file.data(), 32)) return damaged("header checksum mismatch", 0);
  SectionTable table;
  table.version = get_field<std::uint32_t>(file, 8);
  if (table.version == 0 || table.version > kFormatVersion)
    return Error(ErrorCode::unsupported, "format version " + std::to_string(table.version) + " is newer than this reader (" +
                                             std::to_string(kFormatVersion) + ")", "header at offset 8");
  const auto count = get_field<std::uint32_t>(file, 16);
  if (count > kMaxSections) return damaged(std::to_string(count) + " sections is more than " + std::to_string(kMaxSections), 16);
  const std::size_t table_end = kHeaderSize + std::size_t{count} * kEntrySize;
  if (file.size() < table_end) return damaged("section table runs past the end of the file", kHeaderSize);
  if (get_field<std::uint64_t>(file, 24) != XXH3_64bits(file.data() + kHeaderSize, table_end - kHeaderSize))
    return damaged("section table checksum mismatch", kHeaderSize);

  std::uint64_t raw_total = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::size_t e = kHeaderSize + std::size_t{i} * kEntrySize;
    SectionEntry entry{get_field<std::uint32_t>(file, e), get_field<std::uint32_t>(file, e + 4),
                       get_field<std::uint64_t>(file, e + 8), get_field<std::uint64_t>(file, e + 16),
                       get_field<std::uint64_t>(file, e + 24)};
    const std::string name = section_name(entry.kind);
    auto fail = [&](const std::string& what) { return damaged(what, entry.offset, name); };
    // FMT-5: inside the file, after the table, one entry per kind, no two sharing a byte.
    if (entry.offset < table_end || entry.offset > file.size() || entry.stored_size > file.size() - entry.offset)
      return fail("section lies outside the file (" + std::to_string(entry.stored_size) + " bytes)");
    for (const auto& other : table.entries) {
      if (other.kind == entry.kind) return fail("a second " + name + " section (kind " + std::to_string(entry.kind) + ")");
      if (entry.offset < other.offset + other.stored_size && other.offset < entry.offset + entry.stored_size)
        return fail(std::string("section overlaps the ") + section_name(other.kind) + " section at offset " +
                    std::to_string(other.offset));
    }
    const auto stored = file.subspan(entry.offset, entry.stored_size);
    if (XXH3_64bits(stored.data(), stored.size()) != get_field<std::uint64_t>(file, e + 32)) return fail("checksum mismatch");
    if (name != "unknown") {  // a later version's section is skipped, never decompressed (FMT-31)
      if (entry.compression != kCompressionZstd) return fail("unknown compression " + std::to_string(entry.compression));
      if (entry.raw_size > entry.stored_size * kMaxExpansion + 4096)
        return fail("claims " + std::to_string(entry.raw_size) + " bytes from " + std::to_string(entry.stored_size));
      const unsigned long long framed = ZSTD_getFrameContentSize(stored.data(), stored.size());
      if (framed != entry.raw_size) return fail("compressed size does not match the table");
      // FMT-6: one budget for the whole file, however its sections share it.
      raw_total += entry.raw_size;
      if (raw_total > file.size() * kMaxExpansion + 4096)
        return fail("the sections claim " + std::to_string(raw_total) + " bytes in all from a file of " +
                    std::to_string(file.size()));
    }
    table.entries.push_back(entry);
  }
  return table;
}

Result<Section> read_section(std::span<const std::byte> file, const SectionEntry& entry) {
  Section s;
  s.kind = entry.kind;
  s.file_offset = entry.offset;
  s.stored_size = entry.stored_size;
  s.size = entry.raw_size;
  s.words.resize((entry.raw_size + 7) / 8);
  const auto stored = file.subspan(entry.offset, entry.stored_size);
  const ZstdDContext dctx = make_zstd_decompressor();
  const std::size_t got = ZSTD_decompressDCtx(dctx.get(), s.words.data(), s.words.size() * 8, stored.data(), stored.size());
  if (ZSTD_isError(got) || got != entry.raw_size) return damaged("cannot decompress", entry.offset, section_name(entry.kind));
  if (entry.raw_size % 8 != 0) std::memset(reinterpret_cast<std::byte*>(s.words.data()) + entry.raw_size, 0, s.words.size() * 8 - entry.raw_size);
  return s;
}

Result<std::vector<Section>> read_container(std::span<const std::byte> file) {
  auto table = read_section_table(file);
  if (!table) return table.error();
  std::vector<Section> sections;
  for (const auto& entry : table->entries) {
    if (std::string_view(section_name(entry.kind)) == "unknown") continue;
    auto s = read_section(file, entry);
    if (!s) return s.error();
    sections.push_back(std::move(*s));
  }
  return sections;
}

std::uint32_t container_version(std::span<const std::byte> file) {
  return file.size() >= kHeaderSize ? get_field<std::uint32_t>(file, 8) : 0;
}

}  // namespace sm::format
