#include "algorithms/contour_trace.hpp"

#include <array>

namespace sm::algo {

namespace {

// The 8 neighbours clockwise on screen (y down), starting west.
constexpr std::array<int, 8> kDx{-1, -1, 0, 1, 1, 1, 0, -1};
constexpr std::array<int, 8> kDy{0, -1, -1, -1, 0, 1, 1, 1};

int direction_of(int dx, int dy) {
  for (int d = 0; d < 8; ++d)
    if (kDx[static_cast<std::size_t>(d)] == dx && kDy[static_cast<std::size_t>(d)] == dy) return d;
  return -1;
}

}  // namespace

std::vector<Contour> trace_outer_contours(int width, int height, std::span<const std::uint8_t> inside,
                                          std::size_t min_pixels) {
  std::vector<Contour> out;
  if (width <= 0 || height <= 0 || inside.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    return out;
  const auto index = [&](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x); };
  const auto in = [&](int x, int y) { return x >= 0 && y >= 0 && x < width && y < height && inside[index(x, y)] != 0; };
  std::vector<std::uint8_t> seen(inside.size(), 0);
  std::vector<PixelPoint> stack;
  for (int y0 = 0; y0 < height; ++y0)
    for (int x0 = 0; x0 < width; ++x0) {
      if (!in(x0, y0) || seen[index(x0, y0)]) continue;
      // Mark the component (8-connected flood fill) so that its other pixels start nothing.
      std::size_t size = 0;
      stack.assign(1, {x0, y0});
      seen[index(x0, y0)] = 1;
      while (!stack.empty()) {
        const PixelPoint p = stack.back();
        stack.pop_back();
        ++size;
        for (std::size_t d = 0; d < 8; ++d) {
          const int nx = p.x + kDx[d], ny = p.y + kDy[d];
          if (in(nx, ny) && !seen[index(nx, ny)]) {
            seen[index(nx, ny)] = 1;
            stack.push_back({nx, ny});
          }
        }
      }
      if (size < min_pixels) continue;
      // The first pixel in raster order has its west neighbour outside: that is where the walk
      // "came from". Each step scans clockwise from the backtrack pixel. The walk ends when it
      // is about to repeat its first move (at the start, heading for the second pixel again):
      // Jacob's criterion in the form that also holds when the start is re-entered from
      // another side than the artificial west it began with.
      Contour contour{{x0, y0}};
      PixelPoint p{x0, y0}, second{x0, y0};
      int back = 0;  // direction from p to its backtrack pixel
      const std::size_t limit = 4 * size + 8;  // each pixel is entered from at most 4 sides
      for (std::size_t step = 0; step < limit; ++step) {
        int found = -1;
        for (int k = 1; k <= 8; ++k) {
          const int d = (back + k) % 8;
          if (in(p.x + kDx[static_cast<std::size_t>(d)], p.y + kDy[static_cast<std::size_t>(d)])) {
            found = d;
            break;
          }
        }
        if (found < 0) break;  // an isolated pixel
        const int prev = (found + 7) % 8;  // the last outside pixel examined
        const PixelPoint q{p.x + kDx[static_cast<std::size_t>(found)], p.y + kDy[static_cast<std::size_t>(found)]};
        if (step == 0) second = q;
        else if (p == contour.front() && q == second) break;
        const PixelPoint c{p.x + kDx[static_cast<std::size_t>(prev)], p.y + kDy[static_cast<std::size_t>(prev)]};
        back = direction_of(c.x - q.x, c.y - q.y);
        p = q;
        contour.push_back(p);
      }
      if (contour.size() > 1 && contour.back() == contour.front()) contour.pop_back();
      out.push_back(std::move(contour));
    }
  return out;
}

}  // namespace sm::algo
