// Hostile .smk files made by tests/support/crafted_documents: what the table may say (FMT-5),
// what a section may claim (FMT-6), what lists may decode to (FMT-7), and text kept whole (FMT-14).
#include <doctest/doctest.h>

#include <cstring>

#include "format/container.hpp"
#include "format/document_file.hpp"
#include "format/decode_budget.hpp"
#include "tests/support/crafted_documents.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;
using testing::CraftedEntry;
using testing::StoredSection;

namespace {

constexpr std::uint32_t kMesh = 1, kSegmentations = 2, kCurrent = 3, kHistory = 4;

// A small segmented document with a few changes, as our writer writes it.
std::vector<std::byte> honest_image() {
  auto h = testing::segmented_grid(8, 8, 2, 2, 2, 7);
  REQUIRE(h.edit(testing::meta("note"), [](ops::ChangeBuilder& b) { return b.set_metadata("k", "v"); }));
  auto image = format::encode_document(h);
  REQUIRE(image);
  return *image;
}

std::vector<StoredSection> sections_of(const std::vector<std::byte>& image) { return testing::stored_sections(image); }

StoredSection& section(std::vector<StoredSection>& sections, std::uint32_t kind) {
  for (auto& s : sections)
    if (s.kind == kind) return s;
  FAIL("no such section");
  return sections.front();
}

// Decoding must fail with an error whose text holds `expected`.
void refused(std::span<const std::byte> file, const std::string& expected) {
  auto r = format::decode_document(file);
  REQUIRE_FALSE(r);
  CHECK_MESSAGE(r.error().what().find(expected) != std::string::npos, r.error().what());
}

StoredSection raw_section(std::uint32_t kind, const std::vector<std::byte>& message) {
  return {kind, testing::zstd_frame(message), message.size()};
}

}  // namespace

TEST_CASE("FMT-5: the honest file reads back, so each refusal below is the crafted difference") {
  const auto image = honest_image();
  auto again = testing::crafted_file(sections_of(image));
  CHECK(format::decode_document(again));
}

TEST_CASE("FMT-5: a second section of one kind is refused, however many entries repeat it") {
  auto sections = sections_of(honest_image());
  sections.push_back(section(sections, kHistory));
  refused(testing::crafted_file(sections), "a second history section");

  // 64 entries naming one frame (the 1.85 GB file): the second is refused.
  auto base = sections_of(honest_image());
  std::vector<CraftedEntry> entries;
  std::vector<std::byte> body;
  for (const auto& s : base) {
    entries.push_back({s.kind, body.size(), s.stored.size(), s.raw_size});
    body.insert(body.end(), s.stored.begin(), s.stored.end());
  }
  while (entries.size() < 64) entries.push_back(entries.front());
  refused(testing::crafted_file(entries, body), "a second mesh section");
}

TEST_CASE("FMT-5: sections that share bytes are refused: a history entry naming the current section's bytes") {
  auto sections = sections_of(honest_image());
  std::vector<CraftedEntry> entries;
  std::vector<std::byte> body;
  for (const auto& s : sections) {
    if (s.kind == kHistory) continue;
    entries.push_back({s.kind, body.size(), s.stored.size(), s.raw_size});
    body.insert(body.end(), s.stored.begin(), s.stored.end());
  }
  // Today's reader decoded the Current message as a History (base = the current state, no
  // changes): a valid-looking document whose history was gone.
  CraftedEntry history = entries.back();
  REQUIRE(history.kind == kCurrent);
  history.kind = kHistory;
  entries.push_back(history);
  refused(testing::crafted_file(entries, body), "overlaps the current section");

  // Entries of kinds this reader does not know may not share bytes either.
  entries.pop_back();
  CraftedEntry unknown = entries.front();
  unknown.kind = 1000;
  entries.push_back(unknown);
  refused(testing::crafted_file(entries, body), "overlaps the mesh section");
}

TEST_CASE("FMT-5: a section outside the file is refused") {
  auto sections = sections_of(honest_image());
  std::vector<CraftedEntry> entries;
  std::vector<std::byte> body;
  for (const auto& s : sections) {
    entries.push_back({s.kind, body.size(), s.stored.size(), s.raw_size});
    body.insert(body.end(), s.stored.begin(), s.stored.end());
  }
  entries.back().stored_size += 1;
  refused(testing::crafted_file(entries, body), "outside the file");
}

TEST_CASE("FMT-6: a zstd frame that claims more than it holds is an error, its claim never touched") {
  auto sections = sections_of(honest_image());
  auto& mesh = section(sections, kMesh);
  const std::uint64_t claimed = std::uint64_t{1} << 30;
  // 128 KiB of stored bytes may claim up to 2 GiB (FMT-4's ratio): the claim passes the size
  // check, and decompression then finds the frame short.
  std::vector<std::byte> noise(std::size_t{128} << 10);
  std::uint64_t x = 88172645463325252ull;
  for (auto& b : noise) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    b = static_cast<std::byte>(x);
  }
  mesh.stored = testing::with_claimed_size(testing::zstd_frame(noise), claimed);
  mesh.raw_size = claimed;
  refused(testing::crafted_file(sections), "section mesh at offset");
  auto table = format::read_section_table(testing::crafted_file(sections));
  REQUIRE(table);  // the table is sound: only decompressing the mesh finds the lie
}

TEST_CASE("FMT-6: sections are decompressed only when needed: an unknown kind's bytes never are") {
  auto sections = sections_of(honest_image());
  // Not a zstd frame at all, but checksummed: a later version's section, skipped (FMT-31).
  sections.push_back({77, std::vector<std::byte>(64, std::byte{0x5a}), std::uint64_t{1} << 40});
  CHECK(format::decode_document(testing::crafted_file(sections)));
}

TEST_CASE("FMT-7: a history of 4M empty changes is refused by the list budget, not decoded") {
  auto sections = sections_of(honest_image());
  section(sections, kHistory) = raw_section(kHistory, testing::empty_struct_list_message(2, 1, 4u << 20));
  const auto file = testing::crafted_file(sections);
  CHECK(file.size() < 64 * 1024);
  refused(file, "budget");
}

TEST_CASE("FMT-7: 4M empty segmentations are refused") {
  auto sections = sections_of(honest_image());
  section(sections, kSegmentations) = raw_section(kSegmentations, testing::empty_struct_list_message(1, 0, 4u << 20));
  refused(testing::crafted_file(sections), "budget");
}

TEST_CASE("FMT-7: a segmentation no state uses, with the wrong vertex count, is refused") {
  // An unsegmented document: its segmentations section is unused. One Array {count 3, raw, 12
  // bytes} is appended by hand.
  model::DocumentParts parts;
  parts.mesh = testing::grid_mesh(4, 4);
  auto doc = model::Document::assemble(std::move(parts));
  REQUIRE(doc);
  ops::History h(std::move(*doc));
  auto image = format::encode_document(h);
  REQUIRE(image);
  auto sections = sections_of(*image);
  using testing::composite_tag;
  using testing::list_pointer;
  using testing::struct_pointer;
  std::vector<std::uint64_t> words{struct_pointer(0, 0, 1), list_pointer(0, 7, 3), composite_tag(1, 2, 1), 3, 0,
                                   list_pointer(0, 2, 12), 0, 0};
  const auto message = testing::capnp_message(words);
  section(sections, kSegmentations) = raw_section(kSegmentations, message);
  refused(testing::crafted_file(sections), "segmentation 0 covers 3 vertices, the mesh has 16");
}

TEST_CASE("FMT-7: the budget admits every honest file: 16 list elements a byte and 65,536 more") {
  format::DecodeBudget budget(1000);
  CHECK(budget.take(65536 + 16 * 1000, "changes"));
  CHECK_FALSE(budget.take(1, "changes"));
}

TEST_CASE("FMT-14: text is written whole: a NUL byte inside a label name survives the file") {
  model::DocumentParts parts;
  parts.mesh = testing::grid_mesh(4, 4);
  model::Label label;
  label.id = model::LabelId{1};
  label.name = std::string("ta\0ble", 6);
  label.color = {1, 2, 3};
  parts.labels.push_back(label);
  parts.metadata[std::string("k\0ey", 4)] = std::string("va\0lue", 6);
  auto doc = model::Document::assemble(std::move(parts));
  REQUIRE(doc);
  ops::History h(std::move(*doc));
  auto image = format::encode_document(h);
  REQUIRE(image);
  auto back = format::decode_document(*image);
  REQUIRE_MESSAGE(back, back.error().what());
  CHECK(back->current().content_hash() == h.current().content_hash());
  CHECK(back->current().label(model::LabelId{1})->name == std::string("ta\0ble", 6));
}
