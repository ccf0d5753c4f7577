// scenemark search | guided-merge | eval search: object search for repeated objects (paper §7,
// §9.3; spec/cli.md CLI-70 … CLI-73, spec/search.md).
#include <cstdio>

#include "cli/cli_support.hpp"
#include "cli/search_verbs.hpp"
#include "cli/stroke_options.hpp"
#include "format/document_store.hpp"
#include "format/image_io.hpp"
#include "format/report_json.hpp"
#include "ops/label_set.hpp"
#include "ops/render.hpp"
#include "ops/search_evaluation.hpp"
#include "ops/vertex_colors.hpp"

namespace sm::cli {

void SearchOptions::add_to(CLI::App& cmd) {
  cmd.add_option("--samples", sampling.count, "Surface samples of the scene, at least (default 20000)")
      ->check(CLI::Range(100, 1000000));
  cmd.add_option("--template-samples", sampling.template_points,
                 "Sample the scene densely enough for the template to get about this many samples (default 150; 0: off)")
      ->check(CLI::Range(0, 100000));
  cmd.add_option("--sample-seed", sampling.seed, "Seed of the surface sampling");
  cmd.add_option("--shape-threshold", search.shape_threshold, "τs: a match needs C below it (default 0.7)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--alignment-threshold", search.alignment_threshold, "τa: a match needs E below it, metres (default 0.4)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--delta", search.match.unmatched_distance, "Δ: distance charged for an unmatched point, metres (default 2)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--dummy-cost", search.match.dummy_cost, "Cost of a point matched to a dummy (default 2)")
      ->check(CLI::Range(0.0, 10.0));
  cmd.add_option("--iterations", search.iterations, "Grow-shrink iterations (default 10)")->check(CLI::Range(1, 1000));
  cmd.add_option("--overlap-threshold", search.overlap_threshold,
                 "With E: after ICP, this share of each shape must lie on the other (default 0.6; 0: off)")
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--color-threshold", search.color_threshold,
                 "With E: the close pairs' mean colour distance must stay under this (0 … 1, default 0.15; 1: off)")
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_flag("--pieces-everywhere", search.pieces_everywhere, "Offer every region supervertex by supervertex (slower)");
  cmd.add_flag("!--window-order", search.best_first, "Take matches in window order (the paper's) instead of best first");
  cmd.add_option("--overlap-weight", search.overlap_weight, "Weight of 1 − overlap in the score proposals are sorted by");
  cmd.add_option("--color-weight", search.color_weight, "Weight of the colour distance in that score");
}

namespace {

struct SearchArgs {
  std::string document, label, png, seed;
  std::vector<std::string> template_regions;
  StrokeOptions template_stroke;  // the template as the regions under a stroke, instead of ids
  bool accept = false, json = false, no_alignment = false;
  SearchOptions search;
};

// "3 regions, C 0.412, E 0.083 m, 1,203 vertices, box …"
std::string describe(const ops::Proposal& p) {
  char line[256];
  std::snprintf(line, sizeof line, "C %.3f  E %.3f m  overlap %.2f  %llu vertices  box %.2f %.2f %.2f .. %.2f %.2f %.2f",
                p.cost, p.error, p.overlap, static_cast<unsigned long long>(p.vertices), p.bounds.min().x(), p.bounds.min().y(), p.bounds.min().z(),
                p.bounds.max().x(), p.bounds.max().y(), p.bounds.max().z());
  return line;
}

// The template in white, each proposal in its own colour, the rest of the scene dimmed.
Status render_hits(const model::Document& doc, const std::vector<ops::RegionId>& template_regions,
                   const std::vector<ops::Proposal>& proposals, const std::string& view_text, const std::string& path) {
  auto view = ops::RenderView::parse(view_text);
  if (!view) return view.error();
  std::vector<model::Rgb8> colors = ops::vertex_colors(doc, ops::ColorBy::rgb);
  for (auto& c : colors)
    for (auto& channel : c) channel = static_cast<std::uint8_t>(60 + channel / 4);
  std::vector<algo::LegendEntry> legend{{"template", {255, 255, 255}}};
  const auto paint = [&](ops::RegionId r, model::Rgb8 color) {
    for (const auto v : doc.vertices_of(r)) colors[v] = color;
  };
  for (const auto r : template_regions) paint(r, {255, 255, 255});
  for (std::size_t i = 0; i < proposals.size(); ++i) {
    const model::Rgb8 color = ops::id_color(i + 1);
    for (const auto r : proposals[i].regions) paint(r, color);
    for (const auto sv : proposals[i].supervertices)
      for (const auto v : doc.segmentation()->vertices_of(sv)) colors[v] = color;
    char name[64];
    std::snprintf(name, sizeof name, "proposal %zu  C %.2f  E %.2f", i + 1, proposals[i].cost, proposals[i].error);
    legend.push_back({name, color});
  }
  auto image = ops::render_vertex_colors(doc, colors, *view, 1280, 960, legend);
  if (!image) return image.error();
  return format::write_image(path, *image, format::PngEffort::fast);
}

// The template: --template ids, else the regions under the stroke options.
Result<ops::SearchRequest> request_of(const model::Document& doc, const SearchArgs& a) {
  ops::SearchRequest request;
  if (!a.template_regions.empty() || !a.template_stroke.given()) {
    auto regions = find_regions(doc, a.template_regions);
    if (!regions) return regions.error().within("--template");
    request.template_regions = *regions;
  } else {
    auto stroke = a.template_stroke.stroke();
    if (!stroke) return stroke.error();
    auto regions = ops::stroke_regions(doc, *stroke);
    if (!regions) return regions.error();
    request.template_regions = *regions;
  }
  request.options = a.search.search;
  request.options.use_alignment_error = !a.no_alignment;
  if (const std::string problem = request.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  return request;
}

// The label found objects get: --label, else the template's.
Result<ops::LabelId> object_label(const model::Document& doc, const SearchArgs& a, const ops::SearchRequest& request) {
  if (a.label.empty()) return ops::template_label(doc, request.template_regions);
  return ops::find_label(doc, a.label);
}

VerbResult run_search(const SearchArgs& a, const GlobalOptions& options) {
  Result<ops::SearchRequest> request = Error(ErrorCode::invalid_argument, "no template");
  const auto find = [&](const model::Document& doc) -> Result<ops::SearchReport> {
    request = request_of(doc, a);
    if (!request) return request.error();
    Progress sampling(options, "sampling the surface");
    auto samples = ops::sample_for_template(doc, a.search.sampling, [&](const ops::RegionSamples& s) {
      return ops::samples_in(s, request->template_regions);
    });
    if (!samples) return samples.error();
    sampling.done(std::to_string(samples->samples.points.size()) + " points");
    Progress searching(options, "searching");
    auto found = ops::search_objects(doc, *samples, *request);
    if (!found) return found.error();
    searching.done(std::to_string(found->windows_examined) + " of " + std::to_string(found->windows) + " windows, " +
                   std::to_string(found->evaluations) + " shapes matched");
    return found;
  };
  const auto show = [&](const model::Document& doc, const ops::SearchReport& found) -> Status {
    if (a.json) {
      std::printf("%s\n", format::to_json(found).c_str());
    } else {
      std::printf("%zu proposal%s for a template of %zu regions (%zu samples)\n", found.proposals.size(),
                  found.proposals.size() == 1 ? "" : "s", request->template_regions.size(), found.template_points);
      for (std::size_t i = 0; i < found.proposals.size(); ++i) {
        std::string regions;
        for (const auto r : found.proposals[i].regions) regions += (regions.empty() ? "" : ",") + region_hex(r);
        std::string pieces;
        for (const auto sv : found.proposals[i].supervertices) pieces += (pieces.empty() ? "" : ",") + std::to_string(sv);
        std::printf("%3zu  %s  regions %s%s%s\n", i + 1, describe(found.proposals[i]).c_str(),
                    regions.empty() ? "-" : regions.c_str(), pieces.empty() ? "" : "  supervertices ", pieces.c_str());
      }
    }
    if (!a.png.empty()) SM_TRY(render_hits(doc, request->template_regions, found.proposals, "iso", a.png));
    return {};
  };

  if (!a.accept) {
    auto store = open_document(a.document, format::OpenMode::read);
    if (!store) return report(store.error());
    const model::Document& doc = store->history().current();
    auto found = find(doc);
    if (!found) return report(found.error());
    if (Status s = show(doc, *found); !s) return report(s.error());
    return ok;
  }
  return record_change(a.document, options, "Accept search proposals", [&](ops::ChangeBuilder& b) -> Result<std::string> {
    auto found = find(b.document());
    if (!found) return found.error();
    if (Status s = show(b.document(), *found); !s) return s.error();
    auto label = object_label(b.document(), a, *request);
    if (!label) return label.error();
    auto objects = ops::accept_proposals(b, found->proposals, *label);
    if (!objects) return objects.error();
    return "accepted " + std::to_string(objects->size()) + " proposal" + (objects->size() == 1 ? "" : "s");
  });
}

VerbResult run_guided(const SearchArgs& a, const GlobalOptions& options) {
  return record_change(a.document, options, "Guided merge", [&](ops::ChangeBuilder& b) -> Result<std::string> {
    auto seed = find_region(b.document(), a.seed);
    if (!seed) return seed.error().within("--seed");
    auto request = request_of(b.document(), a);
    if (!request) return request.error();
    Progress sampling(options, "sampling the surface");
    auto samples = ops::sample_for_template(b.document(), a.search.sampling, [&](const ops::RegionSamples& s) {
      return ops::samples_in(s, request->template_regions);
    });
    if (!samples) return samples.error();
    sampling.done();
    auto grown = ops::guided_merge(b.document(), *samples, *request, *seed);
    if (!grown) return grown.error();
    const ops::Proposal& p = grown->proposal;
    std::printf("%s: %zu region%s, %s\n", grown->matched ? "match" : "no match under the thresholds", p.regions.size(),
                p.regions.size() == 1 ? "" : "s", describe(p).c_str());
    if (p.regions.size() < 2) return std::string("nothing to merge: no region improves the seed's match");
    auto label = object_label(b.document(), a, *request);
    if (!label) return label.error();
    auto objects = ops::accept_proposals(b, {&p, 1}, *label);
    if (!objects) return objects.error();
    return "merged " + std::to_string(p.regions.size()) + " regions into " + region_hex(objects->front());
  });
}

}  // namespace

Verb add_search(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<SearchArgs>();
  CLI::App* cmd = app.add_subcommand("search", "Find objects like a template of regions (paper §7); --accept merges and labels them");
  cmd->add_option("document", args->document, "Segmented document (.smk)")->required();
  cmd->add_option("--template", args->template_regions, "Region ids of the template (or a stroke over it)")->delimiter(',');
  args->template_stroke.add_to(*cmd);
  cmd->add_option("--label", args->label, "With --accept: label the objects found (default: the template's label)");
  cmd->add_flag("--accept", args->accept, "Record every proposal as one change: each merged into one region and labelled");
  cmd->add_flag("--no-alignment", args->no_alignment, "Match on the shape cost C alone (Table 2's first row)");
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->add_option("--png", args->png, "Render the template and the proposals to this image (iso view)");
  args->search.add_to(*cmd);
  return {cmd, [args, &options]() { return run_search(*args, options); }};
}

Verb add_guided_merge(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<SearchArgs>();
  CLI::App* cmd = app.add_subcommand("guided-merge", "Grow one region into an object like the template and merge it (paper §7.3)");
  cmd->add_option("document", args->document, "Segmented document (.smk)")->required();
  cmd->add_option("--template", args->template_regions, "Region ids of the template (or a stroke over it)")->delimiter(',');
  args->template_stroke.add_to(*cmd);
  cmd->add_option("--seed", args->seed, "The region to grow from (a region of the missed object)")->required();
  cmd->add_option("--label", args->label, "Label of the merged object (default: the template's label)");
  args->search.add_to(*cmd);
  return {cmd, [args, &options]() { return run_guided(*args, options); }};
}

namespace {

struct EvalSearchArgs {
  std::string document, truth, by = "auto", template_from = "truth";
  std::vector<std::string> classes;
  bool json = false;
  SearchOptions search;
};

}  // namespace

CLI::App* add_eval_search(CLI::App& eval, const GlobalOptions& options, std::function<VerbResult()>& run) {
  auto args = std::make_shared<EvalSearchArgs>();
  CLI::App* cmd = eval.add_subcommand(
      "search", "Object search against a ground truth (§9.3): each instance the template in turn; P, R, F with and without E");
  cmd->add_option("document", args->document, "Segmented document (.smk); not changed")->required();
  cmd->add_option("--truth", args->truth, "Ground-truth document over the same mesh")->required();
  cmd->add_option("--classes", args->classes, "Classes to evaluate (default: all with two or more instances)")->delimiter(',');
  cmd->add_option("--by", args->by, "Group instances by note (model name), label, or auto")
      ->check(CLI::IsMember({"auto", "note", "label"}));
  cmd->add_option("--template-from", args->template_from,
                  "truth: each template is the truth instance itself (an annotator's refined object); regions: the "
                  "document's regions lying mostly inside it (default truth)")
      ->check(CLI::IsMember({"truth", "regions"}));
  cmd->add_flag("--json", args->json, "Print one JSON object");
  args->search.add_to(*cmd);
  run = [args, &options]() -> VerbResult {
    auto doc = open_document(args->document, format::OpenMode::read);
    if (!doc) return report(doc.error());
    auto truth = open_document(args->truth, format::OpenMode::read);
    if (!truth) return report(truth.error());
    ops::SearchEvaluationRequest request;
    request.options = args->search.search;
    request.sampling = args->search.sampling;
    request.classes = args->classes;
    request.template_source = args->template_from == "regions" ? ops::TemplateSource::regions : ops::TemplateSource::truth;
    request.grouping = args->by == "note"    ? ops::InstanceGrouping::note
                       : args->by == "label" ? ops::InstanceGrouping::label
                                             : ops::InstanceGrouping::automatic;
    Progress evaluating(options, "searching with every instance as the template");
    auto result = ops::evaluate_search(doc->history().current(), truth->history().current(), request);
    if (!result) return report(result.error());
    evaluating.done(std::to_string(result->templates.size()) + " templates");
    const auto& r = *result;
    if (args->json) {
      std::printf("%s\n", format::to_json(r).c_str());
      return ok;
    }
    const auto row = [](const char* name, const ops::SearchScores& sc) {
      std::printf("%-28s %9.3f %7.3f %7.3f %7.3f\n", name, sc.precision, sc.recall, sc.f, sc.average_precision);
    };
    std::printf("%-28s %9s %7s %7s %7s\n", "", "precision", "recall", "F", "AP");
    row("without alignment error", r.without_alignment);
    row("with alignment error", r.with_alignment);
    if (r.classes.size() > 1) {
      std::printf("per class, with alignment error:\n");
      for (const auto& c : r.classes) {
        const std::string name = "  " + c.name + " (" + std::to_string(c.templates) + "/" + std::to_string(c.instances) + ")";
        row(name.c_str(), c.scores[1]);
      }
    }
    std::printf("%zu templates from the %s (instances grouped by %s), %.2f s a search", r.templates.size(),
                r.template_source == "truth" ? "truth" : "document's regions", r.grouping.c_str(), r.seconds_per_search);
    if (!r.skipped.empty())
      std::printf("; %zu skipped: %s", r.skipped.size(),
                  r.template_source == "truth" ? "too few samples in them" : "no region lies mostly inside them");
    std::printf("\n");
    return ok;
  };
  return cmd;
}

}  // namespace sm::cli
