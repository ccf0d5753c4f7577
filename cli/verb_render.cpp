// scenemark render DOC --color-by … --view top|iso|frame:N -o OUT.png: a picture of the document.
#include "cli/cli_support.hpp"
#include "format/document_store.hpp"
#include "format/image_io.hpp"
#include "ops/render.hpp"

namespace sm::cli {

namespace {
struct RenderArgs {
  std::string document, output, color_by = "rgb", view = "iso";
  int width = 0, height = 0;
};
}  // namespace

Verb add_render(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render the document to PNG, coloured by one level, with a label legend");
  cmd->add_option("document", args->document, "Document (.smk)")->required();
  cmd->add_option("--color-by", args->color_by, "rgb | supervertex | region | label")
      ->check(CLI::IsMember({"rgb", "supervertex", "region", "label"}));
  cmd->add_option("--view", args->view, "top | iso | frame:N (the camera of frame N)");
  cmd->add_option("--width", args->width, "Image width in pixels (default 1280, or the frame's)")->check(CLI::Range(1, 16384));
  cmd->add_option("--height", args->height, "Image height in pixels (default 960, or the frame's)")->check(CLI::Range(1, 16384));
  cmd->add_option("-o,--output", args->output, "Image to write (.png or .jpg)")->required();
  return {cmd, [args, &options]() -> VerbResult {
            auto view = ops::RenderView::parse(args->view);
            if (!view) return report(view.error());
            auto store = open_document(args->document, format::OpenMode::read);
            if (!store) return report(store.error());
            ops::RenderRequest request;
            request.color_by = *ops::parse_color_by(args->color_by);
            request.view = *view;
            const bool frame = view->kind == ops::RenderView::Kind::frame;
            request.width = args->width ? args->width : (frame ? 0 : 1280);
            request.height = args->height ? args->height : (frame ? 0 : 960);
            Progress rendering(options, "rendering " + args->output);
            auto image = ops::render(store->history().current(), request);
            if (!image) return report(image.error());
            Status written = format::write_image(args->output, *image, format::PngEffort::fast);
            if (!written) return report(written.error());
            rendering.done(std::to_string(image->width) + "×" + std::to_string(image->height));
            return ok;
          }};
}

}  // namespace sm::cli
