#include "algorithms/oce.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace sm::algo {

namespace {

struct Cell {
  std::int64_t g, s;        // labels
  double n;                 // |A_g ∩ B_s|
  std::uint32_t gi, si;     // dense indices
};

// E(X, Y) over cells grouped by X (cells sorted so that equal x are adjacent).
template <typename XOf, typename YOf>
double directed_error(const std::vector<Cell>& cells, const std::vector<double>& x_size,
                      const std::vector<double>& y_size, double total, XOf x_of, YOf y_of) {
  double error = 0.0;
  for (std::size_t b = 0; b < cells.size();) {
    std::size_t e = b;
    double denom = 0.0;
    while (e < cells.size() && x_of(cells[e]) == x_of(cells[b])) denom += y_size[y_of(cells[e++])];
    const double ax = x_size[x_of(cells[b])];
    double s = 0.0;
    for (std::size_t k = b; k < e; ++k) {
      const double by = y_size[y_of(cells[k])];
      s += cells[k].n / (ax + by - cells[k].n) * (by / denom);
    }
    error += (1.0 - s) * (ax / total);
    b = e;
  }
  return std::clamp(error, 0.0, 1.0);  // rounding only
}

template <typename S>
OceResult oce_impl(std::span<const std::int32_t> gt, std::span<const S> seg, std::span<const double> weight) {
  OceResult r;
  if (gt.size() != seg.size()) {
    r.error = "ground truth and segmentation differ in size";
    return r;
  }
  if (!weight.empty() && weight.size() != gt.size()) {
    r.error = "weight must be empty or one per element";
    return r;
  }
  std::unordered_map<std::uint64_t, double> table;
  std::uint64_t last_key = ~std::uint64_t{0};
  double* last = nullptr;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    const double w = weight.empty() ? 1.0 : weight[i];
    if (!(w >= 0.0) || !std::isfinite(w)) {
      r.error = "weight " + std::to_string(i) + " is negative or not finite";
      return r;
    }
    const std::int64_t g = gt[i], s = static_cast<std::int64_t>(seg[i]);
    if (g < 0 || s < 0 || w == 0.0) continue;  // SEG-31
    const std::uint64_t key = static_cast<std::uint64_t>(g) << 32 | static_cast<std::uint32_t>(s);
    if (key != last_key) {
      last = &table[key];
      last_key = key;
    }
    *last += w;
  }
  std::vector<Cell> cells;
  cells.reserve(table.size());
  for (const auto& [key, n] : table)
    cells.push_back({static_cast<std::int64_t>(key >> 32), static_cast<std::int64_t>(key & 0xffffffffu), n, 0, 0});
  if (cells.empty()) return r;

  std::vector<double> a_size, b_size;
  std::sort(cells.begin(), cells.end(), [](const Cell& x, const Cell& y) { return std::tie(x.s, x.g) < std::tie(y.s, y.g); });
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (k == 0 || cells[k].s != cells[k - 1].s) b_size.push_back(0.0);
    cells[k].si = static_cast<std::uint32_t>(b_size.size() - 1);
    b_size.back() += cells[k].n;
  }
  std::sort(cells.begin(), cells.end(), [](const Cell& x, const Cell& y) { return std::tie(x.g, x.s) < std::tie(y.g, y.s); });
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (k == 0 || cells[k].g != cells[k - 1].g) a_size.push_back(0.0);
    cells[k].gi = static_cast<std::uint32_t>(a_size.size() - 1);
    a_size.back() += cells[k].n;
  }
  double total = 0.0;
  for (const double a : a_size) total += a;
  r.objects = a_size.size();
  r.segments = b_size.size();
  r.counted_weight = total;
  r.error_gs = directed_error(cells, a_size, b_size, total, [](const Cell& c) { return c.gi; },
                              [](const Cell& c) { return c.si; });
  std::sort(cells.begin(), cells.end(), [](const Cell& x, const Cell& y) { return std::tie(x.s, x.g) < std::tie(y.s, y.g); });
  r.error_sg = directed_error(cells, b_size, a_size, total, [](const Cell& c) { return c.si; },
                              [](const Cell& c) { return c.gi; });
  r.oce = std::min(r.error_gs, r.error_sg);
  return r;
}

}  // namespace

OceResult oce(std::span<const std::int32_t> ground_truth, std::span<const std::int32_t> segmentation,
              std::span<const double> weight) {
  return oce_impl(ground_truth, segmentation, weight);
}

OceResult oce(std::span<const std::int32_t> ground_truth, std::span<const std::uint32_t> segmentation,
              std::span<const double> weight) {
  return oce_impl(ground_truth, segmentation, weight);
}

std::vector<std::int32_t> without_label_boundaries(std::span<const std::int32_t> labels,
                                                   std::span<const std::array<std::uint32_t, 3>> faces,
                                                   unsigned rings) {
  std::vector<std::int32_t> out(labels.begin(), labels.end());
  if (rings == 0) return out;
  const std::size_t n = labels.size();
  auto in_range = [n](const std::array<std::uint32_t, 3>& f) { return f[0] < n && f[1] < n && f[2] < n; };
  std::vector<std::uint8_t> band(n, 0), next;
  for (const auto& f : faces)
    if (in_range(f) && (labels[f[0]] != labels[f[1]] || labels[f[1]] != labels[f[2]])) band[f[0]] = band[f[1]] = band[f[2]] = 1;
  for (unsigned r = 1; r < rings; ++r) {
    next = band;
    for (const auto& f : faces)
      if (in_range(f) && (band[f[0]] | band[f[1]] | band[f[2]])) next[f[0]] = next[f[1]] = next[f[2]] = 1;
    band.swap(next);
  }
  for (std::size_t v = 0; v < n; ++v)
    if (band[v]) out[v] = -1;
  return out;
}

std::vector<std::int32_t> without_label_boundaries(int width, int height, std::span<const std::int32_t> labels,
                                                   unsigned rings) {
  std::vector<std::int32_t> out(labels.begin(), labels.end());
  if (rings == 0 || width <= 0 || height <= 0 ||
      labels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    return out;
  const auto at = [&](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x); };
  std::vector<std::uint8_t> band(labels.size(), 0), next;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int dy = -1; dy <= 1 && !band[at(x, y)]; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
          if (labels[at(nx, ny)] != labels[at(x, y)]) {
            band[at(x, y)] = 1;
            break;
          }
        }
  // Within distance r of a pixel labelled otherwise ⇔ within r − 1 of ring 1: on the way there
  // the label changes between two neighbours, the nearer of which is in ring 1.
  for (unsigned r = 1; r < rings; ++r) {
    next = band;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        if (!band[at(x, y)]) continue;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx >= 0 && ny >= 0 && nx < width && ny < height) next[at(nx, ny)] = 1;
          }
      }
    band.swap(next);
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    if (band[i]) out[i] = -1;
  return out;
}

}  // namespace sm::algo
