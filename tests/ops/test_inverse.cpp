// For every op kind: apply then inverse restores the content hash, and inverse(inverse(op)) == op.
#include <map>
#include <set>

#include "tests/ops/fixture.hpp"
#include "tests/support/random_edits.hpp"

using namespace sm;
using namespace sm::ops;

TEST_CASE("every op kind: apply then inverse restores the document, and inverse is an involution") {
  auto history = testing::segmented_grid(16, 16, 4, 2, 2, 3);
  testing::RandomEditor editor(99, 16, 16);
  model::Document doc = history.current();
  std::map<std::string_view, int> seen;
  UuidGenerator ids(5);
  for (int round = 0; round < 3000; ++round) {
    const auto before = doc.content_hash();
    std::vector<Op> ops;
    {
      ChangeBuilder b(doc, ids.next());
      editor.edit(b);
      ops = b.finish();
    }
    REQUIRE(doc.check_invariants().ok());
    // Walk back op by op: each inverse validates against the state its op produced.
    model::Document walked = doc;
    for (auto it = ops.rbegin(); it != ops.rend(); ++it) {
      const Op inv = inverse(*it);
      CHECK(inverse(inv) == *it);
      REQUIRE(validate(walked, inv).ok());
      apply_op(walked, inv);
      ++seen[op_name(*it)];
    }
    CHECK(walked.content_hash() == before);
    CHECK(walked.check_invariants().ok());
  }
  const std::set<std::string_view> all{"ReplaceSegmentation", "AssignSupervertices", "CreateRegion", "DeleteRegion",
                                       "SetRegionLabel", "SetRegionNote", "CreateLabel", "DeleteLabel", "RenameLabel",
                                       "RecolorLabel", "SetLabelClasses", "AddFrame", "RemoveFrame", "SetMask",
                                       "PaintMask", "SetMetadata"};
  for (auto name : all) {
    CAPTURE(name);
    CHECK(seen[name] > 0);
  }
}
