// Object search over documents (paper §7, §9.3; spec/search.md): proposals, acceptance,
// guided merge, the Table 2 protocol, invariance and bad input.
#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <set>

#include "ops/generate.hpp"
#include "ops/object_search.hpp"
#include "ops/search_evaluation.hpp"
#include "ops/segment.hpp"
#include "tests/support/search_rooms.hpp"

using namespace sm;
using testing::meta;

namespace {

// SRC-43: the F (with E) the generated rooms' chair templates from the truth must reach; each
// room is measured in spec/search.md's table.
constexpr double kGeneratedFloor = 0.7;

using testing::instance_templates;
using testing::most_repeated_model;

testing::ScannedRoom scanned_room(std::uint64_t seed, std::size_t vertices = 150'000) {
  auto room = testing::scanned_room(seed, vertices);
  REQUIRE_MESSAGE(room, (room ? "" : room.error().what()));
  return std::move(*room);
}

}  // namespace

TEST_CASE("SRC-40 Table 2 on generated rooms: F at least 0.65, and the alignment error raises precision") {
  double f_sum = 0, precision_without = 0, precision_with = 0;
  const std::uint64_t seeds[] = {3, 8};
  for (const std::uint64_t seed : seeds) {
    const testing::ScannedRoom s = scanned_room(seed);
    const std::string model = most_repeated_model(s.truth.current());
    CAPTURE(seed);
    CAPTURE(model);
    ops::SearchEvaluationRequest request;
    request.classes = {model};
    auto r = ops::evaluate_search(s.doc.current(), s.truth.current(), request);
    REQUIRE(r);
    REQUIRE(r->templates.size() >= 3);
    MESSAGE("seed " << seed << " " << model << ": without E P " << r->without_alignment.precision << " R "
                    << r->without_alignment.recall << " F " << r->without_alignment.f << "; with E P "
                    << r->with_alignment.precision << " R " << r->with_alignment.recall << " F " << r->with_alignment.f);
    f_sum += r->with_alignment.f;
    precision_without += r->without_alignment.precision;
    precision_with += r->with_alignment.precision;
  }
  CHECK(f_sum / 2 >= 0.65);
  CHECK(precision_with > precision_without);
}

TEST_CASE("SRC-20 the template is never proposed, proposals are disjoint, accepting merges and labels them") {
  testing::ScannedRoom s = scanned_room(3);
  const model::Document& doc = s.doc.current();
  const auto templates = instance_templates(doc, s.truth.current(), most_repeated_model(s.truth.current()));
  REQUIRE(templates.size() >= 3);
  auto samples = ops::sample_regions(doc);
  REQUIRE(samples);
  ops::SearchRequest request;
  request.template_regions = templates[0];
  auto found = ops::search_objects(doc, *samples, request);
  REQUIRE(found);
  REQUIRE(!found->proposals.empty());
  std::set<model::RegionId> seen(templates[0].begin(), templates[0].end());
  for (const auto& p : found->proposals) {
    CHECK(p.cost < request.options.shape_threshold);
    CHECK(p.error < request.options.alignment_threshold);
    for (const auto r : p.regions) CHECK_MESSAGE(seen.insert(r).second, "region in the template or in two proposals");
  }

  // Accept: label the template, then every proposal becomes one region with its label.
  auto labelled = s.doc.edit(meta("Label template"), [&](ops::ChangeBuilder& b) -> Status {
    auto label = b.create_label("chair", {200, 50, 50});
    if (!label) return label.error();
    for (const auto r : templates[0]) SM_TRY(b.set_region_label(r, *label));
    return {};
  });
  REQUIRE(labelled);
  const auto before = s.doc.current().content_hash();
  const model::LabelId chair = ops::template_label(s.doc.current(), templates[0]);
  REQUIRE(chair != model::LabelId::none);
  std::vector<model::RegionId> objects;
  auto accepted = s.doc.edit(meta("Accept"), [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::accept_proposals(b, found->proposals, chair);
    if (!r) return r.error();
    objects = *r;
    return {};
  });
  REQUIRE(accepted);
  REQUIRE(objects.size() == found->proposals.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const auto* entry = s.doc.current().region(objects[i]);
    REQUIRE(entry);
    CHECK(entry->annotation.label == chair);
    CHECK(entry->vertex_count == found->proposals[i].vertices);
  }
  REQUIRE(s.doc.undo(meta("Undo")));
  CHECK(s.doc.current().content_hash() == before);
}

TEST_CASE("SRC-14 a rigid motion of the scene finds the same objects") {
  const testing::ScannedRoom s = scanned_room(8, 80'000);
  const model::Document& doc = s.doc.current();
  const auto templates = instance_templates(doc, s.truth.current(), most_repeated_model(s.truth.current()));
  REQUIRE(!templates.empty());

  // The same document over a moved mesh: same vertices, faces and hierarchy.
  const Eigen::Isometry3f motion =
      Eigen::Translation3f(12.5f, -3.0f, 0.75f) * Eigen::AngleAxisf(0.8f, Eigen::Vector3f(0.3f, 0.2f, 1).normalized());
  model::MeshData data;
  for (const auto& p : doc.mesh().positions()) data.positions.push_back(motion * p);
  data.faces.assign(doc.mesh().faces().begin(), doc.mesh().faces().end());
  data.colors.assign(doc.mesh().colors().begin(), doc.mesh().colors().end());
  auto moved_mesh = model::Mesh::create(std::move(data));
  REQUIRE(moved_mesh);
  model::DocumentParts parts = doc.to_parts();
  parts.mesh = *moved_mesh;
  auto moved = model::Document::assemble(std::move(parts));
  REQUIRE(moved);

  ops::SearchRequest request;
  request.template_regions = templates[0];
  auto a_samples = ops::sample_regions(doc), b_samples = ops::sample_regions(*moved);
  REQUIRE(a_samples);
  REQUIRE(b_samples);
  auto a = ops::search_objects(doc, *a_samples, request);
  auto b = ops::search_objects(*moved, *b_samples, request);
  REQUIRE(a);
  REQUIRE(b);
  // The moved mesh is rounded to floats again, so samples and normals differ in their last bits;
  // RANSAC and the thresholds may turn that into another decision for a borderline candidate,
  // but the objects found are the same.
  std::map<std::vector<model::RegionId>, double> costs;
  for (const auto& p : a->proposals) costs[p.regions] = p.cost;
  std::size_t same = 0;
  for (const auto& p : b->proposals)
    if (const auto it = costs.find(p.regions); it != costs.end()) {
      ++same;
      CHECK(p.cost == doctest::Approx(it->second).epsilon(0.03));
    }
  CHECK(5 * same >= 4 * std::max(a->proposals.size(), b->proposals.size()));
}

TEST_CASE("SRC-21 guided merge grows a missed object from one of its regions") {
  testing::ScannedRoom s = scanned_room(3);
  const model::Document& doc = s.doc.current();
  const auto templates = instance_templates(doc, s.truth.current(), most_repeated_model(s.truth.current()));
  REQUIRE(templates.size() >= 2);
  // Seed: the largest region of another instance made of several regions.
  std::vector<model::RegionId> target;
  for (std::size_t k = 1; k < templates.size() && target.empty(); ++k)
    if (templates[k].size() >= 2) target = templates[k];
  if (target.empty()) {
    MESSAGE("every other instance is a single region here: nothing to grow");
    return;
  }
  const model::RegionId seed = *std::max_element(target.begin(), target.end(), [&](auto x, auto y) {
    return doc.region(x)->vertex_count < doc.region(y)->vertex_count;
  });
  auto samples = ops::sample_regions(doc);
  REQUIRE(samples);
  ops::SearchRequest request;
  request.template_regions = templates[0];
  auto grown = ops::guided_merge(doc, *samples, request, seed);
  REQUIRE(grown);
  const auto& regions = grown->proposal.regions;
  CHECK(std::find(regions.begin(), regions.end(), seed) != regions.end());
  CHECK(regions.size() >= 2);
  // What it added belongs mostly to the same object.
  std::size_t inside = 0;
  for (const auto r : regions) inside += std::count(target.begin(), target.end(), r);
  CHECK(2 * inside > regions.size());
}

TEST_CASE("SRC-23 bad requests are refused with the reason") {
  testing::ScannedRoom s = scanned_room(3, 30'000);
  const model::Document& doc = s.doc.current();
  auto samples = ops::sample_regions(doc);
  REQUIRE(samples);
  ops::SearchRequest request;
  auto empty = ops::search_objects(doc, *samples, request);
  REQUIRE_FALSE(empty);
  CHECK(empty.error().message.find("template is empty") != std::string::npos);

  request.template_regions = {model::RegionId{12345}};
  auto unknown = ops::search_objects(doc, *samples, request);
  REQUIRE_FALSE(unknown);
  CHECK(unknown.error().code == ErrorCode::not_found);
  CHECK(unknown.error().message.find("0000000000003039") != std::string::npos);

  const auto ids = doc.region_ids_sorted();
  request.template_regions = {ids[0]};
  auto seed_in_template = ops::guided_merge(doc, *samples, request, ids[0]);
  REQUIRE_FALSE(seed_in_template);
  CHECK(seed_in_template.error().message.find("part of the template") != std::string::npos);

  request.options.shape_threshold = -1;
  auto bad_threshold = ops::search_objects(doc, *samples, request);
  REQUIRE_FALSE(bad_threshold);
  CHECK(bad_threshold.error().message.find("τs") != std::string::npos);

  // An unsegmented document cannot be searched.
  auto unsegmented = ops::sample_regions(model::Document(testing::grid_mesh(4, 4)));
  REQUIRE_FALSE(unsegmented);
  CHECK(unsegmented.error().message.find("not segmented") != std::string::npos);
}

TEST_CASE("SRC-43 templates from the truth: every instance is a template, F and AP on generated rooms") {
  for (const std::uint64_t seed : {3, 8}) {
    const testing::ScannedRoom s = scanned_room(seed);
    const std::string model = most_repeated_model(s.truth.current());
    CAPTURE(seed);
    ops::SearchEvaluationRequest request;
    request.classes = {model};
    REQUIRE(request.template_source == ops::TemplateSource::truth);
    auto r = ops::evaluate_search(s.doc.current(), s.truth.current(), request);
    REQUIRE(r);
    CHECK(r->template_source == "truth");
    CHECK(r->skipped.empty());  // a truth instance is always a template
    REQUIRE(r->classes.size() == 1);
    CHECK(r->classes[0].templates == r->templates.size());
    MESSAGE("seed " << seed << " " << model << " from truth: with E P " << r->with_alignment.precision << " R "
                    << r->with_alignment.recall << " F " << r->with_alignment.f << " AP "
                    << r->with_alignment.average_precision);
    CHECK(r->with_alignment.f >= kGeneratedFloor);
    for (const auto& t : r->templates)
      for (int row = 0; row < 2; ++row) {
        CHECK(t.scores[row].average_precision <= t.scores[row].recall + 1e-9);
        CHECK(t.scores[row].average_precision >= 0);
      }
  }
}

TEST_CASE("SRC-46 proposals are shown best score first") {
  const testing::ScannedRoom s = scanned_room(8);
  const model::Document& doc = s.doc.current();
  const auto templates = instance_templates(doc, s.truth.current(), most_repeated_model(s.truth.current()));
  REQUIRE(!templates.empty());
  auto samples = ops::sample_regions(doc);
  REQUIRE(samples);
  ops::SearchRequest request;
  request.template_regions = templates[0];
  auto found = ops::search_objects(doc, *samples, request);
  REQUIRE(found);
  REQUIRE(found->proposals.size() >= 2);
  for (std::size_t i = 1; i < found->proposals.size(); ++i)
    CHECK(found->proposals[i - 1].score <= found->proposals[i].score);
}

TEST_CASE("SRC-48 accepting a proposal with supervertices extracts them from their region and merges") {
  testing::ScannedRoom s = scanned_room(3, 30'000);
  const model::Document doc = s.doc.current();  // a copy: the edit below replaces the current state
  // The largest region: some of its supervertices and one other region make a proposal.
  const auto ids = doc.region_ids_sorted();
  const model::RegionId big = *std::max_element(ids.begin(), ids.end(), [&](auto a, auto b) {
    return doc.region(a)->supervertices.size() < doc.region(b)->supervertices.size();
  });
  const auto& svs = doc.region(big)->supervertices;
  REQUIRE(svs.size() >= 3);
  const model::RegionId other = ids.front() == big ? ids.back() : ids.front();
  ops::Proposal p;
  p.regions = {other};
  p.supervertices = {svs[0], svs[1]};
  std::sort(p.supervertices.begin(), p.supervertices.end());
  const std::uint64_t expected = doc.region(other)->vertex_count + doc.segmentation()->size_of(svs[0]) +
                                 doc.segmentation()->size_of(svs[1]);
  const std::uint64_t big_before = doc.region(big)->vertex_count;
  const std::uint64_t other_before = doc.region(other)->vertex_count;
  std::vector<model::RegionId> objects;
  auto accepted = s.doc.edit(meta("Accept"), [&](ops::ChangeBuilder& b) -> Status {
    auto label = b.create_label("thing", {1, 2, 3});
    if (!label) return label.error();
    auto r = ops::accept_proposals(b, {&p, 1}, *label);
    if (!r) return r.error();
    objects = *r;
    return {};
  });
  REQUIRE_MESSAGE(accepted, (accepted ? "" : accepted.error().what()));
  REQUIRE(objects.size() == 1);
  const model::Document& after = s.doc.current();
  CHECK(after.region(objects[0])->vertex_count == expected);
  CHECK(after.region_of(p.supervertices[0]) == objects[0]);
  CHECK(after.region(big)->vertex_count == big_before - (expected - other_before));
  CHECK(after.check_invariants().ok());

  // A supervertex in two proposals is refused.
  ops::Proposal q = p;
  q.regions.clear();
  const ops::Proposal both[] = {p, q};
  auto refused = s.doc.edit(meta("Accept"), [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::accept_proposals(b, both, model::LabelId::none);
    return r ? Status{} : Status{r.error()};
  });
  CHECK_FALSE(refused);
}
