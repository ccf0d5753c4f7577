// Label tables (spec/interop.md, IO-30 …): the ScanNet label maps v1 and v2, and plain lists.
#include <doctest/doctest.h>

#include "format/label_table.hpp"
#include "tests/support/result_text.hpp"
#include "tests/support/shared_data.hpp"

using namespace sm;

namespace {
const char* kV2 =
    "id\traw_category\tcategory\tcount\tnyu40id\teigen13id\n"
    "1\twall\twall\t8277\t1\t12\n"
    "22\tbooks\tbook\t1678\t23\t2\n"
    "22\tbook\tbook\t1000\t23\t2\n"
    "203\tstorage\tstorage\t8\t\t\n";
const char* kV1 =
    "id\tcategory\tcount\tnyuId\tnyu40id\r\n"
    "1\twall\t7274\t21\t1\r\n"
    "2\tchair\t5419\t5\t5\r\n";
}  // namespace

TEST_CASE("IO-30: a v2 label map is told from its header and keyed by raw_category") {
  auto t = format::parse_label_table(kV2, "v2.tsv");
  REQUIRE_MESSAGE(t, testing::error_text(t));
  CHECK(t->kind() == format::LabelTableKind::scannet_v2);
  REQUIRE(t->rows().size() == 4);
  const auto* books = t->find("books");
  REQUIRE(books);
  CHECK(books->scannet_id == 22);
  CHECK(books->nyu40_id == 23);
  CHECK(t->find("book")->scannet_id == 22);  // ids are shared between rows of one category
  CHECK_FALSE(t->find("storage")->nyu40_id.has_value());
  CHECK(t->find("Books") == nullptr);  // exact comparison
}

TEST_CASE("IO-30: a v1 label map (CR LF lines) is keyed by category") {
  auto t = format::parse_label_table(kV1, "v1.tsv");
  REQUIRE_MESSAGE(t, testing::error_text(t));
  CHECK(t->kind() == format::LabelTableKind::scannet_v1);
  REQUIRE(t->find("chair"));
  CHECK(t->find("chair")->scannet_id == 2);
  CHECK(t->find("chair")->nyu40_id == 5);  // nyu40id, not nyuId
  CHECK(t->find("wall")->line == 2);
}

TEST_CASE("IO-31: a plain list numbers its names from 1 and has no NYU40 classes") {
  auto t = format::parse_label_table("wall\n\nchair \nmy lamp\n", "list.txt");
  REQUIRE_MESSAGE(t, testing::error_text(t));
  CHECK(t->kind() == format::LabelTableKind::plain_list);
  REQUIRE(t->rows().size() == 3);
  CHECK(t->find("chair")->scannet_id == 2);
  CHECK(t->find("my lamp")->scannet_id == 3);
  CHECK(t->find("my lamp")->line == 4);
  CHECK_FALSE(t->find("wall")->nyu40_id.has_value());
}

TEST_CASE("IO-32: a malformed row is an error naming the file and the line") {
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases{
      {"id\traw_category\tcategory\tcount\tnyu40id\n1\twall\twall\t1\t1\nx\tchair\tchair\t1\t5\n", "line 3"},
      {"id\traw_category\tcategory\tcount\tnyu40id\n1\twall\twall\t1\t41\n", "line 2"},
      {"id\traw_category\tcategory\tcount\tnyu40id\n1\twall\n", "line 2"},
      {"id\traw_category\tcategory\tcount\tnyu40id\n1\twall\twall\t1\t1\n2\twall\twall\t1\t1\n", "line 3"},
      {"id\traw_category\tcategory\tcount\tnyu40id\n-4\twall\twall\t1\t1\n", "line 2"},
      {"id\tname\tcolour\n1\twall\tred\n", "line 1"},
      {"wall\nchair\tx\n", "line 2"},
      {"chair\nchair\n", "line 2"},
  };
  for (const auto& c : cases) {
    auto t = format::parse_label_table(c.text, "bad.tsv");
    REQUIRE_FALSE_MESSAGE(t, c.text);
    CHECK(t.error().code == ErrorCode::corrupt_data);
    CHECK_MESSAGE(t.error().what().find("bad.tsv: " + c.expected) != std::string::npos, t.error().what());
  }
  CHECK_FALSE(format::parse_label_table("\n\n", "empty.tsv"));
}

TEST_CASE("IO-30: the real ScanNet label maps read (skipped without ../shared/data)") {
  const auto dir = testing::shared_data_dir() / "scannet";
  const auto v1 = dir / "scene0000_00" / "scannet-labels.combined.tsv";
  const auto v2 = dir / "meta" / "scannetv2-labels.combined.tsv";
  if (!std::filesystem::exists(v1) || !std::filesystem::exists(v2)) {
    MESSAGE("skipped: the real ScanNet label maps are absent");
    return;
  }
  auto t1 = format::read_label_table(v1);
  REQUIRE_MESSAGE(t1, testing::error_text(t1));
  CHECK(t1->kind() == format::LabelTableKind::scannet_v1);
  CHECK(t1->rows().size() == 1163);
  auto t2 = format::read_label_table(v2);
  REQUIRE_MESSAGE(t2, testing::error_text(t2));
  CHECK(t2->kind() == format::LabelTableKind::scannet_v2);
  CHECK(t2->rows().size() == 607);
  REQUIRE(t2->find("kitchen cabinets"));
  CHECK(t2->find("kitchen cabinets")->nyu40_id == 3);
}
