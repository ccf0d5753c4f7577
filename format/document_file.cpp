#include "format/document_file.hpp"

#include <capnp/message.h>
#include <capnp/serialize.h>
#include <kj/exception.h>

#include <array>
#include <cstring>
#include <optional>
#include <string>

#include "format/atomic_file.hpp"
#include "format/capnp_codec.hpp"
#include "format/input_file.hpp"

namespace sm::format {

namespace {

// A message in flat-array form (segment table, then segments) in huge-page memory: the mesh's
// 40–80 MB are copied once, into pages whose first touch costs little (FMT-82), instead of
// through a kj array and then a vector, each of fresh 4 KiB pages.
using MessageBytes = std::vector<std::byte, UninitializedAllocator<std::byte>>;

MessageBytes to_bytes(capnp::MessageBuilder& message) {
  const auto segments = message.getSegmentsForOutput();
  const std::size_t count = segments.size();
  const std::size_t table_words = (count + 2) / 2;  // u32 count − 1, u32 size each, padded to a word
  std::size_t words = table_words;
  for (const auto& segment : segments) words += segment.size();
  MessageBytes out(words * sizeof(capnp::word));
  auto* table = reinterpret_cast<std::uint32_t*>(out.data());
  table[0] = static_cast<std::uint32_t>(count - 1);
  for (std::size_t i = 0; i < count; ++i) table[i + 1] = static_cast<std::uint32_t>(segments[i].size());
  if (count % 2 == 0) table[count + 1] = 0;
  std::byte* at = out.data() + table_words * sizeof(capnp::word);
  for (const auto& segment : segments) {
    const auto bytes = segment.asBytes();
    std::memcpy(at, bytes.begin(), bytes.size());
    at += bytes.size();
  }
  return out;
}

// A message builder whose first segment holds about `bytes`, zeroed huge-page memory (Cap'n
// Proto needs a zeroed first segment): a mesh or a segmentation is built in one segment.
class BulkMessageBuilder {
 public:
  explicit BulkMessageBuilder(std::size_t bytes)
      : first_(bytes / sizeof(capnp::word) + 1024), builder_(zeroed(first_), capnp::AllocationStrategy::GROW_HEURISTICALLY) {}
  capnp::MessageBuilder& get() { return builder_; }

 private:
  using Words = std::vector<capnp::word, UninitializedAllocator<capnp::word>>;
  static kj::ArrayPtr<capnp::word> zeroed(Words& words) {
    std::memset(static_cast<void*>(words.data()), 0, words.size() * sizeof(capnp::word));
    return kj::arrayPtr(words.data(), words.size());
  }
  Words first_;
  capnp::MallocMessageBuilder builder_;
};

std::string where(const Section& s) {
  return std::string("section ") + section_name(s.kind) + " at offset " + std::to_string(s.file_offset);
}

// Runs `decode` over a section's message; Cap'n Proto's structural errors become ours.
template <typename Root, typename Decode>
auto decode_section(const Section& s, Decode&& decode) -> decltype(decode(std::declval<typename Root::Reader>())) {
  try {
    kj::ArrayPtr<const capnp::word> words(reinterpret_cast<const capnp::word*>(s.words.data()), s.size / 8);
    if (s.size % 8 != 0) return Error(ErrorCode::corrupt_data, "message is not whole words", where(s));
    capnp::FlatArrayMessageReader reader(words, reader_options(words.size()));
    auto result = decode(reader.getRoot<Root>());
    if (!result) result.error().within(where(s));
    return result;
  } catch (const kj::Exception& e) {
    return Error(ErrorCode::corrupt_data, std::string("malformed message: ") + e.getDescription().cStr(), where(s));
  } catch (const std::exception& e) {
    return Error(ErrorCode::corrupt_data, std::string("cannot decode: ") + e.what(), where(s));
  }
}

// The sections of a history's file, ready for the container.
struct EncodedSections {
  MessageBytes mesh, segmentations, current, history;
  std::span<const std::byte> stored_mesh, stored_segmentations;
  std::array<SectionInput, 4> inputs() const {
    return {SectionInput{SectionKind::mesh, mesh, stored_mesh},
            SectionInput{SectionKind::segmentations, segmentations, stored_segmentations},
            SectionInput{SectionKind::current, current}, SectionInput{SectionKind::history, history}};
  }
};

EncodedSections encode_sections(const ops::History& history, const StoredSections* stored) {
  SegmentationTable table;
  capnp::MallocMessageBuilder current_msg, history_msg;
  {
    auto current = current_msg.initRoot<schema::Current>();
    encode_state(current.initState(), history.current(), table);
    current.setContentHash(history.current().content_hash());
    encode_mesh_summary(current.initMesh(), history.current().mesh().summary());  // FMT-81
  }
  {
    auto h = history_msg.initRoot<schema::History>();
    encode_state(h.initBase(), history.base(), table);
    auto changes = h.initChanges(static_cast<unsigned>(history.changes().size()));
    for (std::size_t i = 0; i < history.changes().size(); ++i)
      encode_change(changes[static_cast<unsigned>(i)], history.changes()[i], table);
  }
  EncodedSections out;
  // A mesh read from a file is written back as the file stored it (FMT-22).
  if (stored) out.stored_mesh = stored->mesh_section_of(history.current().mesh());
  if (out.stored_mesh.empty()) {
    BulkMessageBuilder mesh_msg(history.current().mesh().memory_bytes());
    encode_mesh(mesh_msg.get().initRoot<schema::Mesh>(), history.current().mesh());
    out.mesh = to_bytes(mesh_msg.get());
  }
  // So is the segmentations section while the table holds the segmentations it decoded to (FMT-23).
  if (stored) out.stored_segmentations = stored->segmentations_section_of(table.items());
  if (out.stored_segmentations.empty()) {
    std::size_t bytes = 0;
    for (const auto& s : table.items()) bytes += s->vertex_count() * sizeof(model::SupervertexIndex) + 64;
    BulkMessageBuilder segmentations_msg(bytes);
    encode_segmentations(segmentations_msg.get().initRoot<schema::Segmentations>(), table.items());
    out.segmentations = to_bytes(segmentations_msg.get());
  }
  out.current = to_bytes(current_msg);
  out.history = to_bytes(history_msg);
  return out;
}

}  // namespace

Result<std::vector<std::byte>> encode_document(const ops::History& history, const SaveOptions& options,
                                               const StoredSections* stored) {
  const auto sections = encode_sections(history, stored);
  const auto inputs = sections.inputs();
  return write_container(inputs, {options.compression_level, options.threads});
}

namespace {

// A deferred mesh's arrays, decoded from the mesh section of the image it was read from.
class StoredMeshSource final : public model::MeshSource {
 public:
  StoredMeshSource(std::shared_ptr<const FileImage> image, SectionEntry entry) : image_(std::move(image)), entry_(entry) {}
  Result<model::MeshData> load() const override {
    auto s = read_section(std::span<const std::byte>(image_->data(), image_->size()), entry_);
    if (!s) return s.error();
    return decode_section<schema::Mesh>(*s, [](schema::Mesh::Reader r) { return decode_mesh_data(r); });
  }

 private:
  std::shared_ptr<const FileImage> image_;
  SectionEntry entry_;
};

// Decodes `file`; when `image` holds it, the result keeps the big sections' stored bytes and
// `options` may defer the mesh.
Result<StoredDocument> decode_stored(std::span<const std::byte> file, std::shared_ptr<const FileImage> image,
                                     const ReadOptions& options) {
  StoredSections stored;
  auto table = read_section_table(file);
  if (!table) return table.error();
  if (table->find(SectionKind::merge_record))  // FMT-101
    return Error(ErrorCode::invalid_argument,
                 "this is a merge in progress, not a document: finish it with `scenemark merge --continue FILE` or drop it "
                 "with `scenemark merge --abort FILE`");
  for (auto kind : {SectionKind::mesh, SectionKind::segmentations, SectionKind::current, SectionKind::history})
    if (!table->find(kind))
      return Error(ErrorCode::corrupt_data, std::string("the ") + section_name(std::uint32_t(kind)) + " section is missing",
                   "section table");
  // FMT-6: each section is decompressed when its turn comes and its buffer dropped once decoded.
  auto section = [&](SectionKind kind) { return read_section(file, *table->find(kind)); };
  DecodeBudget budget(file.size());  // FMT-7

  // FMT-81: the current section records what the mesh section decodes to (files before it do
  // not), so a document opened for an edit that needs no geometry leaves the mesh undecoded.
  auto current_s = section(SectionKind::current);
  if (!current_s) return current_s.error();
  using MaybeSummary = std::optional<model::MeshSummary>;
  auto summary = decode_section<schema::Current>(*current_s, [](schema::Current::Reader r) -> Result<MaybeSummary> {
    return r.hasMesh() ? MaybeSummary(decode_mesh_summary(r.getMesh())) : MaybeSummary();
  });
  if (!summary) return summary.error();

  std::shared_ptr<const model::Mesh> mesh;
  const SectionEntry& mesh_entry = *table->find(SectionKind::mesh);
  if (options.defer_mesh && image && *summary && table->version == kFormatVersion) {
    mesh = model::Mesh::deferred(**summary, std::make_shared<const StoredMeshSource>(image, mesh_entry));
  } else {
    auto s = read_section(file, mesh_entry);
    if (!s) return s.error();
    auto decoded = decode_section<schema::Mesh>(*s, [](schema::Mesh::Reader r) { return decode_mesh(r); });
    if (!decoded) return decoded.error();
    mesh = std::move(*decoded);
    if (*summary && mesh->summary() != **summary)
      return Error(ErrorCode::corrupt_data, "the mesh does not match the summary recorded with the current state", where(*s));
  }
  if (image && table->version == kFormatVersion) {
    stored.mesh = mesh;
    stored.mesh_bytes = file.subspan(mesh_entry.offset, mesh_entry.stored_size);
  }
  Segmentations segmentations;
  {
    auto s = section(SectionKind::segmentations);
    if (!s) return s.error();
    auto decoded = decode_section<schema::Segmentations>(*s, [&](schema::Segmentations::Reader r) {
      return decode_segmentations(r, mesh->vertex_count(), budget);
    });
    if (!decoded) return decoded.error();
    segmentations = std::move(*decoded);
    if (image && table->version == kFormatVersion && !segmentations.empty()) {
      stored.segmentations = segmentations;
      stored.segmentation_bytes = file.subspan(s->file_offset, s->stored_size);
    }
  }
  Result<model::Document> current = Error(ErrorCode::corrupt_data, "unread");
  {
    const Section& s = *current_s;
    current = decode_section<schema::Current>(s, [&](schema::Current::Reader r) -> Result<model::Document> {
      auto doc = decode_state(r.getState(), mesh, segmentations, budget);
      if (doc && doc->content_hash() != r.getContentHash())
        return Error(ErrorCode::corrupt_data, "the current state does not have the content hash recorded with it");
      return doc;
    });
    if (!current) return current.error();
  }
  using Parts = std::pair<model::Document, std::vector<ops::Change>>;
  auto history_s = section(SectionKind::history);
  if (!history_s) return history_s.error();
  auto parts = decode_section<schema::History>(*history_s, [&](schema::History::Reader r) -> Result<Parts> {
    auto base = decode_state(r.getBase(), mesh, segmentations, budget);
    if (!base) return base.error().within("base");
    SM_TRY(budget.take(r.getChanges().size(), "changes"));
    std::vector<ops::Change> changes;
    changes.reserve(r.getChanges().size());
    unsigned i = 0;
    for (auto c : r.getChanges()) {
      auto change = decode_change(c, segmentations, budget);
      if (!change) return change.error().within("change " + std::to_string(i));
      changes.push_back(std::move(*change));
      ++i;
    }
    return Parts{std::move(*base), std::move(changes)};
  });
  if (!parts) return parts.error();
  auto history = ops::History::restored(std::move(parts->first), std::move(parts->second), std::move(*current));
  if (!history) return history.error().within("section history");
  if (image) stored.image = std::move(image);
  return StoredDocument{std::move(*history), std::move(stored)};
}

}  // namespace

Result<ops::History> decode_document(std::span<const std::byte> file) {
  auto document = decode_stored(file, nullptr, {});
  if (!document) return document.error();
  return std::move(document->history);
}

Result<StoredDocument> decode_document(std::shared_ptr<const FileImage> image, const ReadOptions& options) {
  SM_ASSERT(image != nullptr, "decoding no image");
  const std::span<const std::byte> file(image->data(), image->size());
  return decode_stored(file, std::move(image), options);
}

Status save_document(const std::filesystem::path& path, const ops::History& history, const SaveOptions& options,
                     const StoredSections* stored) {
  const auto sections = encode_sections(history, stored);
  const auto inputs = sections.inputs();
  auto pieces = container_pieces(inputs, {options.compression_level, options.threads});
  if (!pieces) return pieces.error();
  // Piece by piece: the stored mesh section goes from the image it was read into straight to
  // the file, never through a fresh 40 MB buffer (FMT-82).
  return write_atomically(path, [&](int fd) -> Status {
    for (const auto& piece : pieces->pieces) SM_TRY(write_all(fd, piece, path.string()));
    return {};
  });
}

Result<StoredDocument> read_document(const std::filesystem::path& path, const ReadOptions& options) {
  auto file = InputFile::open(path);
  if (!file) return file.error();
  // Huge pages whose only toucher is the read: no zero-fill, a few faults instead of 10,000.
  auto image = std::make_shared<FileImage>(file->size());
  SM_TRY(file->read_into(reinterpret_cast<char*>(image->data()), image->size()));
  auto document = decode_document(std::shared_ptr<const FileImage>(std::move(image)), options);
  if (!document) return document.error().within(path.string());
  return document;
}

Result<ops::History> load_document(const std::filesystem::path& path) {
  auto document = read_document(path);
  if (!document) return document.error();
  return std::move(document->history);
}

}  // namespace sm::format
