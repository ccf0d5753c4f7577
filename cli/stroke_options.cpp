#include "cli/stroke_options.hpp"

#include "ops/region_table.hpp"

#include <charconv>
#include <cmath>

namespace sm::cli {

void StrokeOptions::add_to(CLI::App& cmd) {
  auto* vertices = cmd.add_option("--vertices", vertices_, "Stroke as vertex ids: 1,2,3")->delimiter(',');
  auto* points = cmd.add_option("--points", points_, "Stroke as 3D points (nearest vertex each): \"x,y,z;x,y,z\"");
  auto* screen = cmd.add_option("--screen", screen_, "Stroke as pixels of a view: \"x,y;x,y\"");
  vertices->excludes(points)->excludes(screen);
  points->excludes(screen);
  cmd.add_option("--tolerance", tolerance_, "How far a --points point may lie from the mesh, metres (default 0.1)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--view", view_, "View of --screen: top, iso or frame:N (default iso)");
  cmd.add_option("--size", size_, "Image size of --screen's view, WxH (default 1280x960)");
}

bool StrokeOptions::given() const { return !vertices_.empty() || !points_.empty() || !screen_.empty(); }

Result<std::vector<std::vector<double>>> parse_tuples(const std::string& text, std::size_t arity, const std::string& option) {
  std::vector<std::vector<double>> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(';', start), text.size());
    const std::string tuple = text.substr(start, end - start);
    std::vector<double> values;
    std::size_t p = 0;
    while (p <= tuple.size()) {
      const std::size_t q = std::min(tuple.find(',', p), tuple.size());
      std::string item = tuple.substr(p, q - p);
      while (!item.empty() && item.front() == ' ') item.erase(item.begin());
      while (!item.empty() && item.back() == ' ') item.pop_back();
      double v = 0;
      auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
      if (item.empty() || ec != std::errc{} || ptr != item.data() + item.size() || !std::isfinite(v))
        return Error(ErrorCode::invalid_argument,
                     option + ": \"" + item + "\" in \"" + tuple + "\" (tuple " + std::to_string(out.size() + 1) + ") is not a number");
      values.push_back(v);
      p = q + 1;
    }
    if (values.size() != arity)
      return Error(ErrorCode::invalid_argument, option + ": \"" + tuple + "\" (tuple " + std::to_string(out.size() + 1) +
                                                    ") needs " + std::to_string(arity) + " numbers");
    out.push_back(std::move(values));
    start = end + 1;
  }
  return out;
}

Result<ops::Stroke> StrokeOptions::stroke() const {
  if (!vertices_.empty()) return ops::Stroke{ops::VertexStroke{{vertices_.begin(), vertices_.end()}}};
  if (!points_.empty()) {
    auto tuples = parse_tuples(points_, 3, "--points");
    if (!tuples) return tuples.error();
    ops::PointStroke s;
    s.tolerance = static_cast<float>(tolerance_);
    for (const auto& t : *tuples) s.points.emplace_back(float(t[0]), float(t[1]), float(t[2]));
    return ops::Stroke{s};
  }
  if (!screen_.empty()) {
    auto tuples = parse_tuples(screen_, 2, "--screen");
    if (!tuples) return tuples.error();
    ops::ScreenStroke s;
    auto view = ops::RenderView::parse(view_);
    if (!view) return view.error();
    s.view = *view;
    int w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(size_.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w <= 0 || h <= 0)
      return Error(ErrorCode::invalid_argument, "--size \"" + size_ + "\" is not WxH");
    s.width = w, s.height = h;
    for (const auto& t : *tuples) s.points.emplace_back(float(t[0]), float(t[1]));
    return ops::Stroke{s};
  }
  return Error(ErrorCode::invalid_argument, "no stroke: give --vertices, --points or --screen");
}

Result<ops::RegionId> find_region(const model::Document& doc, const std::string& text) {
  return ops::find_region_id(doc.region_ids_sorted(), text);
}

Result<std::vector<ops::RegionId>> find_regions(const model::Document& doc, const std::vector<std::string>& texts) {
  std::vector<ops::RegionId> out;
  for (const auto& text : texts) {
    auto id = find_region(doc, text);
    if (!id) return id.error();
    out.push_back(*id);
  }
  return out;
}

std::string region_hex(ops::RegionId id) { return model::id_to_hex(raw(id)); }

}  // namespace sm::cli
