#include "app/vertex_color_cache.hpp"

namespace sm::app {

std::vector<VertexRange> VertexColorCache::update(const model::Document& doc, ops::ColorBy by, std::size_t gap) {
  auto fresh = ops::vertex_colors(doc, by);
  std::vector<VertexRange> runs;
  if (fresh.size() != colors_.size() || by != by_) {
    if (!fresh.empty()) runs.push_back({0, fresh.size()});
  } else {
    for (std::size_t v = 0; v < fresh.size(); ++v) {
      if (fresh[v] == colors_[v]) continue;
      if (!runs.empty() && v - (runs.back().first + runs.back().count) <= gap)
        runs.back().count = v + 1 - runs.back().first;
      else
        runs.push_back({v, 1});
    }
  }
  colors_ = std::move(fresh);
  by_ = by;
  return runs;
}

}  // namespace sm::app
