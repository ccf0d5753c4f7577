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
#include "tests/support/search_rooms.hpp"

using namespace sm;

namespace {

using testing::most_repeated_model;

testing::ScannedRoom scanned_room(std::uint64_t seed, std::size_t vertices) {
  auto room = testing::scanned_room(seed, vertices);
  if (!room) {
    std::fprintf(stderr, "scene: %s\n", room.error().what().c_str());
    std::exit(1);
  }
  return std::move(*room);
}

// The document's regions mostly inside the first instance of `note` that has some.
std::vector<model::RegionId> first_instance_template(const model::Document& doc, const model::Document& truth,
                                                     const std::string& note) {
  for (auto& regions : testing::instance_templates(doc, truth, note))
    if (!regions.empty()) return regions;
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
    const testing::ScannedRoom room = scanned_room(3, quick ? 300'000 : 1'500'000);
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
    const testing::ScannedRoom room = scanned_room(seed, 150'000);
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
