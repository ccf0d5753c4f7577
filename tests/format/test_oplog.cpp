// The text op log (spec/oplog.md): round trips over every op kind, exact numbers, and strict,
// located errors for malformed lines.
#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>

#include "format/document_file.hpp"
#include "format/oplog.hpp"
#include "tests/support/random_edits.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;
using namespace sm::ops;

namespace {

// A history over segmented_grid with `count` random changes, some undone and redone.
History random_history(std::size_t count, std::uint64_t seed) {
  History h = testing::segmented_grid(16, 16, 4, 2, 2, seed);
  testing::RandomEditor editor(seed + 1, 16, 16);
  std::mt19937_64 rng(seed + 2);
  while (h.version() < count) {
    const int dice = static_cast<int>(rng() % 10);
    if (dice == 0 && h.can_undo()) {
      REQUIRE(h.undo(testing::meta("Undo")));
    } else if (dice == 1 && h.can_redo()) {
      REQUIRE(h.redo(testing::meta("Redo")));
    } else {
      auto done = h.edit(testing::meta("random", dice == 2 ? "stroke" : ""), [&](ChangeBuilder& b) -> Status {
        editor.edit(b);
        return Status{};
      });
      REQUIRE(done);
    }
  }
  return h;
}

std::string write(std::span<const Change> changes) {
  std::ostringstream out;
  format::write_oplog(out, changes);
  return out.str();
}

Result<std::vector<Change>> read(const std::string& text) {
  std::istringstream in(text);
  return format::read_oplog(in);
}

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE_MESSAGE(at != std::string::npos, "test line lacks " << from);
  return text.replace(at, from.size(), to);
}

// The change line of spec/oplog.md §4.
const std::string kSpecLine =
    R"({"id": "5f0c6a52-8d3e-4b7a-9c1d-2e4f6a8b0c1d", "parent": "00000000-0000-0000-0000-000000000000", )"
    R"("author": "ana", "time_ms": 1700000000000, "title": "Label the chair", "gesture": "", "undoes": [], )"
    R"("ops": [{"op": "CreateLabel", "label": {"id": "00000000000000a1", "name": "chair", "color": [200, 40, 40], )"
    R"("nyu40_id": 5, "scannet_id": 2}}, {"op": "SetRegionLabel", "region": "0000000000000b07", )"
    R"("before": "0000000000000000", "after": "00000000000000a1"}]})";

// A change with every structured value the malformed-input cases mutate.
const std::string kRichLine =
    R"({"id": "5f0c6a52-8d3e-4b7a-9c1d-2e4f6a8b0c1d", "parent": "00000000-0000-0000-0000-000000000000", )"
    R"("author": "ana", "time_ms": 5, "title": "t", "gesture": "", "undoes": [], "ops": [)"
    R"({"op": "ReplaceSegmentation", "before": {"supervertex_of_vertex": null, "region_of_supervertex": [], "regions": []}, )"
    R"("after": {"supervertex_of_vertex": [0, 0, 1, 1, 2, 2], "region_of_supervertex": ["0000000000000b07", "0000000000000b07", "0000000000000b08"], )"
    R"("regions": [{"id": "0000000000000b07", "label": "0000000000000000", "note": ""}, {"id": "0000000000000b08", "label": "0000000000000000", "note": ""}]}}, )"
    R"({"op": "PaintMask", "frame": "00000000000000f1", "edits": [{"tile": 3, "before": "0000000000000000", "after": DENSE}]}, )"
    R"({"op": "AssignSupervertices", "supervertices": [1, 2], "from": ["0000000000000b07", "0000000000000b08"], "to": ["0000000000000b08", "0000000000000b07"]}, )"
    R"({"op": "SetMask", "frame": "00000000000000f1", "before": null, "after": {"width": 64, "height": 48, "tiles": ["0000000000000b07", "0000000000000b07", "0000000000000000", "0000000000000000"]}}]})";

std::string dense_tile(std::size_t entries) {
  std::string s = "[";
  for (std::size_t i = 0; i < entries; ++i) s += i == 0 ? "\"0000000000000b08\"" : ", \"0000000000000000\"";
  return s + "]";
}

std::string rich_line(std::size_t dense_entries = 1024) { return replace_once(kRichLine, "DENSE", dense_tile(dense_entries)); }

// `bad` as line 4 of a log (after a comment, a blank line and a good change) fails with an
// error naming the line and containing `fragment`.
void check_bad_line(const std::string& bad, const std::string& fragment) {
  CAPTURE(fragment);
  const std::string log = "# a log\n\n" + rich_line() + "\n" + bad + "\n" + kSpecLine + "\n";
  auto result = read(log);
  REQUIRE_FALSE(result.has_value());
  const std::string what = result.error().what();
  CAPTURE(what);
  CHECK(result.error().code == ErrorCode::corrupt_data);
  CHECK(what.starts_with("line 4: "));
  CHECK(what.find(fragment) != std::string::npos);
  // change_from_json alone reports the same, without the line.
  auto alone = format::change_from_json(bad);
  REQUIRE_FALSE(alone.has_value());
  CHECK(alone.error().what().find(fragment) != std::string::npos);
}

Change frame_change(const model::Frame& f) {
  Change c;
  c.id = model::Uuid::from_random_bits(1, 2);
  c.ops.push_back(AddFrame{7, f});
  return c;
}

}  // namespace

TEST_CASE("OPLOG-6: 2,000 random changes covering every op kind read back equal, and their replay reaches the same content hash") {
  const History h = random_history(2000, 41);
  std::set<std::string_view> kinds;
  std::size_t undos = 0;
  for (const auto& c : h.changes()) {
    for (const auto& op : c.ops) kinds.insert(op_name(op));
    undos += c.undoes.empty() ? 0 : 1;
  }
  CHECK(kinds.size() == std::variant_size_v<Op>);
  CHECK(undos > 50);

  const std::string text = write(h.changes());
  CHECK(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) == h.changes().size());
  auto back = read(text);
  REQUIRE_MESSAGE(back.has_value(), back.error().what());
  REQUIRE(back->size() == h.changes().size());
  std::size_t mismatches = 0, first_mismatch = 0;
  for (std::size_t i = 0; i < back->size(); ++i)
    if (!((*back)[i] == h.changes()[i]) && mismatches++ == 0) first_mismatch = i;
  CHECK_MESSAGE(mismatches == 0, "first mismatch at change " << first_mismatch);

  // The text is canonical: writing what was read gives the same bytes.
  CHECK(write(*back) == text);

  auto replayed = History::replayed(h.base(), std::move(*back));
  REQUIRE_MESSAGE(replayed.has_value(), replayed.error().what());
  CHECK(replayed->current().content_hash() == h.current().content_hash());
}

TEST_CASE("OPLOG-3: doubles, 64-bit times and 32-bit positions round-trip bit-exactly, non-finite doubles as strings") {
  std::mt19937_64 rng(7);
  std::vector<double> values{0.0, -0.0, 0.1, 1.0 / 3.0, 1e-310, std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
                             std::numeric_limits<double>::epsilon(), 9007199254740993.0, 577.87};
  while (values.size() < 2000) {
    const double d = std::bit_cast<double>(rng());
    if (std::isfinite(d)) values.push_back(d);
  }
  for (std::size_t start = 0; start < values.size(); start += 21) {
    model::Frame f = testing::test_frame();
    f.id = model::FrameId{0xFFFFFFFFFFFFFFFFull};
    auto at = [&](std::size_t k) { return values[(start + k) % values.size()]; };
    f.intrinsics = {at(0), at(1), at(2), at(3), 0xFFFFFFFFu, 1};
    for (int i = 0; i < 16; ++i) f.camera_to_world(i / 4, i % 4) = at(4 + static_cast<std::size_t>(i));
    f.timestamp = at(20);
    Change c = frame_change(f);
    c.time_ms = start % 2 ? std::numeric_limits<std::int64_t>::min() : std::numeric_limits<std::int64_t>::max();
    const std::string line = format::change_to_json(c);
    auto back = format::change_from_json(line);
    REQUIRE_MESSAGE(back.has_value(), back.error().what());
    REQUIRE(*back == c);
    const auto& g = std::get<AddFrame>(back->ops[0]).frame;
    for (int i = 0; i < 16; ++i)  // == cannot tell 0.0 from -0.0
      CHECK(std::bit_cast<std::uint64_t>(g.camera_to_world(i / 4, i % 4)) ==
            std::bit_cast<std::uint64_t>(f.camera_to_world(i / 4, i % 4)));
  }

  model::Frame f = testing::test_frame();
  f.timestamp = std::numeric_limits<double>::quiet_NaN();
  f.camera_to_world(0, 3) = std::numeric_limits<double>::infinity();
  f.camera_to_world(1, 3) = -std::numeric_limits<double>::infinity();
  const std::string line = format::change_to_json(frame_change(f));
  CHECK(line.find("\"NaN\"") != std::string::npos);
  CHECK(line.find("\"-Infinity\"") != std::string::npos);
  auto back = format::change_from_json(line);
  REQUIRE_MESSAGE(back.has_value(), back.error().what());
  const auto& g = std::get<AddFrame>(back->ops[0]).frame;
  CHECK(std::isnan(g.timestamp));
  CHECK(g.camera_to_world(0, 3) == std::numeric_limits<double>::infinity());
  CHECK(g.camera_to_world(1, 3) == -std::numeric_limits<double>::infinity());
}

TEST_CASE("OPLOG-1: a change is one line, whatever its strings hold, and invalid UTF-8 is written as U+FFFD, never thrown") {
  Change c;
  c.id = model::Uuid::from_random_bits(3, 4);
  c.title = "line\nbreak \"quoted\" \t tab \x01 and \xC3\xA9";
  c.ops.push_back(SetMetadata{"k", std::nullopt, std::string("nul\0inside", 10)});
  const std::string line = format::change_to_json(c);
  CHECK(line.find('\n') == std::string::npos);
  auto back = format::change_from_json(line);
  REQUIRE_MESSAGE(back.has_value(), back.error().what());
  CHECK(*back == c);

  c.author = "bad \xFF byte";
  const std::string lossy = format::change_to_json(c);
  auto read_lossy = format::change_from_json(lossy);
  REQUIRE_MESSAGE(read_lossy.has_value(), read_lossy.error().what());
  CHECK(read_lossy->author == "bad \xEF\xBF\xBD byte");
}

TEST_CASE("OPLOG-2: the hand-written change line of spec/oplog.md parses into the change it describes") {
  auto c = format::change_from_json(kSpecLine);
  REQUIRE_MESSAGE(c.has_value(), c.error().what());
  CHECK(c->id.to_string() == "5f0c6a52-8d3e-4b7a-9c1d-2e4f6a8b0c1d");
  CHECK(c->parent.is_nil());
  CHECK(c->author == "ana");
  CHECK(c->time_ms == 1700000000000);
  CHECK(c->title == "Label the chair");
  CHECK(c->undoes.empty());
  REQUIRE(c->ops.size() == 2);
  const auto& label = std::get<CreateLabel>(c->ops[0]).label;
  CHECK(label.id == model::LabelId{0xa1});
  CHECK(label.name == "chair");
  CHECK(label.color == model::Rgb8{200, 40, 40});
  CHECK(label.nyu40_id == 5);
  CHECK(label.scannet_id == 2);
  const auto& set = std::get<SetRegionLabel>(c->ops[1]);
  CHECK(set.region == model::RegionId{0xb07});
  CHECK(set.before == model::LabelId::none);
  CHECK(set.after == model::LabelId{0xa1});
}

TEST_CASE("OPLOG-4: every example in spec/oplog.md parses, and the op examples cover every op kind") {
  const char* root = std::getenv("SM_SOURCE_DIR");
  REQUIRE(root != nullptr);
  std::ifstream spec(std::string(root) + "/spec/oplog.md");
  REQUIRE(spec.good());
  const std::string envelope =
      R"({"id": "5f0c6a52-8d3e-4b7a-9c1d-2e4f6a8b0c1d", "parent": "00000000-0000-0000-0000-000000000000", )"
      R"("author": "", "time_ms": 0, "title": "", "gesture": "", "undoes": [], "ops": [)";
  std::set<std::string_view> kinds;
  std::size_t changes = 0;
  bool in_block = false;
  std::string line;
  while (std::getline(spec, line)) {
    if (line.starts_with("```")) {
      in_block = !in_block;
      continue;
    }
    if (!in_block) continue;
    CAPTURE(line);
    if (line.starts_with("{\"op\": ")) {
      auto c = format::change_from_json(envelope + line + "]}");
      REQUIRE_MESSAGE(c.has_value(), c.error().what());
      kinds.insert(op_name(c->ops.at(0)));
    } else if (line.starts_with("{\"id\": ")) {
      auto c = format::change_from_json(line);
      REQUIRE_MESSAGE(c.has_value(), c.error().what());
      ++changes;
    }
  }
  CHECK(kinds.size() == std::variant_size_v<Op>);
  CHECK(changes >= 1);
}

TEST_CASE("OPLOG-5: a line that is not JSON is an error naming its line") {
  check_bad_line(R"({"id": "5f0c6a52-8d3e-4b7a-9c1d-2e4f6a8b0c1d", )", "invalid JSON");
  check_bad_line("not json at all", "invalid JSON");
  check_bad_line(kSpecLine + " trailing", "invalid JSON");
  check_bad_line("[1, 2, 3]", "expected an object, got an array");
  check_bad_line(R"({"time_ms": 1e999})", "invalid JSON");
}

TEST_CASE("OPLOG-5: a wrongly typed or out-of-range field is an error naming the field path") {
  check_bad_line(replace_once(kSpecLine, R"("time_ms": 1700000000000)", R"("time_ms": "soon")"),
                 "time_ms: expected a 64-bit integer, got string \"soon\"");
  check_bad_line(replace_once(kSpecLine, R"("time_ms": 1700000000000)", R"("time_ms": 1.5)"), "time_ms: expected a 64-bit integer");
  check_bad_line(replace_once(kSpecLine, R"("time_ms": 1700000000000)", R"("time_ms": 9223372036854775808)"),
                 "time_ms: expected a 64-bit integer");
  check_bad_line(replace_once(kSpecLine, R"("color": [200, 40, 40])", R"("color": [200, 256, 40])"),
                 "ops[0].label.color[1]: expected an integer 0 … 255, got 256");
  check_bad_line(replace_once(kSpecLine, R"("color": [200, 40, 40])", R"("color": [200, 40])"),
                 "ops[0].label.color: expected [r, g, b], got 2 entries");
  check_bad_line(replace_once(kSpecLine, R"("title": "Label the chair")", R"("title": null)"), "title: expected a string, got null");
  check_bad_line(replace_once(kSpecLine, R"("undoes": [])", R"("undoes": {})"), "undoes: expected an array, got an object");
  check_bad_line(replace_once(rich_line(), R"("tile": 3)", R"("tile": -3)"), "ops[1].edits[0].tile: expected an unsigned 32-bit integer, got -3");
  check_bad_line(replace_once(rich_line(), R"("to": ["0000000000000b08", "0000000000000b07"])", R"("to": ["0000000000000b08", 12])"),
                 "ops[2].to[1]: expected an id of 16 hex digits, got 12");
  check_bad_line(replace_once(kSpecLine, R"("region": "0000000000000b07")", R"("region": "b07")"),
                 "ops[1].region: expected an id of 16 hex digits");
  check_bad_line(replace_once(kSpecLine, R"("region": "0000000000000b07")", R"("region": "000000000000-b07")"),
                 "ops[1].region: expected an id of 16 hex digits");
}

TEST_CASE("OPLOG-5: a missing, unknown or duplicate field is an error naming it") {
  check_bad_line(replace_once(kSpecLine, R"("gesture": "", )", ""), "gesture: missing field");
  check_bad_line(replace_once(kSpecLine, R"("nyu40_id": 5, )", ""), "ops[0].label.nyu40_id: missing field");
  check_bad_line(replace_once(kSpecLine, R"("gesture": "")", R"("gesture": "", "tittle": "x")"), "tittle: unknown field");
  check_bad_line(replace_once(kSpecLine, R"("name": "chair")", R"("name": "chair", "name": "table")"),
                 "ops[0].label: duplicate field \"name\"");
}

TEST_CASE("OPLOG-5: an unknown op kind or a malformed UUID is an error naming the field") {
  check_bad_line(replace_once(kSpecLine, R"("op": "SetRegionLabel")", R"("op": "FlipRegion")"),
                 "ops[1].op: unknown op kind string \"FlipRegion\"");
  check_bad_line(replace_once(kSpecLine, R"("op": "SetRegionLabel")", R"("op": "setRegionLabel")"), "ops[1].op: unknown op kind");
  check_bad_line(replace_once(kSpecLine, "\"parent\": \"00000000-0000-0000-0000-000000000000\"",
                              "\"parent\": \"00000000-0000-0000-0000-00000000000g\""),
                 "parent: expected a UUID");
  // A dash where a hex digit belongs.
  check_bad_line(replace_once(kSpecLine, "\"parent\": \"00000000-0000-0000-0000-000000000000\"",
                              "\"parent\": \"00000000-0000-0000-0000-00000000000-\""),
                 "parent: expected a UUID");
  check_bad_line(replace_once(kSpecLine, R"("undoes": [])", R"("undoes": ["5f0c6a52"])"), "undoes[0]: expected a UUID");
}

TEST_CASE("OPLOG-5: a wrong array length, a dense tile of 1023 pixels or a mask with the wrong tile count is an error naming the field") {
  REQUIRE(format::change_from_json(rich_line()).has_value());
  check_bad_line(rich_line(1023), "ops[1].edits[0].after: a dense tile has 1024 pixels, got 1023");
  check_bad_line(rich_line(1025), "ops[1].edits[0].after: a dense tile has 1024 pixels, got 1025");
  check_bad_line(replace_once(rich_line(), R"("region_of_supervertex": ["0000000000000b07", "0000000000000b07", "0000000000000b08"])",
                              R"("region_of_supervertex": ["0000000000000b07", "0000000000000b07"])"),
                 "ops[0].after.region_of_supervertex: has 2 entries, the segmentation has 3 supervertices");
  check_bad_line(replace_once(rich_line(), R"("region_of_supervertex": [])", R"("region_of_supervertex": ["0000000000000b07"])"),
                 "ops[0].before.region_of_supervertex: has 1 entries, the segmentation has 0 supervertices");
  check_bad_line(replace_once(rich_line(), R"("supervertices": [1, 2])", R"("supervertices": [1, 2, 3])"),
                 "ops[2].from: has 2 entries, supervertices has 3");
  check_bad_line(replace_once(rich_line(), R"("width": 64, "height": 48)", R"("width": 4294967295, "height": 4294967295)"),
                 "ops[3].after.tiles: a 4294967295×4294967295 mask has 18014398509481984 tiles, got 4");
  check_bad_line(replace_once(rich_line(), R"("width": 64, "height": 48)", R"("width": 64, "height": 65)"),
                 "ops[3].after.tiles: a 64×65 mask has 6 tiles, got 4");
}

TEST_CASE("OPLOG-5: a segmentation that Segmentation::create rejects is an error naming the field") {
  check_bad_line(replace_once(rich_line(), "[0, 0, 1, 1, 2, 2]", "[0, 0, 2, 2, 3, 3]"),
                 "ops[0].after.supervertex_of_vertex: supervertex 1 has no vertex");
  check_bad_line(replace_once(rich_line(), "[0, 0, 1, 1, 2, 2]", "[0, 0, 1, 1, 2, 9]"),
                 "ops[0].after.supervertex_of_vertex: supervertex index 9 exceeds the vertex count 6");
  check_bad_line(replace_once(rich_line(), "[0, 0, 1, 1, 2, 2]", "[0, 0, 1, 1, 2, -2]"),
                 "ops[0].after.supervertex_of_vertex[5]: expected an unsigned 32-bit integer, got -2");
}

TEST_CASE("OPLOG-7: deep nesting, truncated lines and flipped bytes give errors, never a crash or an exception") {
  std::string deep = R"({"id": )";
  for (int i = 0; i < 100000; ++i) deep += '[';
  check_bad_line(deep, "id[0][0][0][0][0][0][0][0][0][0][0][0][0][0]: nesting deeper than 16 levels");

  // Every kind of record, truncated and mutated at random places.
  const History h = random_history(120, 5);
  std::vector<std::string> lines;
  for (const auto& c : h.changes()) lines.push_back(format::change_to_json(c));
  lines.push_back(rich_line());
  std::mt19937_64 rng(9);
  const std::string noise = "{}[]\",:0-9.eE+ \u00ff\x01nulltruefalse\"";
  std::size_t parsed = 0, refused = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string line = lines[rng() % lines.size()];
    if (trial % 3 == 0) {
      line.resize(rng() % line.size());
    } else {
      for (int k = 0, n = 1 + static_cast<int>(rng() % 4); k < n; ++k) line[rng() % line.size()] = noise[rng() % noise.size()];
    }
    auto c = format::change_from_json(line);
    (c.has_value() ? parsed : refused) += 1;
    if (!c.has_value()) CHECK(c.error().code == ErrorCode::corrupt_data);
  }
  CHECK(refused > 1000);
  MESSAGE(parsed << " mutated lines still parsed, " << refused << " refused");
}

TEST_CASE("OPLOG-1: blank lines and # comments are skipped, and an empty log is no changes") {
  auto none = read("");
  REQUIRE(none.has_value());
  CHECK(none->empty());
  auto two = read("# header\n\n   \n" + kSpecLine + "\r\n  # indented comment\n" + rich_line() + "\n");
  REQUIRE_MESSAGE(two.has_value(), two.error().what());
  CHECK(two->size() == 2);
  auto last = read(kSpecLine);  // no final newline
  REQUIRE(last.has_value());
  CHECK(last->size() == 1);
}

TEST_CASE("HIST-40: a merge change's resolutions round-trip through the op log and the file, and a bad choice is refused") {
  ops::Change c;
  c.id = ops::UuidGenerator(5).next();
  c.author = "lead";
  c.title = "Merge bob";
  c.resolutions = {{"0123456789abcdef", "region", "region 00ff", "theirs", false, "alice", 17},
                   {"fedcba9876543210", "supervertex", "3 supervertices", "annotator 2", true, "bob", 18}};
  auto back = format::change_from_json(format::change_to_json(c));
  REQUIRE(back);
  CHECK(back->resolutions == c.resolutions);
  auto line = format::change_to_json(c);
  const auto at = line.find("\"theirs\"");
  REQUIRE(at != std::string::npos);
  line.replace(at, 8, "\"mine\"");
  ops::History h(testing::segmented_grid(8, 8, 2, 2).current());
  auto bad = format::change_from_json(line);
  REQUIRE(bad);  // read as text; refused when it would enter a history (HIST-41)
  bad->parent = h.head();
  CHECK_FALSE(h.commit(*bad));
  // The native file keeps them too (schema field Change.resolutions @10).
  c.parent = h.head();
  REQUIRE(h.commit(c));
  auto image = format::encode_document(h);
  REQUIRE(image);
  auto loaded = format::decode_document(*image);
  REQUIRE(loaded);
  CHECK(loaded->changes().back().resolutions == c.resolutions);
}
