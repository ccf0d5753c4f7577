// The void rule of the evaluations (spec/segmentation.md SEG-35): a truth region without a label
// is void — its vertices count nowhere in eval oce and eval effort — unless the unlabelled
// regions are counted as objects (`--count-unlabelled`, Unlabelled::object).
#include <doctest/doctest.h>

#include "ops/effort.hpp"
#include "ops/evaluate.hpp"
#include "tests/support/result_text.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;
using testing::meta;

namespace {

// A 16×16 grid of 16 block supervertices (4×4 vertices each). The truth: 8 regions of two
// supervertices; regions 0, 2, 4 and 6 labelled (chair, table, wall, chair), 1, 3, 5 and 7
// unlabelled.
ops::History truth_with_void() {
  auto h = testing::segmented_grid(16, 16, 4, 2);
  auto done = h.edit(meta("Label half"), [&](ops::ChangeBuilder& b) -> Status {
    const auto ids = b.document().region_ids_sorted();
    const char* names[] = {"chair", "table", "wall", "chair"};
    for (int i = 0; i < 4; ++i)
      SM_TRY(b.set_region_label(ids[static_cast<std::size_t>(2 * i)], b.document().label_by_name(names[i])->id));
    return {};
  });
  REQUIRE(done);
  return h;
}

// The same partition on the labelled part, but every unlabelled truth region is joined to the
// labelled region before it (region 2k+1 into region 2k): only void vertices are misplaced.
ops::History joined_into_void(const model::Document& truth) {
  ops::History h(truth, ops::UuidGenerator(7));
  auto done = h.edit(meta("Join"), [&](ops::ChangeBuilder& b) -> Status {
    const auto ids = b.document().region_ids_sorted();
    for (std::size_t i = 0; i + 1 < ids.size(); i += 2) {
      const auto moved = b.document().region(ids[i + 1])->supervertices;
      SM_TRY(b.assign(moved, ids[i]));
      SM_TRY(b.delete_region(ids[i + 1]));
    }
    for (const auto id : b.document().region_ids_sorted()) SM_TRY(b.set_region_label(id, model::LabelId::none));
    return {};
  });
  REQUIRE(done);
  return h;
}

}  // namespace

TEST_CASE("SEG-35: truth_objects leaves unlabelled truth regions void, or counts them") {
  const auto truth = truth_with_void();
  const auto& t = truth.current();
  const auto void_rule = ops::truth_objects(t, ops::Unlabelled::void_);
  const auto counted = ops::truth_objects(t, ops::Unlabelled::object);
  std::size_t voided = 0;
  for (std::size_t v = 0; v < void_rule.size(); ++v) {
    const bool labelled = t.region(t.region_of_vertex(static_cast<model::VertexIndex>(v)))->annotation.label != model::LabelId::none;
    CHECK(counted[v] >= 0);
    if (labelled) {
      CHECK(void_rule[v] == counted[v]);  // the same object ids either way
    } else {
      CHECK(void_rule[v] == -1);
      ++voided;
    }
  }
  CHECK(voided == 128);  // four unlabelled regions of two 16-vertex supervertices
}

TEST_CASE("SEG-35: OCE of a partition identical to the truth on its labelled part is 0, counted, it is not") {
  const auto truth = truth_with_void();
  const auto doc = joined_into_void(truth.current());
  for (const auto level : {ops::Level::region, ops::Level::supervertex}) {
    ops::OceRequest request;
    request.level = level;
    auto v = ops::evaluate_oce(doc.current(), truth.current(), request);
    REQUIRE_MESSAGE(v, testing::error_text(v));
    if (level == ops::Level::region) {
      CHECK(v->oce == 0.0);
      CHECK(v->objects == 4);
      CHECK(v->segments == 4);
      CHECK(v->counted_weight == 128.0);
    }
    request.unlabelled = ops::Unlabelled::object;
    auto c = ops::evaluate_oce(doc.current(), truth.current(), request);
    REQUIRE(c);
    CHECK(c->objects == 8);
    if (level == ops::Level::region) CHECK(c->oce > 0.3);
  }
  // The truth against itself is 0 under both rules.
  ops::OceRequest request;
  auto self = ops::evaluate_oce(truth.current(), truth.current(), request);
  REQUIRE(self);
  CHECK(self->oce == 0.0);
}

TEST_CASE("SEG-35 REF-40: the simulated annotator leaves void vertices where they are") {
  const auto truth = truth_with_void();
  const auto doc = joined_into_void(truth.current());
  auto v = ops::simulate_annotation(doc.current(), truth.current());
  REQUIRE_MESSAGE(v, testing::error_text(v));
  CHECK(v->objects == 4);
  CHECK(v->oce_before == 0.0);
  CHECK(v->oce_after == 0.0);
  CHECK(v->impure_vertex_fraction == 0.0);
  CHECK(v->splits + v->extracts + v->merges == 0);  // only labelling is left to do
  CHECK(v->labellings == 4);
  CHECK(v->commands() == 4);
  CHECK(v->commands_per_object() == 1.0);

  auto c = ops::simulate_annotation(doc.current(), truth.current(), ops::Unlabelled::object);
  REQUIRE(c);
  CHECK(c->objects == 8);
  CHECK(c->oce_before > 0.3);
  CHECK(c->oce_after == 0.0);
  CHECK(c->splits + c->extracts == 4);  // each joined pair separated
  CHECK(c->commands() > v->commands());
}
