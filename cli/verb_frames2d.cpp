// scenemark project DOC [--frames …] [--align] [--depth-test] [--filter] [term switches]
// scenemark mask paint DOC --frame N (--object R | --erase) (--polygon "x,y;…" | --brush "x,y;…" [--radius R])
// scenemark mask overlay DOC --frame N -o PNG [--color-by region|label]
// scenemark export masks DOC -o DIR [--packing scannet|scenenn] [--tsv TABLE] [--force]
// scenemark eval oce2d DOC --truth DIR [--frames …] [--depth-test] [--filter] [--boundary-tolerance R] [--json]
// scenemark eval align DOC [--frames …] [--fresh] [--json] [alignment options]
#include <cstdio>
#include <mutex>

#include "cli/frames2d_verbs.hpp"
#include "cli/interop_verbs.hpp"
#include "cli/stroke_options.hpp"
#include "format/command_run.hpp"
#include "format/document_store.hpp"
#include "format/frame_images.hpp"
#include "format/image_io.hpp"
#include "format/mask_export.hpp"
#include "ops/evaluate_2d.hpp"
#include "ops/evaluate_alignment.hpp"
#include "ops/mask_edit.hpp"
#include "ops/mask_overlay.hpp"
#include "ops/command_requests.hpp"
#include "ops/project_masks.hpp"

namespace sm::cli {

namespace {

// "0,3,7-9" → 0 3 7 8 9; empty → every frame.
Result<std::vector<std::size_t>> parse_frames(const std::string& text) {
  std::vector<std::size_t> out;
  if (text.empty()) return out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    const std::size_t dash = item.find('-');
    try {
      std::size_t used = 0;
      if (item.empty()) throw std::invalid_argument("empty");
      if (dash == std::string::npos) {
        const unsigned long v = std::stoul(item, &used);
        if (used != item.size()) throw std::invalid_argument("junk");
        out.push_back(v);
      } else {
        const unsigned long a = std::stoul(item.substr(0, dash), &used);
        if (used != dash) throw std::invalid_argument("junk");
        const unsigned long b = std::stoul(item.substr(dash + 1), &used);
        if (used != item.size() - dash - 1 || b < a || b - a > 1000000) throw std::invalid_argument("range");
        for (unsigned long v = a; v <= b; ++v) out.push_back(v);
      }
    } catch (const std::exception&) {
      return Error(ErrorCode::invalid_argument, "--frames: '" + item + "' is not a frame number or range A-B");
    }
    start = comma + 1;
  }
  return out;
}

struct ProjectionArgs {
  std::string frames, image_root;
  bool depth_test = false, filter = false;
  bool no_local_shape = false, no_continuity = false, no_smoothness = false, no_edge_gate = false, keep_unsupported = false,
       nearest_candidates = false;
  algo::ContourAlignmentOptions alignment;
};

ops::ProjectFlags project_flags(const ProjectionArgs& a, bool align, std::vector<std::size_t> frames) {
  return {std::move(frames), align,           a.depth_test,         a.filter,
          a.no_local_shape,  a.no_continuity, a.no_smoothness,      a.no_edge_gate,
          a.alignment,       a.keep_unsupported, a.nearest_candidates};
}

void add_projection_options(CLI::App& cmd, ProjectionArgs& a, bool terms) {
  cmd.add_option("--frames", a.frames, "Frames by position: '0,5,10-20' (default: all)");
  add_image_root_option(cmd, a.image_root);
  cmd.add_flag("--depth-test", a.depth_test, "Drop pixels the sensor depth disagrees with (0.2 m + 1 % of depth)");
  cmd.add_flag("--filter", a.filter, "ScanNet's 5×5 agreement filter on the projection");
  if (terms) {
    cmd.add_flag("--no-local-shape", a.no_local_shape, "Alignment without the χ² local shape term");
    cmd.add_flag("--no-continuity", a.no_continuity, "Alignment without the continuity term");
    cmd.add_flag("--no-smoothness", a.no_smoothness, "Alignment without the smoothness term");
  }
  cmd.add_flag("--no-edge-gate", a.no_edge_gate, "Keep every aligned outline, even one farther from the edges than the projection");
  cmd.add_flag("--keep-unsupported", a.keep_unsupported,
               "Keep every change the aligned outlines make, also where no edge supports it (FR2D-21 off: the paper's method)");
  cmd.add_flag("--nearest-candidates", a.nearest_candidates,
               "Candidates: the k edge pixels nearest each contour point within --delta (the paper), not the edges its normal crosses");
  cmd.add_option("--kappa1", a.alignment.kappa1, "Continuity weight κ₁ (default 0.1)");
  cmd.add_option("--kappa2", a.alignment.kappa2, "Smoothness weight κ₂ (default 3.0)");
  cmd.add_option("--candidates", a.alignment.candidates, "Nearest edge points per contour point, k (default 30)");
  cmd.add_option("--delta", a.alignment.search_radius_fraction, "Search radius δ, fraction of the larger side (default 0.1)");
  cmd.add_option("--contour-step", a.alignment.contour_step, "Align every n-th contour point (default 1)");
}

Result<ops::ProjectRequest> projection_request(const ProjectionArgs& a, bool align) {
  auto frames = parse_frames(a.frames);
  if (!frames) return frames.error();
  return ops::project_request(project_flags(a, align, *frames));
}

// "  frame 10/58" on stderr every tenth frame and at the end, unless --quiet.
ops::FrameProgress frame_progress(const GlobalOptions& options) {
  return [&options](std::size_t done, std::size_t total) {
    if (!options.quiet && (done % 10 == 0 || done == total)) std::fprintf(stderr, "  frame %zu/%zu\n", done, total);
  };
}


}  // namespace

Verb add_project(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<ProjectionArgs>();
  auto document = std::make_shared<std::string>();
  auto align = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("project", "2D masks of the frames: the regions projected (and aligned to edges), one change");
  cmd->add_option("document", *document, "Segmented document with frames (.smk)")->required();
  cmd->add_flag("--align", *align, "Align the projected contours to the colour images' edges (paper §8)");
  add_projection_options(*cmd, *args, true);
  return {cmd, [args, document, align, &options]() -> VerbResult {
            auto request = projection_request(*args, *align);
            if (!request) return report(request.error());
            Progress projecting(options, "projecting " + *document + " (" + request->describe() + ")");
            ops::ProjectReport result;
            const VerbResult code = record_change(
                *document, options,
                format::project_command(image_root(args->image_root, *document), *request, frame_progress(options), result));
            if (code == ok) {
              char detail[96];
              std::snprintf(detail, sizeof detail, "%.1f ms a frame", 1e3 * result.seconds / static_cast<double>(std::max<std::size_t>(result.frames, 1)));
              projecting.done(detail);
            }
            return code;
          }};
}

namespace {
struct MaskArgs {
  std::string document, object, polygon, brush, output, color_by = "region", image_root;
  std::size_t frame = 0;
  int radius = 5;
  bool erase = false;
  double opacity = 0.5;
};
}  // namespace

Verb add_mask(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<MaskArgs>();
  CLI::App* cmd = app.add_subcommand("mask", "The 2D mask of a frame");
  cmd->require_subcommand(1);
  CLI::App* paint = cmd->add_subcommand("paint", "Set the pixels of a polygon or a brush stroke to a region (one change)");
  paint->add_option("document", args->document, "Document (.smk)")->required();
  paint->add_option("--frame", args->frame, "Frame position")->required();
  auto* object = paint->add_option("--object", args->object, "Region id (as `regions` prints it)");
  auto* erase = paint->add_flag("--erase", args->erase, "Set the pixels to void");
  object->excludes(erase);
  auto* polygon = paint->add_option("--polygon", args->polygon, "Polygon vertices in pixels: 'x,y;x,y;x,y'");
  auto* brush = paint->add_option("--brush", args->brush, "Brush path in pixels: 'x,y;x,y'");
  polygon->excludes(brush);
  paint->add_option("--radius", args->radius, "Brush radius in pixels (default 5)");
  CLI::App* overlay = cmd->add_subcommand("overlay", "Write the frame's colour image with its mask over it (PNG)");
  overlay->add_option("document", args->document, "Document (.smk)")->required();
  overlay->add_option("--frame", args->frame, "Frame position")->required();
  overlay->add_option("--color-by", args->color_by, "region | label")->check(CLI::IsMember({"region", "label"}));
  overlay->add_option("--opacity", args->opacity, "Opacity of the tint, 0 … 1 (default 0.5)");
  overlay->add_option("-o,--output", args->output, "Image to write (.png)")->required();
  add_image_root_option(*overlay, args->image_root);
  return {cmd, [args, paint, &options]() -> VerbResult {
            if (paint->parsed()) {
              ops::MaskEdit edit;
              edit.frame = args->frame;
              if (args->object.empty() == !args->erase)
                return report(Error(ErrorCode::invalid_argument, "give --object R or --erase"));
              if (args->polygon.empty() == args->brush.empty())
                return report(Error(ErrorCode::invalid_argument, "give --polygon or --brush"));
              edit.shape = args->polygon.empty() ? ops::MaskEdit::Shape::brush : ops::MaskEdit::Shape::polygon;
              auto tuples = parse_tuples(args->polygon.empty() ? args->brush : args->polygon, 2,
                                         args->polygon.empty() ? "--brush" : "--polygon");
              if (!tuples) return report(tuples.error());
              for (const auto& t : *tuples) edit.points.push_back({static_cast<int>(std::lround(t[0])), static_cast<int>(std::lround(t[1]))});
              edit.radius = args->radius;
              const std::string title = std::string(args->erase ? "Erase" : "Paint") + " mask of frame " + std::to_string(args->frame);
              return record_change(args->document, options, title, [&](ops::ChangeBuilder& b) -> Result<std::string> {
                if (!args->erase) {
                  auto id = find_region(b.document(), args->object);
                  if (!id) return id.error().within("--object");
                  edit.region = *id;
                }
                auto n = ops::edit_mask(b, edit);
                if (!n) return n.error();
                return std::to_string(*n) + " pixels of frame " + std::to_string(args->frame) + (args->erase ? " erased" : " painted");
              });
            }
            auto store = open_document(args->document, format::OpenMode::read);
            if (!store) return report(store.error());
            const auto& doc = store->history().current();
            ops::OverlayRequest request;
            request.frame = args->frame;
            request.color_by = args->color_by == "label" ? ops::ColorBy::label : ops::ColorBy::region;
            request.opacity = args->opacity;
            algo::RgbImage color;
            if (args->frame < doc.frames().size() && !doc.frames()[args->frame].color_image.empty()) {
              auto file = format::frame_image_file(
                  format::frame_image_folder(image_root(args->image_root, args->document), doc), doc.frames()[args->frame].color_image);
              if (!file) return report(file.error().within("frame " + std::to_string(args->frame)));
              auto read = format::read_image(*file);
              if (!read) return report(read.error().within("frame " + std::to_string(args->frame)));
              color = std::move(*read);
            }
            auto image = ops::mask_overlay(doc, request, color);
            if (!image) return report(image.error());
            Status written = format::write_image(args->output, *image);
            return written ? ok : report(written.error());
          }};
}

namespace {
struct ExportMasksArgs {
  std::string document, output, packing = "scannet", tsv;
  bool force = false;
};
}  // namespace

Verb add_export_masks(CLI::App& exporter, const GlobalOptions& options) {
  auto args = std::make_shared<ExportMasksArgs>();
  CLI::App* cmd = exporter.add_subcommand("masks", "Per-frame label and instance PNGs of the masks (ScanNet or SceneNN conventions)");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_option("-o,--output", args->output, "Folder to create")->required();
  cmd->add_option("--packing", args->packing, "scannet (label/ 16-bit ids + instance/ 8-bit) | scenenn (label/ packed RGBA)")
      ->check(CLI::IsMember({"scannet", "scenenn"}));
  cmd->add_option("--tsv", args->tsv, "Label table for classes that labels do not carry");
  cmd->add_flag("-f,--force", args->force, "Replace the folder if it exists");
  return {cmd, [args, &options]() -> VerbResult {
            auto table = read_optional_label_table(args->tsv);
            if (!table) return report(table.error());
            auto store = open_document(args->document, format::OpenMode::read);
            if (!store) return report(store.error());
            format::MaskExportOptions o;
            o.packing = args->packing == "scenenn" ? format::MaskPacking::scenenn : format::MaskPacking::scannet;
            o.table = *table ? &**table : nullptr;
            o.overwrite = args->force;
            Progress writing(options, "writing " + args->output);
            auto r = format::write_mask_folder(args->output, store->history().current(), o);
            if (!r) return report(r.error());
            writing.done(std::to_string(r->frames) + " frames, " + std::to_string(r->objects) + " objects");
            return report_warnings(r->warnings, false);
          }};
}

namespace {
struct Oce2dArgs {
  std::string document, truth;
  ProjectionArgs projection;
  unsigned boundary_tolerance = 0;
  bool json = false, count_unlabelled = false;
};
}  // namespace

Verb add_eval_oce2d(CLI::App& eval, const GlobalOptions& options) {
  auto args = std::make_shared<Oce2dArgs>();
  CLI::App* cmd = eval.add_subcommand("oce2d", "2D OCE per method of the paper's Table 3 against ground-truth instance masks");
  cmd->add_option("document", args->document, "Segmented document with frames (.smk); not changed")->required();
  cmd->add_option("--truth", args->truth, "Folder of ground-truth instance PNGs (generate's or ScanNet's instance/)")->required();
  add_projection_options(*cmd, args->projection, false);
  cmd->add_option("--boundary-tolerance", args->boundary_tolerance,
                  "Leave out truth pixels within R pixels of a truth boundary (default 0: Polak's OCE)")
      ->check(CLI::Range(0u, 64u));
  cmd->add_flag("--count-unlabelled", args->count_unlabelled,
                "Count instance pixels whose label/ class is 0 as objects (default: void, ignored)");
  cmd->add_flag("--json", args->json, "Print one JSON object");
  return {cmd, [args, &options]() -> VerbResult {
            auto request = projection_request(args->projection, false);
            if (!request) return report(request.error());
            auto store = open_document(args->document, format::OpenMode::read);
            if (!store) return report(store.error());
            if (!std::filesystem::is_directory(args->truth))
              return report(Error(ErrorCode::not_found, args->truth + " is not a folder"));
            const auto& doc = store->history().current();
            ops::Oce2dRequest r;
            r.projection = *request;
            r.alignment = request->alignment;
            r.boundary_tolerance = args->boundary_tolerance;
            Progress evaluating(options, "evaluating 2D segmentation of " + args->document);
            auto rows = ops::evaluate_oce_2d(doc, r, format::frame_image_source(image_root(args->projection.image_root, args->document), doc),
                                             format::truth_mask_source(args->truth, args->count_unlabelled ? ops::Unlabelled::object : ops::Unlabelled::void_),
                                             frame_progress(options));
            if (!rows) return report(rows.error());
            evaluating.done();
            if (args->json) {
              std::string out = "{\"frames\": " + std::to_string(rows->empty() ? 0 : rows->front().frames) + ", \"methods\": [";
              for (std::size_t i = 0; i < rows->size(); ++i) {
                char line[256];
                std::snprintf(line, sizeof line, "%s{\"method\": \"%s\", \"oce\": %.6f, \"mean_iou\": %.6f, \"frames\": %zu}",
                              i ? ", " : "", (*rows)[i].method.c_str(), (*rows)[i].oce, (*rows)[i].mean_iou, (*rows)[i].frames);
                out += line;
              }
              std::printf("%s]}\n", out.c_str());
              return ok;
            }
            std::printf("%-40s %8s %9s %7s\n", "method", "OCE", "mean IoU", "frames");
            for (const auto& row : *rows)
              std::printf("%-40s %8.4f %9.4f %7zu\n", row.method.c_str(), row.oce, row.mean_iou, row.frames);
            return ok;
          }};
}

namespace {
struct AlignEvalArgs {
  std::string document;
  ProjectionArgs projection;
  bool fresh = false, json = false;
};
}  // namespace

Verb add_eval_align(CLI::App& eval, const GlobalOptions& options) {
  auto args = std::make_shared<AlignEvalArgs>();
  CLI::App* cmd = eval.add_subcommand(
      "align", "What contour alignment changed against the projection, on the photos' edges (no ground truth needed)");
  cmd->add_option("document", args->document, "Segmented document with frames and colour images (.smk); not changed")->required();
  cmd->add_flag("--fresh", args->fresh, "Align afresh even where the document has a mask (the options below apply)");
  add_projection_options(*cmd, args->projection, true);
  cmd->add_flag("--json", args->json, "Print one JSON object");
  return {cmd, [args, &options]() -> VerbResult {
            auto request = projection_request(args->projection, true);
            if (!request) return report(request.error());
            auto store = open_document(args->document, format::OpenMode::read);
            if (!store) return report(store.error());
            const auto& doc = store->history().current();
            ops::AlignEvalRequest r;
            r.projection = *request;
            r.fresh = args->fresh;
            Progress evaluating(options, "measuring the alignment of " + args->document);
            auto frames = ops::evaluate_alignment(doc, r, format::frame_image_source(image_root(args->projection.image_root, args->document), doc), frame_progress(options));
            if (!frames) return report(frames.error());
            evaluating.done();
            if (args->json) {
              std::string out = "{\"frames\": [";
              for (std::size_t i = 0; i < frames->size(); ++i) {
                const auto& f = (*frames)[i].figures;
                char line[1024];
                std::snprintf(line, sizeof line,
                              "%s{\"frame\": %zu, \"mask\": \"%s\", \"interior_pixels\": %zu, \"interior_kept\": %.6f, "
                              "\"objects\": %zu, \"objects_lost\": %zu, \"least_kept\": %.6f, \"chords\": %zu, "
                              "\"occlusion_pixels_before\": %zu, \"occlusion_pixels_after\": %zu, "
                              "\"occlusion_distance_before\": %.4f, \"occlusion_distance_after\": %.4f, "
                              "\"boundary_pixels_before\": %zu, \"boundary_pixels_after\": %zu, "
                              "\"boundary_distance_before\": %.4f, \"boundary_distance_after\": %.4f}",
                              i ? ", " : "", (*frames)[i].position, (*frames)[i].document_mask ? "document" : "fresh",
                              f.interior_pixels, f.interior_kept, f.objects, f.objects_lost, f.least_kept, f.chords,
                              f.occlusion_pixels_before, f.occlusion_pixels_after, f.occlusion_before, f.occlusion_after,
                              f.boundary_pixels_before, f.boundary_pixels_after, f.boundary_before, f.boundary_after);
                out += line;
              }
              std::printf("%s]}\n", out.c_str());
              return ok;
            }
            std::printf("%6s %-9s %9s %12s %7s %22s %18s\n", "frame", "mask", "interior", "objects lost", "chords",
                        "occlusion d (before→after)", "boundary d");
            for (const auto& fr : *frames) {
              const auto& f = fr.figures;
              char lost[32], occlusion[48], boundary[40];
              std::snprintf(lost, sizeof lost, "%zu/%zu", f.objects_lost, f.objects);
              std::snprintf(occlusion, sizeof occlusion, "%.2f→%.2f (%+.0f %%)", f.occlusion_before, f.occlusion_after,
                            -100.0 * f.occlusion_gain());
              std::snprintf(boundary, sizeof boundary, "%.2f→%.2f", f.boundary_before, f.boundary_after);
              std::printf("%6zu %-9s %8.2f%% %12s %7zu %26s %18s\n", fr.position, fr.document_mask ? "document" : "fresh",
                          100.0 * f.interior_kept, lost, f.chords, occlusion, boundary);
            }
            return ok;
          }};
}

}  // namespace sm::cli
