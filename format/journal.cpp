#include "format/fixed_fields.hpp"
#include "format/journal.hpp"

#include <capnp/message.h>
#include <capnp/serialize.h>
#include <fcntl.h>
#include <kj/exception.h>
#include <unistd.h>
#include <xxhash.h>
#include <zstd.h>

#include <cerrno>
#include <algorithm>
#include <cstring>

#include "format/atomic_file.hpp"
#include "format/capnp_codec.hpp"
#include "format/container.hpp"

namespace sm::format {

namespace {

constexpr char kMagic[8] = {'S', 'M', 'K', 'J', 'R', 'N', 'L', '\n'};
constexpr std::size_t kHeaderSize = 40;
constexpr std::uint32_t kVersion = 1;
constexpr std::uint32_t kRecordMagic = 0x4345524A;  // "JREC"
constexpr std::size_t kRecordHeader = 16;
constexpr std::uint32_t kMaxRecord = std::uint32_t{1} << 31;

Result<ops::Change> decode_record(std::span<const std::byte> payload) {
  const unsigned long long raw = ZSTD_getFrameContentSize(payload.data(), payload.size());
  if (raw == ZSTD_CONTENTSIZE_ERROR || raw == ZSTD_CONTENTSIZE_UNKNOWN || raw % 8 != 0 ||
      raw > payload.size() * std::uint64_t{1 << 14} + 4096)
    return Error(ErrorCode::corrupt_data, "record has an implausible size");
  std::vector<std::uint64_t, UninitializedAllocator<std::uint64_t>> words(raw / 8);
  const std::size_t got = ZSTD_decompress(words.data(), raw, payload.data(), payload.size());
  if (ZSTD_isError(got) || got != raw) return Error(ErrorCode::corrupt_data, "record does not decompress");
  try {
    kj::ArrayPtr<const capnp::word> view(reinterpret_cast<const capnp::word*>(words.data()), words.size());
    capnp::FlatArrayMessageReader reader(view, reader_options(view.size()));
    auto record = reader.getRoot<schema::JournalRecord>();
    // A record is charged as a file of its stored size (FMT-7); its segmentations' vertex counts
    // are checked when its ops apply (OP-1.2).
    DecodeBudget budget(payload.size());
    auto segmentations = decode_segmentations(record.getSegmentations(), std::nullopt, budget);
    if (!segmentations) return segmentations.error();
    return decode_change(record.getChange(), *segmentations, budget);
  } catch (const kj::Exception& e) {
    return Error(ErrorCode::corrupt_data, std::string("malformed record: ") + e.getDescription().cStr());
  }
}

}  // namespace

std::filesystem::path journal_path(const std::filesystem::path& document) {
  return document.string() + ".journal";
}

std::vector<std::byte> encode_journal_header(const model::Uuid& base_head) {
  std::vector<std::byte> h(kHeaderSize);
  std::memcpy(h.data(), kMagic, 8);
  put_field<std::uint32_t>(h, 8, kVersion);
  put_field<std::uint32_t>(h, 12, 0);
  put_field<std::uint64_t>(h, 16, base_head.hi);
  put_field<std::uint64_t>(h, 24, base_head.lo);
  put_field<std::uint64_t>(h, 32, XXH3_64bits(h.data(), 32));
  return h;
}

std::vector<std::byte> encode_journal_record(const ops::Change& change) {
  capnp::MallocMessageBuilder message;
  auto record = message.initRoot<schema::JournalRecord>();
  SegmentationTable table;
  encode_change(record.initChange(), change, table);
  encode_segmentations(record.initSegmentations(), table.items());
  auto words = capnp::messageToFlatArray(message);
  auto bytes = words.asBytes();
  std::vector<std::byte> out(kRecordHeader + ZSTD_compressBound(bytes.size()));
  const std::size_t stored = ZSTD_compress(out.data() + kRecordHeader, out.size() - kRecordHeader, bytes.begin(), bytes.size(), 1);
  SM_ASSERT(!ZSTD_isError(stored), "zstd cannot compress a journal record");
  out.resize(kRecordHeader + stored);
  put_field<std::uint32_t>(out, 0, kRecordMagic);
  put_field<std::uint32_t>(out, 4, static_cast<std::uint32_t>(stored));
  put_field<std::uint64_t>(out, 8, XXH3_64bits(out.data() + kRecordHeader, stored));
  return out;
}

Result<JournalContents> decode_journal(std::span<const std::byte> image) {
  if (image.size() < kHeaderSize && std::memcmp(image.data(), kMagic, std::min<std::size_t>(image.size(), 8)) == 0) {
    // A journal whose header was cut short by a crash while it was being started holds no change.
    JournalContents empty;
    empty.torn_at = 0;
    empty.torn_reason = "journal header cut short";
    return empty;
  }
  JournalContents out;
  // FMT-45: a damaged header does not lock the document: its records frame and checksum
  // themselves, so the intact ones are still read; the damage is reported for the writer to
  // set the journal aside.
  if (image.size() < kHeaderSize || std::memcmp(image.data(), kMagic, 8) != 0)
    out.header_problem = "journal header damaged at offset 0 (bad magic)";
  else if (get_field<std::uint64_t>(image, 32) != XXH3_64bits(image.data(), 32))
    out.header_problem = "journal header damaged at offset 0 (checksum mismatch)";
  else if (get_field<std::uint32_t>(image, 8) != kVersion)
    return Error(ErrorCode::unsupported, "journal version " + std::to_string(get_field<std::uint32_t>(image, 8)),
                 "journal header at offset 8");
  else
    out.base_head = {get_field<std::uint64_t>(image, 16), get_field<std::uint64_t>(image, 24)};
  if (image.size() < kHeaderSize) {
    out.torn_at = 0;
    out.torn_reason = "journal header cut short";
    return out;
  }
  std::size_t at = kHeaderSize;
  auto torn = [&](std::string reason) {
    out.torn_at = at;
    out.torn_reason = std::move(reason);
  };
  while (at < image.size()) {
    if (image.size() - at < kRecordHeader) {
      torn("record header cut short");
      break;
    }
    const auto magic = get_field<std::uint32_t>(image, at);
    const auto length = get_field<std::uint32_t>(image, at + 4);
    if (magic != kRecordMagic || length > kMaxRecord) {
      torn("bad record frame");
      break;
    }
    if (image.size() - at - kRecordHeader < length) {
      torn("record cut short");
      break;
    }
    const auto payload = image.subspan(at + kRecordHeader, length);
    if (XXH3_64bits(payload.data(), payload.size()) != get_field<std::uint64_t>(image, at + 8)) {
      torn("record checksum mismatch");
      break;
    }
    auto change = decode_record(payload);
    if (!change) {
      torn(change.error().message);
      break;
    }
    out.changes.push_back(std::move(*change));
    at += kRecordHeader + length;
  }
  out.valid_bytes = out.torn_at.value_or(at);
  return out;
}

Result<JournalContents> read_journal(const std::filesystem::path& document) {
  const auto path = journal_path(document);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return JournalContents{};
  auto data = read_file(path);
  if (!data) return data.error();
  auto contents = decode_journal(std::as_bytes(std::span(data->data(), data->size())));
  if (!contents) return contents.error().within(path.string());
  return contents;
}

Result<JournalWriter> JournalWriter::open(const std::filesystem::path& document, const model::Uuid& base_head) {
  const auto path = journal_path(document);
  auto contents = read_journal(document);
  if (!contents) return contents.error();
  if (!contents->header_problem.empty())  // the store sets such a journal aside first (FMT-45)
    return Error(ErrorCode::corrupt_data, contents->header_problem + ": not appending to it", path.string());
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return Error(ErrorCode::io, "cannot open " + path.string() + ": " + std::strerror(errno));
  std::uint64_t size = contents->valid_bytes;
  if (size == 0) {  // new (or empty) journal: write its header
    auto header = encode_journal_header(base_head);
    if (::ftruncate(fd, 0) != 0 || !write_all(fd, header, path.string()) || ::fsync(fd) != 0) {
      ::close(fd);
      return Error(ErrorCode::io, "cannot start journal " + path.string() + ": " + std::strerror(errno));
    }
    size = header.size();
  } else if (contents->torn_at && ::ftruncate(fd, static_cast<off_t>(size)) != 0) {
    ::close(fd);
    return Error(ErrorCode::io, "cannot cut the torn tail of " + path.string() + ": " + std::strerror(errno));
  }
  if (::lseek(fd, static_cast<off_t>(size), SEEK_SET) < 0) {
    ::close(fd);
    return Error(ErrorCode::io, "cannot seek in " + path.string());
  }
  return JournalWriter(fd, path, size);
}

JournalWriter::JournalWriter(JournalWriter&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)), size_(o.size_) { o.fd_ = -1; }

JournalWriter& JournalWriter::operator=(JournalWriter&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    path_ = std::move(o.path_);
    size_ = o.size_;
    o.fd_ = -1;
  }
  return *this;
}

JournalWriter::~JournalWriter() {
  if (fd_ >= 0) ::close(fd_);
}

Status JournalWriter::append(const ops::Change& change) {
  const auto record = encode_journal_record(change);
  if (Status written = write_all(fd_, record, path_.string()); !written) {
    // Leave no half record for later appends to follow: cut back to the last whole one.
    if (::ftruncate(fd_, static_cast<off_t>(size_)) == 0) ::lseek(fd_, static_cast<off_t>(size_), SEEK_SET);
    return written;
  }
  if (::fdatasync(fd_) != 0) return Error(ErrorCode::io, "cannot flush " + path_.string() + ": " + std::strerror(errno));
  size_ += record.size();
  return {};
}

}  // namespace sm::format
