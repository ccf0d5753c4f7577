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
#include "tests/support/real_scan.hpp"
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

void print_scores(const char* name, const ops::SearchScores& s) {
  std::printf("  %-30s P %.3f R %.3f F %.3f AP %.3f\n", name, s.precision, s.recall, s.f, s.average_precision);
}

// The real scan (issue 21): eval search on the segmented plain mesh against its annotation,
// templates from the truth (the default) and from the document's regions, per class, with E.
// Today's figures (issue 21, before this work): templates from regions, F 0.00 with E, 15 of 23
// templates skipped.
void real_scan_figures(bench::Report& report) {
  if (!testing::has_real_scan()) {
    std::printf("real scan: skipped (../shared/data/scannet/scene0000_00 is absent)\n");
    return;
  }
  auto scan = testing::load_real_scan();
  if (!scan) {
    std::fprintf(stderr, "real scan: %s\n", scan.error().what().c_str());
    std::exit(1);
  }
  for (const auto source : {ops::TemplateSource::truth, ops::TemplateSource::regions}) {
    const bool truth = source == ops::TemplateSource::truth;
    ops::SearchEvaluationRequest request;
    request.template_source = source;
    const auto start = std::chrono::steady_clock::now();
    auto r = ops::evaluate_search(scan->doc.current(), scan->truth.current(), request);
    if (!r) {
      std::fprintf(stderr, "real scan: %s\n", r.error().what().c_str());
      std::exit(1);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("scene0000_00, templates from the %s: %zu templates, %zu skipped, %.1f s\n", truth ? "truth" : "regions",
                r->templates.size(), r->skipped.size(), seconds);
    for (const auto& c : r->classes) {
      const std::string name = c.name + " (" + std::to_string(c.templates) + "/" + std::to_string(c.instances) + ")";
      print_scores(name.c_str(), c.scores[1]);
    }
    print_scores("all, without E", r->without_alignment);
    print_scores("all, with E", r->with_alignment);
    const std::string prefix = std::string("scene0000_00 from ") + (truth ? "truth" : "regions");
    report.figure(prefix + ": F with E", r->with_alignment.f, "", truth ? std::optional<double>(0.65) : std::nullopt,
                  "higher");
    report.figure(prefix + ": AP with E", r->with_alignment.average_precision, "");
    report.figure(prefix + ": skipped templates", double(r->skipped.size()), "", truth ? std::optional<double>(0) : std::nullopt);
    report.figure(prefix + ": s a search", r->seconds_per_search, "s");
  }
  report.figure("scene0000_00 today (regions, issue 21): F with E", 0.0, "");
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

  real_scan_figures(report);

  // Table 2 on three generated rooms: the most repeated model's instances, each the template,
  // from the truth (the default) and from the document's regions (today's protocol: F 0.52).
  double sums[2][2][4] = {};  // [source][row][P, R, F, AP]
  const std::uint64_t seeds[] = {3, 8, 21, 11, 5, 13, 17};
  const int rooms = quick ? 1 : 3;
  int done = 0;
  for (const std::uint64_t seed : seeds) {
    if (done == rooms) break;
    const testing::ScannedRoom room = scanned_room(seed, 150'000);
    const std::string model = most_repeated_model(room.truth.current());
    if (model.empty()) continue;  // a room without a chair or table model to search for
    ops::SearchEvaluation results[2];
    double seconds[2] = {};
    for (int source = 0; source < 2; ++source) {
      ops::SearchEvaluationRequest request;
      request.classes = {model};
      request.template_source = source == 0 ? ops::TemplateSource::truth : ops::TemplateSource::regions;
      const auto start = std::chrono::steady_clock::now();
      auto r = ops::evaluate_search(room.doc.current(), room.truth.current(), request);
      if (!r) {
        std::fprintf(stderr, "%s\n", r.error().what().c_str());
        return 1;
      }
      seconds[source] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      results[source] = std::move(*r);
    }
    if (results[0].templates.size() < 2) continue;
    for (int source = 0; source < 2; ++source) {
      const ops::SearchEvaluation& r = results[source];
      std::printf("seed %llu, %s, from %s, %zu templates (%.1f s, %.2f s a search): without E P %.3f R %.3f F %.3f | "
                  "with E P %.3f R %.3f F %.3f AP %.3f\n",
                  static_cast<unsigned long long>(seed), model.c_str(), source == 0 ? "truth" : "regions",
                  r.templates.size(), seconds[source], r.seconds_per_search, r.without_alignment.precision,
                  r.without_alignment.recall, r.without_alignment.f, r.with_alignment.precision, r.with_alignment.recall,
                  r.with_alignment.f, r.with_alignment.average_precision);
      const ops::SearchScores* rows[2] = {&r.without_alignment, &r.with_alignment};
      for (int row = 0; row < 2; ++row) {
        sums[source][row][0] += rows[row]->precision / rooms;
        sums[source][row][1] += rows[row]->recall / rooms;
        sums[source][row][2] += rows[row]->f / rooms;
        sums[source][row][3] += rows[row]->average_precision / rooms;
      }
    }
    ++done;
  }
  for (int source = 0; source < 2; ++source) {
    const std::string from = source == 0 ? " (templates from truth)" : " (from regions)";
    report.figure("Table 2 without E: precision" + from, sums[source][0][0], "");
    report.figure("Table 2 without E: F" + from, sums[source][0][2], "");
    report.figure("Table 2 with E: precision" + from, sums[source][1][0], "", sums[source][0][0], "higher");
    report.figure("Table 2 with E: recall" + from, sums[source][1][1], "");
    report.figure("Table 2 with E: F" + from, sums[source][1][2], "", source == 0 ? 0.75 : 0.65, "higher");
    report.figure("Table 2 with E: AP" + from, sums[source][1][3], "");
  }
  report.figure("Table 2 with E: F today (issue 21, from regions)", 0.52, "");
  return 0;
}
