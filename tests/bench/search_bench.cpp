// Object search (issue 10, paper §7, §9.3): the 200×200 assignment against a textbook Hungarian
// baseline in the same run, a 150-point-class template searched in a 20,000-point scene, the
// sampling cost on a 1.5M-vertex room, and Table 2 on three generated rooms.
//   search_bench [--quick]
#include <cstdio>
#include <map>
#include <random>

#include "algorithms/linear_assignment.hpp"
#include "ops/generate.hpp"
#include "ops/object_search.hpp"
#include "ops/search_evaluation.hpp"
#include "ops/segment.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/support/hungarian_reference.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;

namespace {

struct Room {
  ops::History doc{model::Document(testing::grid_mesh(2, 2))};
  ops::History truth{model::Document(testing::grid_mesh(2, 2))};
};

Room scanned_room(std::uint64_t seed, std::size_t vertices) {
  ops::GenerateRequest request;
  request.scene.seed = seed;
  request.scene.target_vertices = vertices;
  request.scene.position_noise = 0.002;
  request.scene.hole_fraction = 0.03;
  request.scene.broken_thin_parts = 0.15;
  request.frames.count = 0;
  auto scene = ops::generate(request);
  if (!scene) {
    std::fprintf(stderr, "generate: %s\n", scene.error().what().c_str());
    std::exit(1);
  }
  Room room;
  room.doc = ops::scene_document(*scene, request);
  room.truth = ops::ground_truth_document(*scene, request);
  auto done = room.doc.edit(testing::meta("Segment"), [](ops::ChangeBuilder& b) -> Status {
    auto r = ops::segment(b, ops::SegmentRequest{});
    return r ? Status{} : Status{r.error()};
  });
  if (!done) std::exit(1);
  return room;
}

// The object-search case of the generator: the most repeated chair or table model.
std::string most_repeated_model(const model::Document& truth) {
  std::map<std::string, int> count;
  for (const auto& [id, r] : truth.regions()) ++count[r.annotation.note];
  std::string best;
  for (const auto& [note, n] : count)
    if ((note.rfind("chair/", 0) == 0 || note.rfind("table/", 0) == 0) && (best.empty() || n > count[best])) best = note;
  return best;
}

// The document's regions mostly inside the first truth instance of `note`.
std::vector<model::RegionId> first_instance_template(const model::Document& doc, const model::Document& truth,
                                                     const std::string& note) {
  for (const auto id : truth.region_ids_sorted()) {
    if (truth.region(id)->annotation.note != note) continue;
    std::map<model::RegionId, std::uint64_t> inside;
    for (const auto v : truth.vertices_of(id)) ++inside[doc.region_of_vertex(v)];
    std::vector<model::RegionId> regions;
    for (const auto& [r, count] : inside)
      if (2 * count > doc.region(r)->vertex_count) regions.push_back(r);
    if (!regions.empty()) return regions;
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  bench::Report report("search_bench");

  // 200 × 200 assignment: uniform random costs (the case public LAPJV timings quote, ~0.14 ms
  // here), and χ²-like costs with a dummy block as shape matching makes them (many ties: harder).
  {
    const std::size_t n = 200;
    std::mt19937_64 random(1);
    std::uniform_real_distribution<double> unit(0, 1);
    std::vector<double> uniform(n * n), shaped(n * n);
    for (auto& c : uniform) c = unit(random);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) shaped[i * n + j] = j >= 170 ? 2.0 : 0.2 + 0.6 * unit(random);
    double checksum = 0;
    const int runs = quick ? 21 : 101;
    for (const auto* matrix : {&uniform, &shaped}) {
      const bool is_uniform = matrix == &uniform;
      const double lapjv = bench::median_seconds(runs, [&] { checksum += algo::solve_assignment(*matrix, n).cost; });
      const double hungarian = bench::median_seconds(runs, [&] { checksum -= testing::hungarian_reference(*matrix, n); });
      const std::string name = is_uniform ? "assignment 200x200 uniform" : "assignment 200x200 with dummies";
      report.figure(name + ", LAPJV", lapjv * 1e3, "ms", is_uniform ? std::optional<double>(0.21) : std::nullopt);
      report.figure(name + ", Hungarian baseline", hungarian * 1e3, "ms");
    }
    if (std::abs(checksum) > 1e-6 * runs) std::printf("(assignment costs disagree: %g)\n", checksum);
  }

  // Sampling a 1.5M-vertex room, and one search in its 20,000 samples.
  {
    const Room room = scanned_room(3, quick ? 300'000 : 1'500'000);
    const model::Document& doc = room.doc.current();
    const std::string model = most_repeated_model(room.truth.current());
    Result<ops::RegionSamples> samples = Error(ErrorCode::invalid_argument, "not run");
    const double sampling = bench::median_seconds(quick ? 1 : 3, [&] { samples = ops::sample_regions(doc); });
    if (!samples) return 1;
    report.figure("sample 20000 points, " + std::to_string(doc.mesh().vertex_count() / 1000) + "k vertices", sampling,
                  "s");
    ops::SearchRequest request;
    request.template_regions = first_instance_template(doc, room.truth.current(), model);
    Result<ops::SearchReport> found = Error(ErrorCode::invalid_argument, "not run");
    const double search = bench::median_seconds(quick ? 1 : 5, [&] { found = ops::search_objects(doc, *samples, request); });
    if (!found) return 1;
    std::printf("template %s: %zu regions, %zu samples; %zu of %zu windows examined, %zu shapes matched, %zu proposals\n",
                model.c_str(), request.template_regions.size(), found->template_points, found->windows_examined,
                found->windows, found->evaluations, found->proposals.size());
    report.figure("search, " + std::to_string(found->template_points) + "-point template, 20000 points", search, "s", 1.0);
  }

  // Table 2 on three generated rooms: the most repeated model's instances, each the template.
  double sums[2][3] = {};
  const std::uint64_t seeds[] = {3, 8, 21, 11, 5, 13, 17};
  const int rooms = quick ? 1 : 3;
  int done = 0;
  for (const std::uint64_t seed : seeds) {
    if (done == rooms) break;
    const Room room = scanned_room(seed, 150'000);
    ops::SearchEvaluationRequest request;
    const std::string model = most_repeated_model(room.truth.current());
    if (model.empty()) continue;  // a room without a chair or table model to search for
    request.classes = {model};
    const auto start = std::chrono::steady_clock::now();
    auto r = ops::evaluate_search(room.doc.current(), room.truth.current(), request);
    if (!r) {
      std::fprintf(stderr, "%s\n", r.error().what().c_str());
      return 1;
    }
    if (r->templates.size() < 2) continue;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("seed %llu, %s, %zu templates (%.1f s): without E P %.3f R %.3f F %.3f | with E P %.3f R %.3f F %.3f\n",
                static_cast<unsigned long long>(seed), model.c_str(), r->templates.size(), seconds,
                r->without_alignment.precision, r->without_alignment.recall, r->without_alignment.f,
                r->with_alignment.precision, r->with_alignment.recall, r->with_alignment.f);
    const ops::SearchScores* rows[2] = {&r->without_alignment, &r->with_alignment};
    for (int row = 0; row < 2; ++row) {
      sums[row][0] += rows[row]->precision / rooms;
      sums[row][1] += rows[row]->recall / rooms;
      sums[row][2] += rows[row]->f / rooms;
    }
    ++done;
  }
  report.figure("Table 2 without E: precision", sums[0][0], "");
  report.figure("Table 2 without E: recall", sums[0][1], "");
  report.figure("Table 2 without E: F", sums[0][2], "");
  report.figure("Table 2 with E: precision", sums[1][0], "", sums[0][0], "higher");
  report.figure("Table 2 with E: recall", sums[1][1], "");
  report.figure("Table 2 with E: F", sums[1][2], "", 0.65, "higher");
  return 0;
}
