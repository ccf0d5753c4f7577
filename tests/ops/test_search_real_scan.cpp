// Object search on the real ScanNet scan scene0000_00 (issue 21; spec/search.md SRC-43 …
// SRC-49): the plain mesh segmented with the defaults, searched with every truth instance of the
// two classes it finds today (stools, trash cans) as the template; every class is search_bench's
// figure (a few minutes). Skips cleanly when ../shared/data is absent.
#include <doctest/doctest.h>

#include "ops/search_evaluation.hpp"
#include "tests/support/real_scan.hpp"

using namespace sm;

namespace {
// Measured on scene0000_00 for these classes (spec/search.md SRC-49), a little below, so a
// regression fails.
constexpr double kRealScanFloor = 0.1, kRealScanApFloor = 0.1;
}  // namespace

TEST_CASE("SRC-43 scene0000_00: search from truth templates finds repeated stools and trash cans") {
  if (!testing::has_real_scan()) {
    MESSAGE("skipped: ../shared/data/scannet/scene0000_00 is absent");
    return;
  }
  auto scan = testing::load_real_scan();
  REQUIRE_MESSAGE(scan, (scan ? "" : scan.error().what()));
  ops::SearchEvaluationRequest request;
  request.classes = {"stool", "trashcan"};
  auto r = ops::evaluate_search(scan->doc.current(), scan->truth.current(), request);
  REQUIRE_MESSAGE(r, (r ? "" : r.error().what()));
  CHECK(r->grouping == "label");
  CHECK(r->skipped.empty());  // no class skipped: every instance is a template
  CHECK(r->classes.size() == 2);
  for (const auto& c : r->classes) {
    CAPTURE(c.name);
    CHECK(c.templates == c.instances);
    MESSAGE(c.name << ": P " << c.scores[1].precision << " R " << c.scores[1].recall << " F " << c.scores[1].f << " AP "
                   << c.scores[1].average_precision);
  }
  MESSAGE("with E: P " << r->with_alignment.precision << " R " << r->with_alignment.recall << " F " << r->with_alignment.f
                       << " AP " << r->with_alignment.average_precision << "; " << r->seconds_per_search << " s a search");
  // Before issue 21's work both classes scored 0.00.
  CHECK(r->with_alignment.f >= kRealScanFloor);
  CHECK(r->with_alignment.average_precision >= kRealScanApFloor);
}
