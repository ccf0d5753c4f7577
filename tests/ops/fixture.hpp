#pragma once
// The shared fixture of the ops tests: a 16×16 grid, 16 supervertices in 8 regions, three
// labels, two frames, a mask on the first.

#include <doctest/doctest.h>

#include "ops/history.hpp"
#include "tests/support/scenes.hpp"

namespace sm::testing {

inline ops::History ops_fixture() {
  auto h = segmented_grid(16, 16, 4, 2, 2);
  auto done = h.edit(meta("Mask"), [&](ops::ChangeBuilder& b) -> Status {
    const auto& f = b.document().frames()[0];
    return b.set_mask(f.id, model::Mask::filled(64, 48, b.document().region_ids_sorted()[0]));
  });
  REQUIRE(done);
  return h;
}

// `op` fails validation with an error naming `rule` and containing `fragment`, and a change
// made of a valid op followed by it leaves the document exactly as it was.
inline void check_rejected(const model::Document& doc, const ops::Op& op, const std::string& rule,
                           const std::string& fragment) {
  CAPTURE(rule);
  Status status = ops::validate(doc, op);
  REQUIRE_FALSE(status.ok());
  CHECK(status.error().what().find(rule) != std::string::npos);
  CHECK(status.error().what().find(fragment) != std::string::npos);
  CHECK(status.error().what().find(std::string(ops::op_name(op))) != std::string::npos);

  model::Document copy = doc;
  const auto before = copy.content_hash();
  ops::Change change;
  change.ops.push_back(ops::SetMetadata{"probe", doc.metadata().contains("probe")
                                                     ? std::optional(doc.metadata().at("probe"))
                                                     : std::nullopt,
                                        "x"});
  change.ops.push_back(op);
  Status applied = ops::apply_change(copy, change);
  CHECK_FALSE(applied.ok());
  CHECK(applied.error().what().find("op 1") != std::string::npos);
  CHECK(copy.content_hash() == before);
  CHECK(copy.check_invariants().ok());
}

}  // namespace sm::testing
