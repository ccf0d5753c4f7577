// How the readers of issue 23 item 9 scale with their input (each must be linear): SceneNN XML
// labels no vertex carries, camera trajectories, and a document holding many frames, read back
// as `info` reads it. Each figure is the median of 3 runs; `*_exponent` is
// log(t_large / t_small) / log(n_large / n_small): 1 is linear, 2 quadratic (target ≤ 1.2, slack
// for cache effects and the shared machine). The baseline of each row is reading the same bytes
// with read_file in the same run, so the figures show the work a reader adds per byte.
//   scenenn_xml_<n>_s          parse_scenenn_xml of n <label> elements, 16k and 200k (before: 4.5 s, > 60 s)
//   trajectory_tum_<n>_s       read_trajectory of a TUM file of n poses (before: 1M > 60 s)
//   frames_add_<n>_s           one change adding n frames through ChangeBuilder (`frames add`)
//   open_journaled_<n>_s       DocumentStore::open with that change in the journal (`info` before a save)
//   open_saved_<n>_s           the same after a save (`info`; before: 32k frames 1.2 s)
//   --quick: small sizes only (a smoke run)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "format/atomic_file.hpp"
#include "format/camera_poses.hpp"
#include "format/document_store.hpp"
#include "format/scenenn_interop.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
namespace fs = std::filesystem;

namespace {

Status write_text(const fs::path& path, const std::string& text) {
  return format::write_atomically(path, [&](int fd) {
    return format::write_all(fd, std::as_bytes(std::span(text.data(), text.size())), path.string());
  });
}

double exponent(double t_small, double t_large, double n_small, double n_large) {
  return std::log(t_large / t_small) / std::log(n_large / n_small);
}

std::string xml_of(std::size_t labels) {
  std::string xml = "<annotation>\n";
  for (std::size_t i = 1; i <= labels; ++i)
    xml += "  <label id=\"" + std::to_string(i) + "\" nyu_class=\"chair\" text=\"chair " + std::to_string(i) + "\"/>\n";
  return xml + "</annotation>\n";
}

std::string tum_of(std::size_t poses) {
  std::string text = "# timestamp tx ty tz qx qy qz qw\n";
  char line[160];
  for (std::size_t i = 0; i < poses; ++i) {
    const double a = 0.001 * static_cast<double>(i);
    std::snprintf(line, sizeof line, "%.6f %.4f %.4f %.4f %.6f %.6f %.6f %.6f\n", 1305031102.0 + 0.03 * static_cast<double>(i),
                  std::cos(a), std::sin(a), 1.5, 0.0, 0.0, std::sin(a / 2), std::cos(a / 2));
    text += line;
  }
  return text;
}

model::Frame frame_at(std::size_t i) {
  model::Frame f;
  f.intrinsics = {525, 525, 319.5, 239.5, 640, 480};
  f.camera_to_world(0, 3) = 0.01 * static_cast<double>(i);
  f.color_image = "color/" + std::to_string(i) + ".png";
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  bench::Report report("reader_scaling");
  testing::TempDir dir;

  // SceneNN XML.
  {
    const std::size_t small = quick ? 2000 : 16000, large = quick ? 16000 : 200000;  // the sizes (16k: 4.5 s before)
    double t_small = 0;
    for (const std::size_t n : {small, large}) {
      const fs::path file = dir.path() / ("labels_" + std::to_string(n) + ".xml");
      SM_ASSERT_BENCH(write_text(file, xml_of(n)).ok());
      const double baseline = bench::median_seconds(3, [&] { SM_ASSERT_BENCH(format::read_file(file).has_value()); });
      const double t = bench::median_seconds(3, [&] {
        auto text = format::read_file(file);
        auto xml = format::parse_scenenn_xml(*text, file.filename().string());
        SM_ASSERT_BENCH(xml.has_value() && xml->objects.size() == n);
      });
      report.figure("baseline_read_xml_" + std::to_string(n) + "_s", baseline, "s");
      report.figure("scenenn_xml_" + std::to_string(n) + "_s", t, "s");
      if (n == small) t_small = t;
      else report.figure("scenenn_xml_exponent", exponent(t_small, t, double(small), double(large)), "", 1.2);
    }
  }

  // Trajectories.
  {
    const std::size_t small = 32000, large = quick ? 128000 : 1000000;
    double t_small = 0;
    for (const std::size_t n : {small, large}) {
      const fs::path file = dir.path() / ("poses_" + std::to_string(n) + ".txt");
      SM_ASSERT_BENCH(write_text(file, tum_of(n)).ok());
      const double baseline = bench::median_seconds(3, [&] { SM_ASSERT_BENCH(format::read_file(file).has_value()); });
      const double t = bench::median_seconds(3, [&] {
        auto trajectory = format::read_trajectory(file, format::TrajectoryFormat::tum);
        SM_ASSERT_BENCH(trajectory.has_value() && trajectory->frames.size() == n);
      });
      report.figure("baseline_read_tum_" + std::to_string(n) + "_s", baseline, "s");
      report.figure("trajectory_tum_" + std::to_string(n) + "_s", t, "s", n == 1000000 ? std::optional<double>(5.0) : std::nullopt);
      if (n == small) t_small = t;
      else report.figure("trajectory_tum_exponent", exponent(t_small, t, double(small), double(large)), "", 1.2);
    }
  }

  // Frames in a document: adding them as one change, then opening the document as `info` does.
  {
    const std::size_t small = 32000, large = quick ? 128000 : 1000000;
    double add_small = 0, journaled_small = 0, saved_small = 0;
    for (const std::size_t n : {small, large}) {
      const fs::path doc = dir.path() / ("frames_" + std::to_string(n) + ".smk");
      const std::string tag = std::to_string(n);
      const double add = bench::median_seconds(1, [&] {
        auto store = format::DocumentStore::create(doc, ops::History(model::Document(testing::grid_mesh(4, 4))), true);
        SM_ASSERT_BENCH(store.has_value());
        auto done = store->edit({"bench", 0, "Add frames", ""}, [&](ops::ChangeBuilder& b) -> Status {
          for (std::size_t i = 0; i < n; ++i) SM_TRY(b.add_frame(frame_at(i)));
          return {};
        });
        SM_ASSERT_BENCH(done.has_value());
      });
      const double journaled = bench::median_seconds(3, [&] {
        auto store = format::DocumentStore::open(doc, format::OpenMode::read);
        SM_ASSERT_BENCH(store.has_value() && store->history().current().frames().size() == n);
      });
      {
        auto store = format::DocumentStore::open(doc, format::OpenMode::write);
        SM_ASSERT_BENCH(store.has_value() && store->save().ok());
      }
      const double baseline = bench::median_seconds(3, [&] { SM_ASSERT_BENCH(format::read_file(doc).has_value()); });
      const double saved = bench::median_seconds(3, [&] {
        auto store = format::DocumentStore::open(doc, format::OpenMode::read);
        SM_ASSERT_BENCH(store.has_value() && store->history().current().frames().size() == n);
      });
      report.figure("frames_add_" + tag + "_s", add, "s");
      report.figure("open_journaled_" + tag + "_s", journaled, "s");
      report.figure("baseline_read_saved_" + tag + "_s", baseline, "s");
      report.figure("open_saved_" + tag + "_s", saved, "s");
      if (n == small) {
        add_small = add;
        journaled_small = journaled;
        saved_small = saved;
      } else {
        report.figure("frames_add_exponent", exponent(add_small, add, double(small), double(large)), "", 1.2);
        report.figure("open_journaled_exponent", exponent(journaled_small, journaled, double(small), double(large)), "", 1.2);
        report.figure("open_saved_exponent", exponent(saved_small, saved, double(small), double(large)), "", 1.2);
      }
    }
  }
  return 0;
}
