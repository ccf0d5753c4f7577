// Jumping through history (spec/history.md HIST-8): the points undo and redo reach, which change
// rows lead to them, and go_to as repeated undo / redo that loses nothing.
#include <random>

#include "tests/ops/fixture.hpp"

using namespace sm;
using namespace sm::ops;

namespace {
Status note(History& h, const std::string& text, const char* gesture = "") {
  auto done = h.edit(testing::meta(text.c_str(), gesture), [&](ChangeBuilder& b) -> Status {
    return b.set_region_note(b.document().region_ids_sorted()[0], text);
  });
  if (!done) return done.error();
  return {};
}
std::string first_note(const History& h) {
  return h.current().region(h.current().region_ids_sorted()[0])->annotation.note;
}
// Every row with a point leads to the document as it was right after that row.
void check_rows_lead_to_their_documents(History h) {
  const auto points = h.change_points();
  REQUIRE(points.size() == h.changes().size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i]) continue;
    CAPTURE(i);
    const auto expected = h.state_at(i + 1);
    REQUIRE(expected);
    History copy = h;
    REQUIRE(copy.go_to(*points[i], testing::meta("")));
    CHECK(copy.current_point() == *points[i]);
    CHECK(copy.current().content_hash() == expected->content_hash());
  }
}
}  // namespace

TEST_CASE("HIST-8: go_to walks back to any point and forward again, each step an undo or redo change") {
  auto h = testing::ops_fixture();
  const auto start = h.current_point();
  for (const char* text : {"a", "b", "c"}) REQUIRE(note(h, text));
  const std::size_t version = h.version();
  CHECK(h.point_count() == start + 4);
  auto back = h.go_to(start + 1, testing::meta(""));
  REQUIRE(back);
  CHECK(*back == 2);
  CHECK(first_note(h) == "a");
  CHECK(h.version() == version + 2);  // two undo changes appended, nothing removed
  CHECK(h.changes()[version].title == "Undo c");
  CHECK(h.changes()[version + 1].title == "Undo b");
  CHECK(h.point_count() == start + 4);
  auto forward = h.go_to(start + 3, testing::meta(""));
  REQUIRE(forward);
  CHECK(*forward == 2);
  CHECK(first_note(h) == "c");
  CHECK(h.changes().back().title == "c");
  auto home = h.go_to(0, testing::meta(""));
  REQUIRE(home);
  CHECK(h.current().content_hash() == h.base().content_hash());
  CHECK(h.replay()->content_hash() == h.current().content_hash());
  auto nothing = h.go_to(0, testing::meta(""));
  REQUIRE(nothing);
  CHECK(*nothing == 0);
}

TEST_CASE("HIST-8: go_to beyond the last point is out_of_range and changes nothing") {
  auto h = testing::ops_fixture();
  REQUIRE(note(h, "a"));
  const std::size_t version = h.version();
  auto r = h.go_to(h.point_count(), testing::meta(""));
  REQUIRE_FALSE(r);
  CHECK(r.error().code == ErrorCode::out_of_range);
  CHECK(h.version() == version);
}

TEST_CASE("HIST-8: the recorder hears every appended change and its failure stops the jump") {
  auto h = testing::ops_fixture();
  for (const char* text : {"a", "b", "c"}) REQUIRE(note(h, text));
  std::vector<std::string> heard;
  auto r = h.go_to(h.current_point() - 3, testing::meta(""), [&](const Change& c) -> Status {
    heard.push_back(c.title);
    if (heard.size() == 2) return Error(ErrorCode::io, "journal full");
    return {};
  });
  REQUIRE_FALSE(r);
  CHECK(r.error().what().find("journal full") != std::string::npos);
  CHECK(heard == std::vector<std::string>{"Undo c", "Undo b"});
  CHECK(first_note(h) == "a");  // stopped after the second step
}

TEST_CASE("HIST-8: rows lead to their points, undo rows included, and rows left behind to none") {
  auto h = testing::ops_fixture();
  const std::size_t first = h.version();
  REQUIRE(note(h, "a"));
  REQUIRE(note(h, "b"));
  REQUIRE(h.undo(testing::meta("")));  // Undo b
  REQUIRE(note(h, "c"));               // b is left behind: redo no longer reaches it
  REQUIRE(note(h, "s1", "stroke"));
  REQUIRE(note(h, "s2", "stroke"));
  const auto points = h.change_points();
  const std::size_t u = h.current_point();
  CHECK(points[first] == u - 2);      // a
  CHECK_FALSE(points[first + 1]);     // b
  CHECK(points[first + 2] == u - 2);  // Undo b: back to a
  CHECK(points[first + 3] == u - 1);  // c
  CHECK_FALSE(points[first + 4]);     // s1: inside the stroke's one step
  CHECK(points[first + 5] == u);      // s2
  check_rows_lead_to_their_documents(h);
}

TEST_CASE("HIST-8: after random edits, undos, redos and jumps every row with a point leads to its document") {
  std::mt19937 rng(8);
  for (int trial = 0; trial < 6; ++trial) {
    auto h = testing::ops_fixture();
    // Never below the fixture's own changes: notes need its regions.
    const std::size_t floor = h.current_point();
    for (int step = 0; step < 24; ++step) {
      const int what = std::uniform_int_distribution<int>(0, 9)(rng);
      if (what < 4) {
        REQUIRE(note(h, "n" + std::to_string(step), what == 0 ? "g" : ""));
      } else if (what < 6 && h.current_point() > floor) {
        REQUIRE(h.undo(testing::meta("")));
      } else if (what < 8 && h.can_redo()) {
        REQUIRE(h.redo(testing::meta("")));
      } else {
        const auto p = std::uniform_int_distribution<std::size_t>(floor, h.point_count() - 1)(rng);
        REQUIRE(h.go_to(p, testing::meta("")));
        CHECK(h.current_point() == p);
      }
    }
    CAPTURE(trial);
    CHECK(h.replay()->content_hash() == h.current().content_hash());
    check_rows_lead_to_their_documents(h);
  }
}
