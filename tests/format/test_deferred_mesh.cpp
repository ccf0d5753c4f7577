// FMT-81: a document opened for an edit that needs no geometry leaves its mesh undecoded; the
// summary recorded with the current state stands for it, and is checked when it is decoded.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>

#include "format/document_file.hpp"
#include "tests/support/crafted_documents.hpp"
#include "tests/support/random_edits.hpp"
#include "tests/support/result_text.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;

namespace {

std::shared_ptr<const format::FileImage> image_of(std::span<const std::byte> bytes) {
  return std::make_shared<const format::FileImage>(bytes.begin(), bytes.end());
}

bool same_positions(const model::Mesh& a, const model::Mesh& b) {
  return std::ranges::equal(a.positions(), b.positions(), [](const model::Vec3f& x, const model::Vec3f& y) { return x == y; });
}

}  // namespace

TEST_CASE("FMT-81: an edit of a document opened without geometry neither decodes the mesh nor hashes it, and saves it whole") {
  testing::TempDir dir;
  const auto path = dir.path() / "doc.smk";
  auto original = testing::segmented_grid(24, 24, 4, 2, 2, 5);
  REQUIRE(format::save_document(path, original).ok());

  auto read = format::read_document(path, {.defer_mesh = true});
  REQUIRE_MESSAGE(read, testing::error_text(read));
  const model::Mesh& mesh = read->history.current().mesh();
  CHECK_FALSE(mesh.is_loaded());
  CHECK(mesh.summary() == original.current().mesh().summary());
  CHECK(read->history.current().content_hash() == original.current().content_hash());

  REQUIRE(read->history.edit(testing::meta("label"), [](ops::ChangeBuilder& b) { return b.set_metadata("room", "kitchen"); }));
  REQUIRE(format::save_document(path, read->history, {}, &read->stored).ok());
  CHECK_FALSE(mesh.is_loaded());  // saved from its stored bytes

  // Read back in full: the mesh decodes, matches its summary, and the edit is there.
  auto back = format::load_document(path);
  REQUIRE_MESSAGE(back, testing::error_text(back));
  CHECK(back->current().content_hash() == read->history.current().content_hash());
  CHECK(back->current().metadata().at("room") == "kitchen");
  CHECK(same_positions(back->current().mesh(), original.current().mesh()));

  // The deferred mesh decodes on first use, to the same arrays.
  REQUIRE(mesh.load().ok());
  CHECK(mesh.is_loaded());
  CHECK(same_positions(mesh, original.current().mesh()));
}

TEST_CASE("FMT-81: a mesh section that differs from the summary recorded with the current state is corrupt data, deferred or not") {
  // Two meshes with the same counts, so only the summary's hash tells them apart.
  auto a = format::encode_document(ops::History(model::Document(testing::grid_mesh(3, 5))));
  auto b = format::encode_document(ops::History(model::Document(testing::grid_mesh(5, 3))));
  REQUIRE(a);
  REQUIRE(b);
  auto sections = testing::stored_sections(*a);
  const auto other = testing::stored_sections(*b);
  for (auto& s : sections)
    if (s.kind == static_cast<std::uint32_t>(format::SectionKind::mesh))
      for (const auto& t : other)
        if (t.kind == s.kind) s = t;
  const auto file = testing::crafted_file(sections);

  auto eager = format::decode_document(file);
  REQUIRE_FALSE(eager);
  CHECK(eager.error().code == ErrorCode::corrupt_data);
  CHECK(testing::error_text(eager).find("summary") != std::string::npos);

  auto deferred = format::decode_document(image_of(file), {.defer_mesh = true});
  REQUIRE_MESSAGE(deferred, testing::error_text(deferred));  // opens: its labels could be edited
  const model::Mesh& mesh = deferred->history.current().mesh();
  auto loaded = mesh.load();
  REQUIRE_FALSE(loaded.ok());
  CHECK(loaded.error().code == ErrorCode::corrupt_data);
  CHECK_THROWS_AS((void)mesh.positions(), model::MeshLoadError);
}

TEST_CASE("FMT-81: a file written before the summary opens with its mesh decoded") {
  const char* src = std::getenv("SM_SOURCE_DIR");
  const auto golden = std::filesystem::path(src ? src : ".") / "tests/format/golden/v1.smk";
  auto read = format::read_document(golden, {.defer_mesh = true});
  REQUIRE_MESSAGE(read, testing::error_text(read));
  CHECK(read->history.current().mesh().is_loaded());
}
