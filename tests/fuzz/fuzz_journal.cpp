// libFuzzer target: decode_journal on an arbitrary journal image. Only a damaged header is an
// error; a damaged record ends the valid prefix. Neither may crash, abort or over-allocate.
//
// Records are zstd-compressed Cap'n Proto messages behind an xxHash checksum (format/journal.cpp),
// so the custom mutator mostly decompresses one record, mutates the message, and frames it again
// with a valid checksum; it also drops, duplicates and swaps whole records. The rest of the time
// it mutates raw bytes, which exercises the header and the framing checks.
#include <xxhash.h>
#include <zstd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <span>
#include <vector>

#include "format/journal.hpp"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace {

// The journal layout of format/journal.cpp (spec/format.md): a 40-byte header, then records of
// {u32 magic, u32 payload length, u64 XXH3 of the payload} followed by the payload.
constexpr std::size_t kHeaderSize = 40;
constexpr std::size_t kRecordHeader = 16;
constexpr std::uint32_t kRecordMagic = 0x4345524A;

std::span<const std::byte> as_bytes(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const std::byte*>(data), size};
}

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_journal: %s\n", what);
  __builtin_trap();
}

std::uint32_t get32(const uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

std::vector<uint8_t> frame(const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> out(kRecordHeader + payload.size());
  const std::uint32_t length = static_cast<std::uint32_t>(payload.size());
  const std::uint64_t checksum = XXH3_64bits(payload.data(), payload.size());
  std::memcpy(out.data(), &kRecordMagic, 4);
  std::memcpy(out.data() + 4, &length, 4);
  std::memcpy(out.data() + 8, &checksum, 8);
  if (!payload.empty()) std::memcpy(out.data() + kRecordHeader, payload.data(), payload.size());
  return out;
}

// Mutates the decompressed message of a payload; an empty result when it does not decompress.
std::vector<uint8_t> mutate_payload(const uint8_t* payload, size_t size, std::minstd_rand& rng) {
  const unsigned long long raw = ZSTD_getFrameContentSize(payload, size);
  if (raw == ZSTD_CONTENTSIZE_ERROR || raw == ZSTD_CONTENTSIZE_UNKNOWN || raw > (1u << 20)) return {};
  std::vector<uint8_t> message(raw + 256);
  const size_t got = ZSTD_decompress(message.data(), raw, payload, size);
  if (ZSTD_isError(got) || got != raw) return {};
  size_t n = LLVMFuzzerMutate(message.data(), raw, message.size());
  if (rng() % 8 != 0) n &= ~size_t{7};  // mostly whole words, as a Cap'n Proto message is
  std::vector<uint8_t> out(ZSTD_compressBound(n));
  const size_t stored = ZSTD_compress(out.data(), out.size(), message.data(), n, 1);
  if (ZSTD_isError(stored)) return {};
  out.resize(stored);
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto contents = sm::format::decode_journal(as_bytes(data, size));
  if (!contents) {
    if (contents.error().message.empty()) fail("an error without a message");
    return 0;
  }
  if (contents->valid_bytes > size) fail("the valid prefix is longer than the journal");
  if (contents->torn_at && (*contents->torn_at != contents->valid_bytes || contents->torn_reason.empty()))
    fail("a torn tail without its offset or reason");
  // Whatever the reader accepts, the writer can write, and writing what it reads back gives the
  // same bytes (encode ∘ decode is the identity on encoded records).
  for (const auto& change : contents->changes) {
    auto record = sm::format::encode_journal_record(change);
    auto image = sm::format::encode_journal_header(contents->base_head);
    image.insert(image.end(), record.begin(), record.end());
    auto again = sm::format::decode_journal(image);
    if (!again || again->torn_at || again->changes.size() != 1) fail("a re-encoded record does not decode");
    if (sm::format::encode_journal_record(again->changes[0]) != record)
      fail("a re-encoded record decodes to a different change");
  }
  return 0;
}

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
  std::minstd_rand rng(seed);
  if (rng() % 8 != 0 && size >= kHeaderSize) {
    // Split into whole, well-framed records; whatever follows the last one is kept as a tail.
    std::vector<std::vector<uint8_t>> records;
    size_t at = kHeaderSize;
    while (size - at >= kRecordHeader && get32(data + at) == kRecordMagic &&
           get32(data + at + 4) <= size - at - kRecordHeader) {
      const size_t length = get32(data + at + 4);
      records.emplace_back(data + at, data + at + kRecordHeader + length);
      at += kRecordHeader + length;
    }
    std::vector<uint8_t> tail(data + at, data + size);
    if (!records.empty()) {
      const size_t i = rng() % records.size();
      switch (rng() % 8) {
        case 0: records.erase(records.begin() + static_cast<std::ptrdiff_t>(i)); break;
        case 1: records.insert(records.begin() + static_cast<std::ptrdiff_t>(rng() % records.size()), records[i]); break;
        case 2: std::swap(records[i], records[rng() % records.size()]); break;
        default: {
          auto payload = mutate_payload(records[i].data() + kRecordHeader, records[i].size() - kRecordHeader, rng);
          if (!payload.empty()) records[i] = frame(payload);
        }
      }
      std::vector<uint8_t> out(data, data + kHeaderSize);
      for (const auto& r : records) out.insert(out.end(), r.begin(), r.end());
      out.insert(out.end(), tail.begin(), tail.end());
      if (out.size() <= max_size) {
        std::memcpy(data, out.data(), out.size());
        return out.size();
      }
    }
  }
  return LLVMFuzzerMutate(data, size, max_size);
}
