// scenemark generate --seed N --vertices V --frames F -o DIR: a synthetic furnished room with
// ground truth and RGB-D frames (spec/generator.md).
#include <cstdio>

#include "cli/cli_support.hpp"
#include "format/scene_folder.hpp"

namespace sm::cli {

namespace {
struct GenerateArgs {
  ops::GenerateRequest request;
  std::string output;
  bool force = false;
  bool keep_back_faces = false;
};
}  // namespace

Verb add_generate(CLI::App& app, const GlobalOptions& options) {
  auto args = std::make_shared<GenerateArgs>();
  auto& s = args->request.scene;
  auto& f = args->request.frames;
  CLI::App* cmd = app.add_subcommand("generate", "Generate a furnished room with ground truth and RGB-D frames");
  cmd->add_option("--seed", s.seed, "Scene seed (the same seed gives the same files)");
  cmd->add_option("--vertices", s.target_vertices, "Vertex count to reach (within 5 %), 10,000 … 3,500,000");
  cmd->add_option("--frames", f.count, "RGB-D frames along a camera path");
  cmd->add_option("--width", f.width, "Frame width in pixels");
  cmd->add_option("--height", f.height, "Frame height in pixels");
  cmd->add_flag("--ceiling", s.ceiling, "Close the room with a ceiling");
  cmd->add_option("--position-noise", s.position_noise, "σ of vertex position noise, metres");
  cmd->add_option("--holes", s.hole_fraction, "Fraction of the surface removed as scan holes");
  cmd->add_option("--broken-parts", s.broken_thin_parts, "Probability that a thin part is cut short or missing");
  cmd->add_flag("--pushed-together", s.pushed_together,
                "Push chairs in at the table until they touch it, welded into one surface as in a real scan");
  cmd->add_flag("--keep-back-faces", args->keep_back_faces, "Keep the surface outside the walls and under the floor");
  cmd->add_option("--depth-noise", f.depth_noise, "Depth noise, × a Kinect-like σ(z)");
  cmd->add_option("--pose-drift", f.pose_drift, "Recorded poses drift by this many degrees a frame (random walk)");
  cmd->add_option("--misregistration", f.misregistration, "Colour shifted against depth by this many pixels");
  cmd->add_flag("--clutter", f.clutter, "Real-photo clutter on the colour frames: tiles, book spines, curtains, pictures, "
                                        "highlights, exposure, motion blur, noise, a black border");
  cmd->add_option("-o,--output", args->output, "Folder to create")->required();
  cmd->add_flag("-f,--force", args->force, "Replace the folder if it exists");
  return {cmd, [args, &options]() -> VerbResult {
            args->request.scene.missing_back_faces = !args->keep_back_faces;
            Progress generating(options, "generating scene " + std::to_string(args->request.scene.seed));
            auto scene = ops::generate(args->request);
            if (!scene) return report(scene.error());
            generating.done(std::to_string(scene->mesh->vertex_count()) + " vertices, " +
                            std::to_string(scene->scene.instances.size()) + " instances");
            Progress writing(options, "writing " + args->output);
            auto written = format::write_scene_folder(args->output, *scene, args->request, args->force,
                                                      [&](std::size_t i, std::size_t n) {
                                                        if (!options.quiet && (i % 10 == 0 || i == n))
                                                          std::fprintf(stderr, "  frame %zu/%zu\n", i, n);
                                                      });
            if (!written) return report(written.error());
            writing.done(std::to_string(written->frames_written) + " frames");
            return ok;
          }};
}

}  // namespace sm::cli
