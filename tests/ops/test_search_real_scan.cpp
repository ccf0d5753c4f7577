// Object search on the real ScanNet scan scene0000_00 (issue 21; spec/search.md SRC-43 …
// SRC-48): the plain mesh segmented with the defaults, searched with every truth instance of a
// repeated class as the template. Skips cleanly when ../shared/data is absent.
#include <doctest/doctest.h>

#include "ops/search_evaluation.hpp"
#include "tests/support/real_scan.hpp"

using namespace sm;

namespace {
// Measured on scene0000_00 (spec/search.md SRC-49), a little below, so a regression fails.
constexpr double kRealScanFloor = 0.03, kRealScanApFloor = 0.03;
}  // namespace

TEST_CASE("SRC-43 scene0000_00: search from truth templates finds repeated objects in every class") {
  if (!testing::has_real_scan()) {
    MESSAGE("skipped: ../shared/data/scannet/scene0000_00 is absent");
    return;
  }
  auto scan = testing::load_real_scan();
  REQUIRE_MESSAGE(scan, (scan ? "" : scan.error().what()));
  ops::SearchEvaluationRequest request;
  auto r = ops::evaluate_search(scan->doc.current(), scan->truth.current(), request);
  REQUIRE_MESSAGE(r, (r ? "" : r.error().what()));
  CHECK(r->grouping == "label");
  CHECK(r->skipped.empty());  // no class skipped: every instance is a template
  CHECK(r->classes.size() >= 6);
  for (const auto& c : r->classes) {
    CAPTURE(c.name);
    CHECK(c.templates == c.instances);
    MESSAGE(c.name << ": P " << c.scores[1].precision << " R " << c.scores[1].recall << " F " << c.scores[1].f << " AP "
                   << c.scores[1].average_precision);
  }
  MESSAGE("with E: P " << r->with_alignment.precision << " R " << r->with_alignment.recall << " F " << r->with_alignment.f
                       << " AP " << r->with_alignment.average_precision << "; " << r->seconds_per_search << " s a search");
  // The floor measured in spec/search.md (SRC-49); today's (issue 21) was 0.00.
  CHECK(r->with_alignment.f >= kRealScanFloor);
  CHECK(r->with_alignment.average_precision >= kRealScanApFloor);
}
