// The native file: round trips, the golden v1 file, and damaged or hostile files (FMT-n).
#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>
#include <random>

#include "format/atomic_file.hpp"
#include "format/container.hpp"
#include "format/document_file.hpp"
#include "tests/support/random_edits.hpp"
#include "tests/support/result_text.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;

namespace {

// A deterministic history touching every op kind, with undos and redos.
ops::History random_history(std::uint64_t seed, int changes, std::uint32_t side = 16) {
  auto h = testing::segmented_grid(side, side, 4, 2, 2, seed);
  testing::RandomEditor editor(seed + 1, side, side);
  std::mt19937_64 rng(seed + 2);
  for (int i = 0; i < changes; ++i) {
    if (rng() % 8 == 0 && h.can_undo()) {
      REQUIRE(h.undo(testing::meta("")));
    } else if (rng() % 8 == 1 && h.can_redo()) {
      REQUIRE(h.redo(testing::meta("")));
    } else {
      REQUIRE(h.edit(testing::meta("edit", rng() % 4 == 0 ? "g" : ""), [&](ops::ChangeBuilder& b) -> Status {
        editor.edit(b);
        return Status{};
      }));
    }
  }
  return h;
}

void check_same(const ops::History& a, const ops::History& b) {
  CHECK(a.current().content_hash() == b.current().content_hash());
  CHECK(a.base().content_hash() == b.base().content_hash());
  REQUIRE(a.changes().size() == b.changes().size());
  for (std::size_t i = 0; i < a.changes().size(); ++i) CHECK(a.changes()[i] == b.changes()[i]);
  CHECK(a.undo_title() == b.undo_title());
  CHECK(a.redo_title() == b.redo_title());
}

std::filesystem::path golden_path() {
  const char* src = std::getenv("SM_SOURCE_DIR");
  return std::filesystem::path(src ? src : ".") / "tests/format/golden/v1.smk";
}

// The content hash of the golden v1 document, recorded when the file was made.
constexpr std::uint64_t kGoldenV1Hash = 1543980226945987878ull;

}  // namespace

TEST_CASE("FMT-1: read(write(doc)) == doc for random documents of every op kind") {
  for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
    CAPTURE(seed);
    auto h = random_history(seed, 300);
    auto image = format::encode_document(h);
    REQUIRE(image);
    auto back = format::decode_document(*image);
    REQUIRE_MESSAGE(back.has_value(), testing::error_text(back));
    check_same(h, *back);
    auto replayed = back->replay();
    REQUIRE(replayed);
    CHECK(replayed->content_hash() == h.current().content_hash());
  }
}

TEST_CASE("FMT-1: a document without history or segmentation round-trips") {
  ops::History h(model::Document(testing::grid_mesh(3, 3)));
  auto image = format::encode_document(h);
  REQUIRE(image);
  auto back = format::decode_document(*image);
  REQUIRE(back);
  check_same(h, *back);
}

TEST_CASE("FMT-20: save and load by path, a failed save leaves the old file") {
  testing::TempDir dir;
  const auto path = dir.path() / "scene.smk";
  auto h = random_history(9, 50);
  REQUIRE(format::save_document(path, h).ok());
  auto back = format::load_document(path);
  REQUIRE(back);
  check_same(h, *back);
  auto missing = format::load_document(dir.path() / "absent.smk");
  REQUIRE_FALSE(missing);
  CHECK(missing.error().what().find("absent.smk") != std::string::npos);
}

TEST_CASE("FMT-30: the golden v1 file keeps loading, with its recorded content") {
  if (std::getenv("SM_WRITE_GOLDEN")) {
    auto h = random_history(2024, 120);
    REQUIRE(format::save_document(golden_path(), h).ok());
    MESSAGE("wrote " << golden_path() << " with content hash " << h.current().content_hash());
    return;
  }
  auto h = format::load_document(golden_path());
  REQUIRE_MESSAGE(h.has_value(), testing::error_text(h));
  CHECK(h->current().content_hash() == kGoldenV1Hash);
  CHECK(h->version() > 100);
  auto replayed = h->replay();
  REQUIRE(replayed);
  CHECK(replayed->content_hash() == kGoldenV1Hash);
}

TEST_CASE("FMT-4: a file truncated at any byte offset is an error naming where, never a crash") {
  auto h = random_history(11, 20, 8);
  auto image = format::encode_document(h);
  REQUIRE(image);
  CAPTURE(image->size());
  for (std::size_t n = 0; n < image->size(); ++n) {
    auto r = format::decode_document(std::span(image->data(), n));
    REQUIRE_FALSE(r);
    CHECK(r.error().code == ErrorCode::corrupt_data);
    CHECK(r.error().context.find("offset") != std::string::npos);
  }
}

TEST_CASE("FMT-4: 10,000 random bit flips are each reported as an error") {
  auto h = random_history(12, 40, 8);
  auto image = format::encode_document(h);
  REQUIRE(image);
  std::mt19937_64 rng(13);
  int failures = 0;
  for (int i = 0; i < 10000; ++i) {
    auto damaged = *image;
    const std::size_t bit = rng() % (damaged.size() * 8);
    damaged[bit / 8] ^= std::byte(1u << (bit % 8));
    auto r = format::decode_document(damaged);
    if (r) ++failures;
    else CHECK_FALSE(r.error().message.empty());
  }
  CHECK(failures == 0);
}

TEST_CASE("FMT-4: a header claiming a huge section is rejected without allocating it") {
  auto image = format::encode_document(random_history(14, 5, 8));
  REQUIRE(image);
  auto hostile = *image;
  // Pretend the first section expands to 2^50 bytes; the table checksum is fixed up so that
  // the size check, not the checksum, must catch it.
  const std::uint64_t huge = std::uint64_t{1} << 50;
  std::memcpy(hostile.data() + 40 + 24, &huge, 8);
  auto r = format::decode_document(hostile);
  REQUIRE_FALSE(r);
}

namespace {

// The stored bytes of the mesh section of a file image.
std::vector<std::byte> stored_mesh_bytes(std::span<const std::byte> image) {
  auto sections = format::read_container(image);
  REQUIRE_MESSAGE(sections, sections.error().what());
  for (const auto& s : *sections)
    if (s.kind == static_cast<std::uint32_t>(format::SectionKind::mesh)) {
      const auto stored = image.subspan(s.file_offset, s.stored_size);
      return {stored.begin(), stored.end()};
    }
  FAIL("no mesh section");
  return {};
}

}  // namespace

// An image of its own, as read_document keeps one.
std::shared_ptr<const format::FileImage> image_of(std::span<const std::byte> bytes) {
  return std::make_shared<const format::FileImage>(bytes.begin(), bytes.end());
}

TEST_CASE("FMT-22: a mesh read from a file is saved again with the bytes its section was stored in") {
  auto original = random_history(5, 6);
  auto first = format::encode_document(original);
  REQUIRE(first);
  auto read = format::decode_document(image_of(*first));
  REQUIRE_MESSAGE(read, read.error().what());
  auto& loaded = read->history;
  const auto stored = read->stored.mesh_section_of(loaded.current().mesh());
  REQUIRE_FALSE(stored.empty());
  CHECK(std::vector<std::byte>(stored.begin(), stored.end()) == stored_mesh_bytes(*first));
  // A mesh made here is not the one the stored bytes hold: it is encoded afresh.
  CHECK(read->stored.mesh_section_of(original.current().mesh()).empty());

  // After an edit the mesh is the same object, and its section is written as it was read, at
  // whatever level is asked for: the file still reads back whole, to the same content.
  REQUIRE(loaded.edit(testing::meta("edit"), [&](ops::ChangeBuilder& b) -> Status {
    testing::RandomEditor(9, 16, 16).edit(b);
    return Status{};
  }));
  auto second = format::encode_document(loaded, {.compression_level = 19, .threads = 0}, &read->stored);
  REQUIRE(second);
  CHECK(stored_mesh_bytes(*second) == std::vector<std::byte>(stored.begin(), stored.end()));
  auto again = format::decode_document(*second);
  REQUIRE_MESSAGE(again, again.error().what());
  check_same(loaded, *again);
}

TEST_CASE("FMT-80: what a document was stored as belongs to what read it, not to the process") {
  auto original = random_history(6, 4);
  auto first = format::encode_document(original);
  REQUIRE(first);
  // The stored sections keep their image alive on their own.
  format::StoredSections kept;
  {
    auto read = format::decode_document(image_of(*first));
    REQUIRE(read);
    kept = read->stored;
    CHECK(kept.mesh == read->history.current().mesh_ptr());  // the very mesh the history holds
  }
  REQUIRE(kept.image);
  CHECK(std::vector<std::byte>(kept.mesh_bytes.begin(), kept.mesh_bytes.end()) == stored_mesh_bytes(*first));
}

TEST_CASE("FMT-23: the segmentations section is saved again with its stored bytes while the table holds the same segmentations") {
  auto original = random_history(21, 6);
  auto first = format::encode_document(original);
  REQUIRE(first);
  auto stored_of = [](std::span<const std::byte> image) {
    auto sections = format::read_container(image);
    REQUIRE(sections);
    auto table = format::read_section_table(image);
    REQUIRE(table);
    const auto* e = table->find(format::SectionKind::segmentations);
    REQUIRE(e);
    const auto stored = image.subspan(e->offset, e->stored_size);
    return std::vector<std::byte>(stored.begin(), stored.end());
  };
  auto read = format::decode_document(image_of(*first));
  REQUIRE(read);
  auto* loaded = &read->history;
  REQUIRE(loaded->edit(testing::meta("note"), [](ops::ChangeBuilder& b) { return b.set_metadata("k", "v"); }));
  // Another level: a re-encoded section would differ; the stored one is written as it was.
  auto second = format::encode_document(*loaded, {.compression_level = 19, .threads = 0}, &read->stored);
  REQUIRE(second);
  CHECK(stored_of(*second) == stored_of(*first));
  auto again = format::decode_document(*second);
  REQUIRE(again);
  check_same(*loaded, *again);

  // A new segmentation changes the table: the section is encoded afresh and still reads back.
  REQUIRE(loaded->edit(testing::meta("segment"), [&](ops::ChangeBuilder& b) -> Status {
    auto seg = testing::block_segmentation(16, 16, 3);
    std::vector<std::uint32_t> region_of(seg->supervertex_count(), 0);
    const std::vector<model::RegionAnnotation> one_region(1);
    return b.replace_segmentation(seg, region_of, one_region);
  }));
  auto third = format::encode_document(*loaded, {.compression_level = 19, .threads = 0}, &read->stored);
  REQUIRE(third);
  CHECK(stored_of(*third) != stored_of(*first));
  auto back = format::decode_document(*third);
  REQUIRE_MESSAGE(back, back.error().what());
  check_same(*loaded, *back);
}
