#include "format/document_file.hpp"

#include <capnp/message.h>
#include <capnp/serialize.h>
#include <kj/exception.h>

#include <string>

#include "format/atomic_file.hpp"
#include "format/capnp_codec.hpp"
#include "format/stored_mesh.hpp"

namespace sm::format {

namespace {

// Flattens a built message into bytes, without an intermediate copy per segment.
std::vector<std::byte> to_bytes(capnp::MessageBuilder& message) {
  kj::Array<capnp::word> words = capnp::messageToFlatArray(message);
  auto bytes = words.asBytes();
  return std::vector<std::byte>(reinterpret_cast<const std::byte*>(bytes.begin()),
                                reinterpret_cast<const std::byte*>(bytes.end()));
}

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

}  // namespace

Result<std::vector<std::byte>> encode_document(const ops::History& history, const SaveOptions& options) {
  SegmentationTable table;
  capnp::MallocMessageBuilder current_msg, history_msg, mesh_msg, segmentations_msg;
  {
    auto current = current_msg.initRoot<schema::Current>();
    encode_state(current.initState(), history.current(), table);
    current.setContentHash(history.current().content_hash());
  }
  {
    auto h = history_msg.initRoot<schema::History>();
    encode_state(h.initBase(), history.base(), table);
    auto changes = h.initChanges(static_cast<unsigned>(history.changes().size()));
    for (std::size_t i = 0; i < history.changes().size(); ++i)
      encode_change(changes[static_cast<unsigned>(i)], history.changes()[i], table);
  }
  // A mesh read from a file is written back as the file stored it (FMT-22).
  const auto stored_mesh = stored_mesh_section(history.current().mesh());
  if (!stored_mesh) encode_mesh(mesh_msg.initRoot<schema::Mesh>(), history.current().mesh());
  // So is the segmentations section while the table holds the segmentations it decoded to (FMT-23).
  const auto stored_segmentations = stored_segmentations_section(table.items());
  if (!stored_segmentations) encode_segmentations(segmentations_msg.initRoot<schema::Segmentations>(), table.items());

  const auto mesh = stored_mesh ? std::vector<std::byte>{} : to_bytes(mesh_msg),
             segmentations = stored_segmentations ? std::vector<std::byte>{} : to_bytes(segmentations_msg),
             current = to_bytes(current_msg), changes = to_bytes(history_msg);
  auto stored_span = [](const std::shared_ptr<const std::vector<std::byte>>& s) {
    return s ? std::span<const std::byte>(*s) : std::span<const std::byte>{};
  };
  const SectionInput sections[] = {{SectionKind::mesh, mesh, stored_span(stored_mesh)},
                                   {SectionKind::segmentations, segmentations, stored_span(stored_segmentations)},
                                   {SectionKind::current, current},
                                   {SectionKind::history, changes}};
  return write_container(sections, {options.compression_level, options.threads});
}

Result<ops::History> decode_document(std::span<const std::byte> file) {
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

  std::shared_ptr<const model::Mesh> mesh;
  {
    auto s = section(SectionKind::mesh);
    if (!s) return s.error();
    auto decoded = decode_section<schema::Mesh>(*s, [](schema::Mesh::Reader r) { return decode_mesh(r); });
    if (!decoded) return decoded.error();
    mesh = std::move(*decoded);
    if (table->version == kFormatVersion) remember_stored_mesh(mesh, file.subspan(s->file_offset, s->stored_size));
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
    if (table->version == kFormatVersion) remember_stored_segmentations(segmentations, file.subspan(s->file_offset, s->stored_size));
  }
  Result<model::Document> current = Error(ErrorCode::corrupt_data, "unread");
  {
    auto s = section(SectionKind::current);
    if (!s) return s.error();
    current = decode_section<schema::Current>(*s, [&](schema::Current::Reader r) -> Result<model::Document> {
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
  return history;
}

Status save_document(const std::filesystem::path& path, const ops::History& history, const SaveOptions& options) {
  auto image = encode_document(history, options);
  if (!image) return image.error();
  return write_atomically(path, [&](int fd) { return write_all(fd, *image, path.string()); });
}

Result<ops::History> load_document(const std::filesystem::path& path) {
  auto data = read_file(path);
  if (!data) return data.error();
  auto history = decode_document(std::as_bytes(std::span(data->data(), data->size())));
  if (!history) return history.error().within(path.string());
  return history;
}

}  // namespace sm::format
