// scenemark segment DOC [--mode …] [--k …] [--min-size …] [--smoothing …] [--gamma …]
// scenemark eval oce DOC --truth TRUTH [--level …] [--area] [--boundary-tolerance R] [--count-unlabelled] [--json]
// scenemark eval effort DOC --truth TRUTH [--count-unlabelled] [--json]
#include <cstdio>

#include "cli/cli_support.hpp"
#include "cli/merge_verbs.hpp"
#include "cli/search_verbs.hpp"
#include "cli/frames2d_verbs.hpp"
#include "format/command_run.hpp"
#include "format/document_store.hpp"
#include "ops/command_requests.hpp"
#include "ops/effort.hpp"
#include "ops/evaluate.hpp"
#include "ops/segment.hpp"

namespace sm::cli {

namespace {
struct SegmentArgs {
  std::string document, mode = "scan";
  std::optional<double> k, smoothing, gamma;
  std::optional<std::uint32_t> min_size;
  bool no_regions = false, discard_labels = false;
};
struct OceArgs {
  std::string document, truth, level = "region";
  bool area = false, json = false, count_unlabelled = false;
  unsigned boundary_tolerance = 0;
  ops::Unlabelled unlabelled() const { return count_unlabelled ? ops::Unlabelled::object : ops::Unlabelled::void_; }
};
constexpr const char* kCountUnlabelledHelp =
    "Count the truth's unlabelled regions as objects (default: they are void, their vertices ignored)";
VerbResult run_effort(const OceArgs& args) {
  auto doc = open_document(args.document, format::OpenMode::read);
  if (!doc) return report(doc.error());
  auto truth = open_document(args.truth, format::OpenMode::read);
  if (!truth) return report(truth.error());
  auto r = ops::simulate_annotation(doc->history().current(), truth->history().current(), args.unlabelled());
  if (!r) return report(r.error());
  if (args.json) {
    std::printf(
        "{\"commands\": %zu, \"splits\": %zu, \"split_attempts\": %zu, \"extracts\": %zu, \"merges\": %zu, "
        "\"label_creations\": %zu, \"labels_created\": %zu, \"labellings\": %zu, \"objects\": %zu, \"regions_before\": %zu, "
        "\"regions_after\": %zu, \"oce_before\": %.6f, \"oce_after\": %.6f, \"oce_reachable\": %.6f, "
        "\"impure_vertex_fraction\": %.6f, \"commands_per_object\": %.6f, \"unlabelled\": \"%s\"}\n",
        r->commands(), r->splits, r->split_attempts, r->extracts, r->merges, r->label_creations, r->labels_created, r->labellings, r->objects,
        r->regions_before, r->regions_after, r->oce_before, r->oce_after, r->oce_reachable, r->impure_vertex_fraction,
        r->commands_per_object(), args.count_unlabelled ? "object" : "void");
    return ok;
  }
  std::printf("%zu commands (%.2f per object): %zu splits (of %zu tried), %zu extracts, %zu merges, %zu label imports "
              "(%zu labels), %zu regions labelled\n",
              r->commands(), r->commands_per_object(), r->splits, r->split_attempts, r->extracts, r->merges, r->label_creations,
              r->labels_created, r->labellings);
  std::printf("%zu regions → %zu (%zu objects%s); OCE %.4f → %.4f (best the supervertices allow: %.4f; %.2f %% of the "
              "counted vertices lie outside their supervertex's object)\n",
              r->regions_before, r->regions_after, r->objects, args.count_unlabelled ? "" : ", unlabelled truth void", r->oce_before, r->oce_after, r->oce_reachable,
              100.0 * r->impure_vertex_fraction);
  return ok;
}

// SEG-40: what became of the labels, never silently.
void print_carried_labels(const ops::CarriedLabels& l, bool kept) {
  if (l.labelled_before == 0) return;
  if (!kept) {
    std::printf("labels discarded: %zu labelled regions before, none now (--discard-labels)\n", l.labelled_before);
    return;
  }
  std::printf("labels carried over by vertex majority: %zu labelled regions before, %zu now; %.1f %% of the labelled "
              "vertices keep their label (--discard-labels drops them)\n",
              l.labelled_before, l.labelled_after,
              l.labelled_vertices ? 100.0 * double(l.kept_vertices) / double(l.labelled_vertices) : 100.0);
}

}  // namespace

Verb add_segment(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<SegmentArgs>();
  CLI::App* cmd = app.add_subcommand("segment", "Segment the mesh: graph-based supervertices, then MRF regions (one change)");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_option("--mode", args->mode,
                  "scan (default: the paper's segmentation with k referred to the mesh's resolution, colour-contrast "
                  "regions) | paper (the paper's parameters as given) | scannet (ScanNet's Segmentator, the paper's MRF)")
      ->check(CLI::IsMember({"scan", "paper", "scannet"}));
  cmd->add_option("--k", args->k, "Contrast threshold k (scan and paper 500, scannet 0.01)");
  cmd->add_option("--min-size", args->min_size, "Minimum supervertex size in vertices (default 20)");
  cmd->add_option("--smoothing", args->smoothing, "Normal smoothing, paper mode (default 0.5)");
  cmd->add_option("--gamma", args->gamma, "Potts weight of the MRF grouping (default: scan 1, paper and scannet 0.5)");
  cmd->add_flag("--no-regions", args->no_regions, "Stop at supervertices: one region each");
  cmd->add_flag("--discard-labels", args->discard_labels,
                "Drop the regions' labels instead of carrying them onto the new regions by vertex majority");
  return {cmd, [args, &options]() -> VerbResult {
            const ops::SegmentFlags flags{args->mode,  args->k,          args->smoothing,     args->min_size,
                                          args->gamma, args->no_regions, args->discard_labels};
            auto request = ops::segment_request(flags);
            if (!request) return report(request.error());
            auto store = open_document(args->document, format::OpenMode::write);
            if (!store) return report(store.error());
            Progress segmenting(options, "segmenting " + args->document + " (" + request->describe() + ")");
            ops::SegmentReport result;
            auto done = store->edit(change_meta(options, ops::segment_title(flags)), [&](ops::ChangeBuilder& b) -> Status {
              auto r = ops::segment(b, *request);
              if (!r) return r.error();
              result = *r;
              return {};
            });
            if (!done) return report(done.error());
            char detail[160];
            std::snprintf(detail, sizeof detail, "%zu supervertices (%.2f s), %zu regions (%.2f s)", result.supervertices,
                          result.graph_seconds, result.regions, result.mrf_seconds);
            segmenting.done(detail);
            std::printf("%zu supervertices, %zu regions\n", result.supervertices, result.regions);
            print_carried_labels(result.labels, request->keep_labels);
            return finish_edit(*store);
          }};
}

Verb add_eval(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<OceArgs>();
  CLI::App* cmd = app.add_subcommand("eval", "The paper's evaluations");
  cmd->require_subcommand(1);
  CLI::App* oce = cmd->add_subcommand("oce", "Object-level Consistency Error against a ground truth (0 = identical)");
  oce->add_option("document", args->document, "Segmented document (.smk)")->required();
  oce->add_option("--truth", args->truth, "Ground-truth document over the same mesh")->required();
  oce->add_option("--level", args->level, "supervertex | region")->check(CLI::IsMember({"supervertex", "region"}));
  oce->add_flag("--area", args->area, "Weigh vertices by surface area instead of counting them");
  oce->add_option("--boundary-tolerance", args->boundary_tolerance,
                  "Leave out vertices within this many face rings of a ground-truth object boundary (default 0)")
      ->check(CLI::Range(0u, 100u));
  oce->add_flag("--count-unlabelled", args->count_unlabelled, kCountUnlabelledHelp);
  oce->add_flag("--json", args->json, "Print one JSON object");
  auto effort_args = std::make_shared<OceArgs>();
  CLI::App* effort = cmd->add_subcommand(
      "effort", "Commands a simulated annotator needs to turn the segmentation into the ground truth");
  effort->add_option("document", effort_args->document, "Segmented document (.smk); not changed")->required();
  effort->add_option("--truth", effort_args->truth, "Ground-truth document over the same mesh")->required();
  effort->add_flag("--count-unlabelled", effort_args->count_unlabelled, kCountUnlabelledHelp);
  effort->add_flag("--json", effort_args->json, "Print one JSON object");
  auto run_search = std::make_shared<std::function<VerbResult()>>();
  CLI::App* search = add_eval_search(*cmd, options, *run_search);
  const Verb oce2d = add_eval_oce2d(*cmd, options);
  const Verb align = add_eval_align(*cmd, options);
  const Verb agreement = add_eval_agreement(*cmd, options);
  return {cmd, [args, effort, effort_args, search, run_search, oce2d, align, agreement]() -> VerbResult {
            if (align.command->parsed()) return align.run();
            if (agreement.command->parsed()) return agreement.run();
            if (effort->parsed()) return run_effort(*effort_args);
            if (search->parsed()) return (*run_search)();
            if (oce2d.command->parsed()) return oce2d.run();
            auto doc = open_document(args->document, format::OpenMode::read);
            if (!doc) return report(doc.error());
            auto truth = open_document(args->truth, format::OpenMode::read);
            if (!truth) return report(truth.error());
            ops::OceRequest request;
            request.level = args->level == "supervertex" ? ops::Level::supervertex : ops::Level::region;
            request.area_weighted = args->area;
            request.boundary_tolerance = args->boundary_tolerance;
            request.unlabelled = args->unlabelled();
            auto r = ops::evaluate_oce(doc->history().current(), truth->history().current(), request);
            if (!r) return report(r.error());
            if (args->json)
              std::printf("{\"oce\": %.6f, \"e_gs\": %.6f, \"e_sg\": %.6f, \"objects\": %zu, \"segments\": %zu, \"level\": \"%s\"}\n",
                          r->oce, r->error_gs, r->error_sg, r->objects, r->segments, args->level.c_str());
            else
              std::printf("OCE %.4f (%s level: %zu segments against %zu objects; E(G,S) %.4f, E(S,G) %.4f)\n", r->oce,
                          args->level.c_str(), r->segments, r->objects, r->error_gs, r->error_sg);
            return ok;
          }};
}

}  // namespace sm::cli
