#include "algorithms/contour_alignment.hpp"

#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>

#include "algorithms/contour_alignment_dp.hpp"
#include "algorithms/contour_trace.hpp"
#include "algorithms/label_boundaries.hpp"
#include "algorithms/orientation_histogram.hpp"
#include "algorithms/polygon_fill.hpp"

namespace sm::algo {

namespace {

struct Offset {
  int dx, dy;
  std::ptrdiff_t delta = 0;  // dy · (padded width) + dx in the padded edge index
};

// Offsets within `radius`, nearest first (ties in a fixed order), so that scanning them and
// stopping at the k-th edge pixel finds the k nearest edge points.
std::vector<Offset> offsets_by_distance(double radius) {
  const int r = static_cast<int>(std::floor(radius));
  std::vector<std::pair<int, Offset>> all;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (dx * dx + dy * dy <= radius * radius) all.push_back({dx * dx + dy * dy, {dx, dy}});
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Offset> out;
  out.reserve(all.size());
  for (const auto& [d, o] : all) out.push_back(o);
  return out;
}

struct Object {
  std::int32_t label = -1;
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // bounding box of its projected pixels
  std::size_t pixels = 0;
};

// What one object claims after alignment: a box of the frame and a byte per pixel of it.
struct Claim {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<std::uint8_t> in;
  std::vector<std::uint8_t> hole;  // inside its projected outline but projected as another object
  std::size_t area = 0;  // claimed pixels: the smaller claim wins an overlap
  std::size_t contours = 0, points = 0;
  bool gated = false;
};

}  // namespace

std::string ContourAlignmentOptions::validate() const {
  if (!(kappa1 >= 0 && kappa2 >= 0 && std::isfinite(kappa1) && std::isfinite(kappa2))) return "κ₁ and κ₂ must be finite and ≥ 0";
  if (candidates < 1 || candidates > 1000) return "candidates (k) must be 1 … 1000";
  if (!(search_radius_fraction > 0 && search_radius_fraction <= 0.5)) return "the search radius δ must be 0 … 50 % of the image";
  if (window < 3 || window > 201 || window % 2 == 0) return "the histogram window must be odd, 3 … 201 pixels";
  if (bins < 2 || bins > 360) return "histogram bins must be 2 … 360";
  if (contour_step < 1 || contour_step > 64) return "the contour step must be 1 … 64 pixels";
  return canny.validate();
}

ContourAlignmentResult align_contours(int width, int height, std::span<const std::int32_t> labels,
                                      std::span<const std::uint8_t> edges, const ContourAlignmentOptions& o) {
  const std::size_t npix = static_cast<std::size_t>(std::max(width, 0)) * static_cast<std::size_t>(std::max(height, 0));
  if (width <= 0 || height <= 0 || labels.size() != npix || edges.size() != npix) {
    ContourAlignmentResult result;
    result.labels.assign(labels.begin(), labels.end());
    return result;
  }
  EdgeMap map;
  map.width = width, map.height = height;
  map.edges.assign(edges.begin(), edges.end());
  map.valid.assign(npix, 1);
  map.distance = edge_distance(width, height, map.edges);
  return align_contours(labels, map, o);
}

ContourAlignmentResult align_contours(std::span<const std::int32_t> labels, const EdgeMap& map, const ContourAlignmentOptions& o) {
  ContourAlignmentResult result;
  const int width = map.width, height = map.height;
  const std::span<const std::uint8_t> edges = map.edges;
  const std::size_t npix = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  result.labels.assign(labels.begin(), labels.end());
  if (width <= 0 || height <= 0 || labels.size() != npix || edges.size() != npix || map.distance.size() != npix || map.valid.size() != npix)
    return result;
  const auto at = [&](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x); };

  // Scale: the paper's numbers are for 640 × 480 (NOTES §8).
  const double side = std::max(width, height);
  const double scale = side / 640.0;
  const int half_window = std::max(1, static_cast<int>(std::lround((o.window / 2) * scale)));
  // How far a contour point may move: δ for the nearest-edge search, the reach of a change
  // (FR2D-21) for the search along the normal. Claims, the edge index's border and the edges
  // whose histograms are needed all follow from it.
  const double radius = o.search == CandidateSearch::nearest ? o.search_radius_fraction * side
                                                             : std::floor(o.supported.reach_fraction * side) + 1.0;
  const int step = std::max(1, static_cast<int>(std::lround(o.contour_step * scale)));
  const float k1 = o.continuity ? static_cast<float>(o.kappa1 / scale) : 0.0f;  // per 640-scale pixel
  const float k2 = o.smoothness ? static_cast<float>(o.kappa2) : 0.0f;
  const OrientationHistograms histograms(half_window, o.bins);
  auto offsets = offsets_by_distance(o.search == CandidateSearch::nearest ? radius : 0.0);
  // Candidates along the normal reach as far as a change may (FR2D-21), in half-pixel steps.
  const int normal_reach = static_cast<int>(std::floor(o.supported.reach_fraction * side));
  const int normal_span = std::max(2, static_cast<int>(std::lround(3 * scale)));

  // Edge histograms, once per edge pixel (the set E is the frame's whole edge map). The edge
  // index has a border of the search radius, so that the candidate scan (the k nearest of
  // thousands of offsets, per contour point) reads one entry per offset with no bounds test.
  const int pad = static_cast<int>(std::floor(radius)) + 1, padded_width = width + 2 * pad;
  std::vector<std::int32_t> edge_index(static_cast<std::size_t>(padded_width) * static_cast<std::size_t>(height + 2 * pad), -1);
  const auto padded_at = [&](int x, int y) {
    return static_cast<std::size_t>(y + pad) * static_cast<std::size_t>(padded_width) + static_cast<std::size_t>(x + pad);
  };
  for (auto& d : offsets) d.delta = static_cast<std::ptrdiff_t>(d.dy) * padded_width + d.dx;
  std::vector<std::size_t> edge_pixels;
  for (std::size_t p = 0; p < npix; ++p)
    if (edges[p]) {
      edge_index[padded_at(static_cast<int>(p % static_cast<std::size_t>(width)), static_cast<int>(p / static_cast<std::size_t>(width)))] =
          static_cast<std::int32_t>(edge_pixels.size());
      edge_pixels.push_back(p);
    }
  const auto bins = static_cast<std::size_t>(o.bins);
  std::vector<float> edge_hist(o.local_shape ? edge_pixels.size() * bins : 0);
  // Only an edge pixel within reach of a projected boundary can be a candidate: a cluttered photo
  // has most of its edges inside objects, farther than that.
  std::vector<float> boundary_distance;
  if (o.local_shape && o.search == CandidateSearch::normal)
    boundary_distance = distance_to(width, height, label_boundary(width, height, labels, {}));
  if (o.local_shape)
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, edge_pixels.size(), 512), [&](const auto& r) {
      for (std::size_t e = r.begin(); e != r.end(); ++e)
        if (boundary_distance.empty() || boundary_distance[edge_pixels[e]] <= radius + 1)
          histograms.at(edges, width, height, static_cast<int>(edge_pixels[e] % static_cast<std::size_t>(width)),
                        static_cast<int>(edge_pixels[e] / static_cast<std::size_t>(width)), edge_hist.data() + e * bins);
    });
  // Mean distance to the edges of the outline of `inside` (a box of the frame at x0, y0): its
  // pixels with a 4-neighbour outside it, the frame's border left out (it is no boundary). Row
  // by row; the boxes are the objects' grown by δ, so the whole frame for the room's shell.
  const auto outline_distance = [&](const std::vector<std::uint8_t>& inside, int x0, int y0, int w, int h) {
    double sum = 0;
    std::size_t n = 0;
    for (int y = 0; y < h; ++y) {
      const int fy = y + y0;
      if (fy == 0 || fy == height - 1) continue;
      const std::uint8_t* row = inside.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
      const std::uint8_t* up = y > 0 ? row - w : nullptr;
      const std::uint8_t* down = y + 1 < h ? row + w : nullptr;
      const float* distance = map.distance.data() + static_cast<std::size_t>(fy) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x0);
      for (int x = 0; x < w; ++x) {
        if (!row[x]) continue;
        if (x > 0 && row[x - 1] && x + 1 < w && row[x + 1] && up && up[x] && down && down[x]) continue;
        if (x + x0 == 0 || x + x0 == width - 1) continue;
        sum += distance[x];
        ++n;
      }
    }
    return n ? sum / static_cast<double>(n) : 0.0;
  };

  // The objects and their boxes.
  // (Neighbouring pixels mostly share a label: the last one's object is kept at hand rather than
  // looked up again for every pixel.)
  std::map<std::int32_t, Object> by_label;
  Object* last = nullptr;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::int32_t l = labels[at(x, y)];
      if (l < 0) continue;
      if (!last || last->label != l) {
        auto [it, fresh] = by_label.try_emplace(l);
        if (fresh) it->second = {l, x, y, x, y, 0};
        last = &it->second;
      }
      Object& ob = *last;
      ob.x0 = std::min(ob.x0, x), ob.y0 = std::min(ob.y0, y), ob.x1 = std::max(ob.x1, x), ob.y1 = std::max(ob.y1, y);
      ++ob.pixels;
    }
  std::vector<Object> objects;
  for (auto& [l, ob] : by_label) objects.push_back(ob);
  result.objects = objects.size();
  std::vector<Claim> claims(objects.size());
  const auto align_object = [&](std::size_t oi) {
    const Object& ob = objects[oi];
    // The object's own pixels in its box, padded by one so tracing sees the outside.
    const int bw = ob.x1 - ob.x0 + 1, bh = ob.y1 - ob.y0 + 1;
    std::vector<std::uint8_t> inside(static_cast<std::size_t>(bw + 2) * static_cast<std::size_t>(bh + 2), 0);
    for (int y = ob.y0; y <= ob.y1; ++y)
      for (int x = ob.x0; x <= ob.x1; ++x)
        if (labels[at(x, y)] == ob.label)
          inside[static_cast<std::size_t>(y - ob.y0 + 1) * static_cast<std::size_t>(bw + 2) + static_cast<std::size_t>(x - ob.x0 + 1)] = 1;
    auto contours = trace_outer_contours(bw + 2, bh + 2, inside, 1);
    for (auto& c : contours)
      for (auto& q : c) q.x += ob.x0 - 1, q.y += ob.y0 - 1;

    Claim& claim = claims[oi];
    claim.x0 = std::max(0, ob.x0 - static_cast<int>(std::ceil(radius)) - 1);
    claim.y0 = std::max(0, ob.y0 - static_cast<int>(std::ceil(radius)) - 1);
    claim.w = std::min(width, ob.x1 + static_cast<int>(std::ceil(radius)) + 2) - claim.x0;
    claim.h = std::min(height, ob.y1 + static_cast<int>(std::ceil(radius)) + 2) - claim.y0;
    claim.in.assign(static_cast<std::size_t>(claim.w) * static_cast<std::size_t>(claim.h), 0);
    claim.hole.assign(claim.in.size(), 0);

    // U: every contour point of this object, for its histograms, in the object's box grown by
    // the histogram window (what lies beyond holds no contour point, as beyond the frame).
    const int ux0 = ob.x0 - half_window, uy0 = ob.y0 - half_window;
    const int uw = bw + 2 * half_window, uh = bh + 2 * half_window;
    std::vector<std::uint8_t> on_contour(o.local_shape ? static_cast<std::size_t>(uw) * static_cast<std::size_t>(uh) : 0, 0);
    if (o.local_shape)
      for (const auto& c : contours)
        for (const auto& q : c) on_contour[static_cast<std::size_t>(q.y - uy0) * static_cast<std::size_t>(uw) + static_cast<std::size_t>(q.x - ux0)] = 1;

    // The object's holes: inside its projected outline, projected as something else.
    cv::Mat outer = cv::Mat::zeros(claim.h, claim.w, CV_8UC1);
    std::vector<float> hu(bins);
    for (const auto& contour : contours) {
      std::vector<PixelPoint> pts;
      for (std::size_t i = 0; i < contour.size(); i += static_cast<std::size_t>(step)) pts.push_back(contour[i]);
      // The component's projected outline, filled in its own bounding box: its size decides
      // whether it is aligned, and it marks the object's holes.
      int bx0 = contour[0].x, by0 = contour[0].y, bx1 = bx0, by1 = by0;
      for (const auto& q : contour) bx0 = std::min(bx0, q.x), by0 = std::min(by0, q.y), bx1 = std::max(bx1, q.x), by1 = std::max(by1, q.y);
      const cv::Rect box(bx0 - claim.x0, by0 - claim.y0, bx1 - bx0 + 1, by1 - by0 + 1);
      std::vector<PixelPoint> outline;
      for (const auto& q : contour) outline.push_back({q.x - bx0, q.y - by0});
      cv::Mat part = cv::Mat::zeros(box.height, box.width, CV_8UC1);
      fill_polygon(part.ptr<std::uint8_t>(0), box.width, box.height, outline);
      cv::Mat outer_box = outer(box);
      outer_box |= part;
      const std::size_t area = static_cast<std::size_t>(cv::countNonZero(part));
      // Parts too small to align keep their projected pixels.
      if (area < o.min_component_pixels || pts.size() < 4) {
        for (int y = 0; y < box.height; ++y)
          for (int x = 0; x < box.width; ++x) {
            const int cx = x + box.x, cy = y + box.y;
            if (part.at<std::uint8_t>(y, x) && labels[at(cx + claim.x0, cy + claim.y0)] == ob.label)
              claim.in[static_cast<std::size_t>(cy) * static_cast<std::size_t>(claim.w) + static_cast<std::size_t>(cx)] = 1;
          }
        continue;
      }
      ContourDpProblem problem;
      problem.continuity = k1;
      problem.smoothness = k2;
      problem.closed = true;
      problem.first.push_back(0);
      // The contour's normal at each aligned point, from its neighbours `normal_span` pixels on
      // either side (FR2D-14: candidates along the normal).
      const std::size_t span = static_cast<std::size_t>(normal_span);
      for (std::size_t pi = 0; pi < pts.size(); ++pi) {
        const PixelPoint& u = pts[pi];
        const bool border = u.x == 0 || u.y == 0 || u.x == width - 1 || u.y == height - 1 || !map.valid[at(u.x, u.y)];
        std::size_t found = 0;
        const auto add = [&](int ex, int ey, std::int32_t e) {
          problem.x.push_back(static_cast<float>(ex));
          problem.y.push_back(static_cast<float>(ey));
          problem.cost.push_back(o.local_shape ? chi_square(hu.data(), edge_hist.data() + static_cast<std::size_t>(e) * bins, o.bins) : 0.0f);
          ++found;
        };
        if (!border) {
          if (o.local_shape) histograms.at(on_contour, uw, uh, u.x - ux0, u.y - uy0, hu.data());
          if (o.search == CandidateSearch::normal) {
            const std::size_t ci = pi * static_cast<std::size_t>(step), cn = contour.size();
            const PixelPoint& ahead = contour[(ci + span) % cn];
            const PixelPoint& behind = contour[(ci + cn - span % cn) % cn];
            double nx = -(ahead.y - behind.y), ny = ahead.x - behind.x;
            const double len = std::hypot(nx, ny);
            if (len > 0) {
              nx /= len, ny /= len;
              // Walk out both ways, nearest first; each crossing of an edge (a run of edge
              // pixels on the walk) gives one candidate, its first pixel. A step of half a pixel
              // does not jump over a one-pixel-wide diagonal edge.
              int last_x[2] = {u.x, u.x}, last_y[2] = {u.y, u.y};
              bool on_edge[2] = {false, false}, stopped[2] = {false, false};
              for (int t = 0; t <= 2 * normal_reach && found < static_cast<std::size_t>(o.candidates); ++t) {
                for (int side = 0; side < 2 && found < static_cast<std::size_t>(o.candidates); ++side) {
                  if (stopped[side] || (t == 0 && side == 1)) continue;
                  const double r = 0.5 * t * (side ? -1 : 1);
                  const int ex = static_cast<int>(std::lround(u.x + r * nx)), ey = static_cast<int>(std::lround(u.y + r * ny));
                  if (ex == last_x[side] && ey == last_y[side] && t > 0) continue;
                  last_x[side] = ex, last_y[side] = ey;
                  if (ex < 0 || ey < 0 || ex >= width || ey >= height || !map.valid[at(ex, ey)]) {
                    stopped[side] = true;
                    continue;
                  }
                  const std::int32_t e = edge_index[padded_at(ex, ey)];
                  if (e >= 0 && !on_edge[side]) add(ex, ey, e);
                  on_edge[side] = e >= 0;
                  if (t == 0) on_edge[1] = on_edge[0];
                }
              }
            }
          } else {
            const std::int32_t* around = edge_index.data() + padded_at(u.x, u.y);
            for (const Offset& d : offsets) {
              const std::int32_t e = around[d.delta];
              if (e < 0) continue;
              add(u.x + d.dx, u.y + d.dy, e);
              if (found == static_cast<std::size_t>(o.candidates)) break;
            }
          }
        }
        // On the image border (the frame cuts the object, there is no edge to find) or with no
        // edge within δ, the point stays where it is.
        if (found == 0) {
          problem.x.push_back(static_cast<float>(u.x));
          problem.y.push_back(static_cast<float>(u.y));
          problem.cost.push_back(0.0f);
        }
        problem.first.push_back(static_cast<std::uint32_t>(problem.cost.size()));
      }
      const ContourDpResult solved = solve_contour_dp(problem);
      std::vector<PixelPoint> poly;
      poly.reserve(solved.choice.size());
      for (const std::uint32_t c : solved.choice) {
        const PixelPoint q{static_cast<int>(problem.x[c]) - claim.x0, static_cast<int>(problem.y[c]) - claim.y0};
        if (poly.empty() || !(poly.back() == q)) poly.push_back(q);
      }
      fill_polygon(claim.in.data(), claim.w, claim.h, poly);
      ++claim.contours;
      claim.points += pts.size();
    }
    std::vector<std::uint8_t> projected(claim.in.size(), 0);
    for (int y = 0; y < claim.h; ++y)
      for (int x = 0; x < claim.w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(claim.w) + static_cast<std::size_t>(x);
        projected[i] = labels[at(x + claim.x0, y + claim.y0)] == ob.label;
        claim.hole[i] = outer.at<std::uint8_t>(y, x) && !projected[i];
      }
    if (o.edge_gate && claim.contours > 0 &&
        outline_distance(claim.in, claim.x0, claim.y0, claim.w, claim.h) >= outline_distance(projected, claim.x0, claim.y0, claim.w, claim.h)) {
      claim.in = std::move(projected);  // the alignment found no better outline: keep the projection
      claim.gated = true;
    }
    for (const auto v : claim.in) claim.area += v;
  };
  // Largest objects first, each taken by the next free thread: one object's contours are solved
  // one after another, so a large object started last would leave the other threads idle at
  // the end of the frame (the room's shell holds a fifth of a frame's contour points).
  std::vector<std::size_t> by_size(objects.size());
  for (std::size_t i = 0; i < by_size.size(); ++i) by_size[i] = i;
  std::stable_sort(by_size.begin(), by_size.end(),
                   [&](std::size_t a, std::size_t b) { return objects[a].pixels > objects[b].pixels; });
  std::atomic<std::size_t> next_object{0};
  tbb::parallel_for(0, std::max(1, tbb::this_task_arena::max_concurrency()), [&](int) {
    for (std::size_t i; (i = next_object.fetch_add(1)) < by_size.size();) align_object(by_size[i]);
  });

  // Disjoint neighbours: where claims overlap, the smaller claim wins — an object inside
  // another's outline (a chair before a wall) is always the smaller; side by side, both were
  // moved onto the same edge and overlap little. A winner's holes (a wall seen through a chair's
  // back) go back to the object projected there when that object claims them too: alignment
  // moves outlines, not what shows through them. Pixels nobody claims keep their projected object.
  std::vector<std::uint32_t> order(objects.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (claims[a].area != claims[b].area) return claims[a].area < claims[b].area;
    return objects[a].label < objects[b].label;
  });
  std::vector<std::uint32_t> rank(objects.size());
  for (std::uint32_t r = 0; r < order.size(); ++r) rank[order[r]] = r;
  for (const Claim& c : claims) {
    result.contours += c.contours;
    result.gated += c.gated ? 1 : 0;
    result.contour_points += c.points;
  }
  std::map<std::int32_t, std::size_t> object_of_label;
  for (std::size_t oi = 0; oi < objects.size(); ++oi) object_of_label[objects[oi].label] = oi;
  const auto claimed = [&](const Claim& c, int x, int y) {
    x -= c.x0, y -= c.y0;
    return x >= 0 && y >= 0 && x < c.w && y < c.h;
  };
  const auto box_at = [](const Claim& c, int x, int y) {
    return static_cast<std::size_t>(y - c.y0) * static_cast<std::size_t>(c.w) + static_cast<std::size_t>(x - c.x0);
  };
  // Row by row in parallel: a pixel's owner depends on the claims on that pixel alone.
  tbb::parallel_for(tbb::blocked_range<int>(0, height, 16), [&](const tbb::blocked_range<int>& rows) {
    std::vector<std::int32_t> owner(static_cast<std::size_t>(width));  // object index, −1 unclaimed
    for (int y = rows.begin(); y != rows.end(); ++y) {
      std::fill(owner.begin(), owner.end(), -1);
      for (std::size_t oi = 0; oi < objects.size(); ++oi) {
        const Claim& c = claims[oi];
        if (y < c.y0 || y >= c.y0 + c.h) continue;
        const std::uint8_t* in = c.in.data() + static_cast<std::size_t>(y - c.y0) * static_cast<std::size_t>(c.w);
        for (int x = 0; x < c.w; ++x) {
          if (!in[x]) continue;
          std::int32_t& cur = owner[static_cast<std::size_t>(x + c.x0)];
          if (cur < 0 || rank[oi] < rank[static_cast<std::size_t>(cur)]) cur = static_cast<std::int32_t>(oi);
        }
      }
      for (int x = 0; x < width; ++x) {
        if (owner[static_cast<std::size_t>(x)] < 0) continue;
        const std::size_t p = at(x, y);
        std::size_t winner = static_cast<std::size_t>(owner[static_cast<std::size_t>(x)]);
        const Claim& c = claims[winner];
        if (labels[p] >= 0 && labels[p] != objects[winner].label && claimed(c, x, y) && c.hole[box_at(c, x, y)]) {
          const std::size_t projected = object_of_label.at(labels[p]);
          const Claim& other = claims[projected];
          if (claimed(other, x, y) && other.in[box_at(other, x, y)]) winner = projected;
        }
        result.labels[p] = objects[winner].label;
      }
    }
  });
  if (o.keep_supported) result.supported = keep_supported_changes(labels, result.labels, map, o.supported);
  return result;
}

}  // namespace sm::algo
